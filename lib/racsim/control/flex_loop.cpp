#include "racsim/control/flex_loop.h"

#include <cmath>
#include <complex>

#include <Eigen/Dense>

#include "racsim/model/msd.h"

namespace racsim::control {

FlexLoopReport analyze_flex_loop(double a, double b, double c, double Kcv, double Kcp, double P6, double T, int d) {
  // ZOH sampling of a v'' + b v' + c v = u.
  Eigen::Matrix2d Phi;
  Eigen::Vector2d Gam;
  model::zoh_discretize(a, b, c, T, &Phi, &Gam);
  const double al = (1 - P6 * T / 2) / (1 + P6 * T / 2), be = (P6 * T / 2) / (1 + P6 * T / 2);
  // Closed-loop state z_k = (v, v', h_{k−1}, w_{k−1}, uc_{k−1}, ..., uc_{k−d}).
  const int n = 4 + d;
  auto e = [n](int i) {
    Eigen::RowVectorXd r = Eigen::RowVectorXd::Zero(n);
    r(i) = 1;
    return r;
  };
  Eigen::RowVectorXd w = Kcp * e(0) + Kcv * e(1);  // w_k
  Eigen::RowVectorXd h = al * e(2) + be * (w + e(3));  // h_k
  Eigen::RowVectorXd uc = -h;                         // uc_k
  Eigen::RowVectorXd u = d == 0 ? uc : e(3 + d);      // the input applied over [t_k, t_{k+1})
  Eigen::MatrixXd A = Eigen::MatrixXd::Zero(n, n);
  A.row(0) = Phi(0, 0) * e(0) + Phi(0, 1) * e(1) + Gam(0) * u;
  A.row(1) = Phi(1, 0) * e(0) + Phi(1, 1) * e(1) + Gam(1) * u;
  A.row(2) = h;
  A.row(3) = w;
  if (d >= 1) A.row(4) = uc;
  for (int j = 2; j <= d; ++j) A.row(3 + j) = e(3 + j - 1);
  FlexLoopReport r;
  const Eigen::VectorXcd ev = A.eigenvalues();
  for (int i = 0; i < ev.size(); ++i) {
    const double m = std::abs(ev(i));
    // Ties (a conjugate pair) keep the upper one.
    if (m > r.spectral_radius * (1 + 1e-12) || (m >= r.spectral_radius * (1 - 1e-12) && ev(i).imag() > r.dominant.imag())) {
      r.spectral_radius = std::max(r.spectral_radius, m);
      r.dominant = ev(i);
    }
  }
  r.dominant_frequency = std::abs(std::arg(r.dominant)) / T;
  // Open loop on the unit circle, from low frequency up to Nyquist.
  using C = std::complex<double>;
  auto L = [&](double wf) {
    const C z = std::exp(C(0, wf * T));
    const Eigen::Matrix2cd R = (z * Eigen::Matrix2cd::Identity() - Phi.cast<C>()).inverse();
    const Eigen::Vector2cd g = R * Gam.cast<C>();  // (G_v, G_v')
    const C H2 = be * (z + 1.0) / (z - al);
    return H2 * (Kcp * g(0) + Kcv * g(1)) * std::pow(z, -d);
  };
  r.phase_margin = HUGE_VAL;
  double prev = std::abs(L(1e-3));
  for (int k = 1; k <= 4000; ++k) {
    const double wf = 1e-3 * std::pow(M_PI / T / 1e-3, k / 4000.0);
    const C l = L(wf);
    if (prev >= 1 && std::abs(l) < 1) {
      r.crossover = wf;
      // Negative feedback (uc = −h): the margin is 180° + arg L, wrapped to (−180°, 180°].
      double pm = 180.0 + std::arg(l) * 180.0 / M_PI;
      if (pm > 180) pm -= 360;
      r.phase_margin = pm;
      break;
    }
    prev = std::abs(l);
  }
  return r;
}

}  // namespace racsim::control
