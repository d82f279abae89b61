#include "racsim/model/trajectory.h"

#include <cmath>
#include <complex>
#include <stdexcept>

namespace racsim::model {

void filtered_step(const FilteredStep& f, double t, double* y, double* yd, double* ydd) {
  *y = *yd = *ydd = 0;
  const double tau = t - f.t0;
  if (tau < 0) return;
  const double A = f.amplitude, k1 = f.kappa1, k2 = f.kappa2;
  const double disc = k1 * k1 - 4 * k2;
  if (std::abs(disc) <= 1e-12 * k1 * k1) {  // critically damped: λ1 = λ2 = λ
    const double l = -k1 / 2, e = std::exp(l * tau);
    *y = A * (1 - (1 - l * tau) * e);
    *yd = A * l * l * tau * e;
    *ydd = A * l * l * (1 + l * tau) * e;
    return;
  }
  using C = std::complex<double>;
  const C sq = std::sqrt(C(disc, 0));
  const C l1 = (-k1 + sq) / 2.0, l2 = (-k1 - sq) / 2.0;
  const C e1 = std::exp(l1 * tau), e2 = std::exp(l2 * tau), d = l1 - l2;
  *y = A * (1 + ((l2 * e1 - l1 * e2) / d).real());
  *yd = A * k2 * ((e1 - e2) / d).real();
  *ydd = A * k2 * ((l1 * e1 - l2 * e2) / d).real();
}

Trajectory::Trajectory(const std::vector<JointTrajectoryConfig>& joints) : joints_(joints) {
  if (joints_.empty() || joints_.size() > static_cast<std::size_t>(kMaxJoints))
    throw std::invalid_argument("trajectory: expected one entry per joint");
}

Reference Trajectory::at(double t) const {
  Reference ref;
  const int n = dof();
  ref.r.resize(n);
  ref.rd.resize(n);
  ref.rdd.resize(n);
  at(t, ref.r, ref.rd, ref.rdd);
  return ref;
}

void Trajectory::joint(int i, double t, double* r_out, double* rd_out, double* rdd_out) const {
  {
    const auto& j = joints_[static_cast<std::size_t>(i)];
    double r = 0, rd = 0, rdd = 0;
    for (const auto& c : j.cos) {
      const double th = c.omega * t + c.phi;
      const double cs = std::cos(th), sn = std::sin(th);
      r += c.a + c.b * cs;
      rd -= c.b * c.omega * sn;
      rdd -= c.b * c.omega * c.omega * cs;
    }
    if (j.quintic) {
      const auto& m = *j.quintic;
      const double T = m.t1 - m.t0, dq = m.q1 - m.q0;
      if (t <= m.t0) {
        r += m.q0;
      } else if (t >= m.t1) {
        r += m.q1;
      } else {
        const double s = (t - m.t0) / T;
        const double s2 = s * s, s3 = s2 * s;
        r += m.q0 + dq * s3 * (10 - 15 * s + 6 * s2);
        rd += dq * 30 * s2 * (1 - 2 * s + s2) / T;
        rdd += dq * 60 * s * (1 - 3 * s + 2 * s2) / (T * T);
      }
    }
    for (const auto& f : j.steps) {
      double y, yd, ydd;
      filtered_step(f, t, &y, &yd, &ydd);
      r += y;
      rd += yd;
      rdd += ydd;
    }
    *r_out = r;
    *rd_out = rd;
    *rdd_out = rdd;
  }
}

}  // namespace racsim::model
