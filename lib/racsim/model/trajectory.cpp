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
  n_ = dof();
  cosines_only_ = true;
  first_wave_.push_back(0);
  for (const auto& j : joints_) {
    if (j.quintic || !j.steps.empty()) cosines_only_ = false;
    for (const auto& c : j.cos) waves_.push_back({c.a, c.b, c.omega, c.phi, c.b * c.omega, c.b * c.omega * c.omega});
    first_wave_.push_back(static_cast<int>(waves_.size()));
  }
  one_wave_each_ = cosines_only_ && waves_.size() == joints_.size();
  for (const auto& j : joints_) one_wave_each_ = one_wave_each_ && j.cos.size() == 1;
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

}  // namespace racsim::model
