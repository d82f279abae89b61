#include "racsim/model/environment.h"

#include <stdexcept>

namespace racsim::model {

PlaneEnvironment::PlaneEnvironment(const Eigen::Vector3d& point, const Eigen::Vector3d& normal, double K_e,
                                   double B_e, double mu, double slip_velocity)
    : p0_(point), n_(normal), K_(K_e), B_(B_e), mu_(mu), vs_(slip_velocity), tau_(B_e / K_e) {
  const double nn = n_.norm();
  if (!(nn > 0) || !std::isfinite(nn)) throw std::invalid_argument("environment.plane.normal: zero or not finite");
  if (!(K_e > 0) || !(B_e >= 0) || !(mu >= 0) || !(slip_velocity > 0))
    throw std::invalid_argument("environment.plane: K_e and slip_velocity must be positive, B_e and mu nonnegative");
  n_ /= nn;
}

PlaneEnvironment::PlaneEnvironment(const PlaneConfig& c)
    : PlaneEnvironment(Eigen::Vector3d(c.point.at(0), c.point.at(1), c.point.at(2)),
                       Eigen::Vector3d(c.normal.at(0), c.normal.at(1), c.normal.at(2)), c.K_e, c.B_e, c.mu,
                       c.slip_velocity) {}

Contact PlaneEnvironment::contact(const Eigen::Vector3d& p, const Eigen::Vector3d& v, ContactMode mode) const {
  Contact c;
  const double vn = n_.dot(v);
  c.penetration = -n_.dot(p - p0_);
  if (mode == ContactMode::free) return c;
  const double push = K_ * c.penetration - B_ * vn;  // K_e δ + B_e δ'
  if (mode == ContactMode::law) {
    if (!(c.penetration > 0)) return c;  // above the surface (or touching it): free
    if (!(push > 0)) return c;           // pulling out faster than the surface follows: clamped
  }
  c.active = true;
  c.normal_force = push;
  c.force = push * n_;
  if (mu_ > 0) {
    // −μ F_n tanh(|v_t|/v_s) v_t/|v_t|, written as v_t · tanh(s/v_s)/s (→ 1/v_s at s = 0: smooth).
    const Eigen::Vector3d vt = v - vn * n_;
    const double s = vt.norm();
    const double k = s > 1e-12 * vs_ ? std::tanh(s / vs_) / s : 1.0 / vs_;
    c.force -= (mu_ * push * k) * vt;
  }
  return c;
}

}  // namespace racsim::model
