#include "racsim/control/siso.h"

#include <complex>

#include "racsim/control/lyapunov.h"
#include "racsim/model/msd.h"

namespace racsim::control {

SelfTuningRegulator::SelfTuningRegulator(const std::array<double, 4>& theta0, const std::array<double, 4>& psi0_diag,
                                         double lambda, double T, int delay)
    : rls_(Eigen::Vector4d(theta0[0], theta0[1], theta0[2], theta0[3]),
           Eigen::Vector4d(psi0_diag[0], psi0_diag[1], psi0_diag[2], psi0_diag[3])),
      lambda_(lambda),
      T_(T),
      delay_(delay),
      outputs_(Eigen::VectorXd::Zero(delay + 3)) {
  poles_ = closed_loop_poles(rls_.theta(), lambda_);
}

double SelfTuningRegulator::applied(long j) const {
  const long src = j - delay_;
  return src < 0 ? 0.0 : outputs_(src % outputs_.size());
}

double SelfTuningRegulator::update(const SisoSample& s) {
  const long i = k_++;
  if (i >= 1) {
    // RLS (2.2.12)-(2.2.13) with φ_{i−1} = (y_{i−1}, y_{i−2}, u_{i−1}, u_{i−2}).
    rls_.update(Eigen::Vector4d(y1_, y2_, applied(i - 1), applied(i - 2)), s.y);
  }
  // One-step-ahead law (2.2.21) with the estimates.
  const Eigen::Vector4d& th = rls_.theta();
  const double a1 = th(0), a2 = th(1), a3 = th(2), a4 = th(3);
  const double den = a3 * a3 + lambda_;
  // u_{i−1}: the input over [t_{i−1}, t_i). The law assumes u_i acts from t_i (delay 0, as in the
  // thesis); with a delay it is applied as it stands, a mis-specified regulator to study.
  const double u = den != 0 ? a3 * (s.r_next - a1 * s.y - a2 * y1_ - a4 * applied(i - 1)) / den : 0.0;
  outputs_(i % outputs_.size()) = u;
  y2_ = y1_;
  y1_ = s.y;
  poles_ = closed_loop_poles(th, lambda_);
  return u;
}

void SelfTuningRegulator::visit_state(StateVisitor& v) {
  rls_.visit_state(v, "str");
  v("str", "y_1", &y1_, 1, StateKind::other);
  v("str", "y_2", &y2_, 1, StateKind::other);
  v("str", "outputs", outputs_.data(), static_cast<int>(outputs_.size()), StateKind::other);
  poles_ = closed_loop_poles(rls_.theta(), lambda_);
}

std::array<double, 4> SelfTuningRegulator::closed_loop_poles(const Eigen::Vector4d& th, double lambda) {
  // (α3 + λ/α3) z² + (α4 − λ α1/α3) z − λ α2/α3 = 0.
  const double a3 = th(2);
  if (a3 == 0) return {NAN, NAN, NAN, NAN};
  const double A = a3 + lambda / a3, B = th(3) - lambda * th(0) / a3, C = -lambda * th(1) / a3;
  using Cx = std::complex<double>;
  const Cx sq = std::sqrt(Cx(B * B - 4 * A * C, 0));
  const Cx z1 = (-B + sq) / (2 * A), z2 = (-B - sq) / (2 * A);
  return {z1.real(), z1.imag(), z2.real(), z2.imag()};
}

void SelfTuningRegulator::channels(ChannelList& out) const {
  out.push_back({"controller/str/theta", "", "RLS estimate (alpha1, alpha2, alpha3, alpha4) of (2.2.2)", 4,
                 rls_.theta().data(), {"alpha1 [1]", "alpha2 [1]", "alpha3 [m/N]", "alpha4 [m/N]"}});
  out.push_back({"controller/str/poles", "1", "closed-loop poles (2.2.24) from the estimates: re1, im1, re2, im2", 4,
                 poles_.data(), {"re1", "im1", "re2", "im2"}});
}

void SelfTuningRegulator::true_parameters(double m, double d, double k, double* out) const {
  const auto a = model::zoh_arma(m, d, k, T_);
  for (int i = 0; i < 4; ++i) out[i] = a[i];
}

MracLyapunov::MracLyapunov(bool acceleration, double ka, double kv, double kp, const Eigen::Matrix2d& Q,
                           const Eigen::Vector3d& beta, const Eigen::Vector3d& x0, double T)
    : accel_(acceleration), ka_(ka), kv_(kv), kp_(kp) {
  Eigen::Matrix2d A;
  A << 0, 1, -kp / ka, -kv / ka;
  P_ = solve_lyapunov(A, Q);
  rho1_ = P_(1, 1) / ka;  // z = (p2 e + p3 e')/ka = ρ1 (e' + ρ2 e)
  rho2_ = P_(0, 1) / P_(1, 1);
  est_ = TustinFilter<Eigen::Vector3d>(beta, Eigen::Vector3d::Zero(), T, x0);
}

double MracLyapunov::update(const SisoSample& s) {
  const double e = s.r - s.y, ed = s.rd - s.yd;
  z_ = rho1_ * (ed + rho2_ * e);
  // The regressor of the dynamics compensator: (y'' or y_m'' + ρ2 e', y', y).
  const double w0 = accel_ ? s.ydd : s.rdd + rho2_ * ed;
  const Eigen::Vector3d w(w0, s.yd, s.y);
  const Eigen::Vector3d& x = est_.update(z_ * w);  // adaptation with the current sample
  return ka_ * s.rdd + kv_ * ed + kp_ * e + x.dot(w);
}

void MracLyapunov::channels(ChannelList& out) const {
  out.push_back({"controller/mrac/estimates", "", "(m_e, d_e, k_e), tending to (m - k_a, d, k)", 3,
                 est_.state().data(), {"m_e [kg]", "d_e [N*s/m]", "k_e [N/m]"}});
  out.push_back({"controller/mrac/z", "1/s", "z = (p2 e + p3 e')/k_a", 1, &z_, {}});
}

void MracLyapunov::true_parameters(double m, double d, double k, double* out) const {
  out[0] = m - ka_;
  out[1] = d;
  out[2] = k;
}

}  // namespace racsim::control
