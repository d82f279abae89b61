#pragma once
// Rigid two-link arm: links 2 and 3 of a PUMA 560 (thesis (3.6.1)-(3.6.3), SPEC 1.1).
//
//   M(q) q'' + C(q, q') q' + D q' + Dc tanh(k q') + g(q) + d(t) = u
//
//   M = [ x1 + 2 x2 c2 + x3 , x1 + x2 c2 ]    C = [ -x2 s2 q2' , -x2 s2 (q1' + q2') ]
//       [ x1 + x2 c2        , x1         ]        [  x2 s2 q1' ,  0                 ]
//   D = diag(x4, x5),  g = [ x6 cos(q1+q2) + x7 cos q1 , x6 cos(q1+q2) ]
//   x1 = l2^2 m2, x2 = l1 l2 m2, x3 = l1^2 (m1+m2), x6 = m2 l2 g0, x7 = (m1+m2) l1 g0
//
// Units: q rad, q' rad/s, u N·m; x1..x3 kg·m², x4, x5 N·m·s/rad, x6, x7 N·m.
// The plant is const during a step (Derivatives is thread-safe); only events,
// applied between steps, change its parameters.

#include <cmath>
#include <optional>
#include <string>
#include <vector>

#include "racsim/core/channel.h"
#include "racsim/core/types.h"
#include "racsim/model/plant_config.h"

namespace racsim::model {

namespace detail {
// The trigonometry of the two angles: one sine-cosine pair per angle (GCC makes each pair one
// sincos call) and cos(q1 + q2) from the angle sum, instead of a third call: cuts the plant's
// evaluation (docs/performance.md). Agrees with std::cos(q1 + q2) to a few units in the last place.
struct ArmAngles {
  double s1, c1, s2, c2, c12;
  // Inline at every use: the plant's evaluation is on the integrator's chain, a call per stage costs time there.
  [[gnu::always_inline]] ArmAngles(double q1, double q2)
      : s1(std::sin(q1)), c1(std::cos(q1)), s2(std::sin(q2)), c2(std::cos(q2)), c12(c1 * c2 - s1 * s2) {}
};
}  // namespace detail

/// The seven physical parameters x1..x7 of (3.6.3), in SPEC 1.1 order.
using ArmX = Eigen::Matrix<double, 7, 1>;

/// Names of the parameters an event may change on this arm (physical or x1..x7).
std::vector<std::string> rigid2_event_parameters(const PlantConfig& cfg);

class RigidArm {
 public:
  static constexpr int kDof = 2;
  static constexpr bool kInputAffine = false;  // a new input re-evaluates the first stage (the thesis runs' bits)
  using State = Eigen::Matrix<double, 4, 1>;  ///< (q1, q2, q1', q2'), rad and rad/s

  RigidArm(const PlantConfig& cfg, const DisturbanceConfig& dist);

  int dof() const { return kDof; }
  /// The parameters the two-link regressors' true vectors are made of: x1..x7.
  const ArmX& parameters() const { return x_; }

  /// x1..x7 now (after the events applied so far).
  const ArmX& x() const { return x_; }

  /// M(q) (2x2, kg·m²).
  Mat2 mass(const Vec2& q) const;
  /// C(q, q') (2x2, N·m·s/rad), the choice that makes M' - 2C skew-symmetric.
  Mat2 coriolis(const Vec2& q, const Vec2& qd) const;
  /// g(q) (N·m).
  Vec2 gravity(const Vec2& q) const;
  /// D q' + Dc tanh(k q') (N·m).
  Vec2 friction(const Vec2& qd) const;
  /// d(t) (N·m).
  Vec2 disturbance(double t) const;

  /// State derivative under the held input u (N·m).
  State derivatives(double t, const State& s, const Vec2& u) const;
  State derivatives(double t, const State& s, const JVec& u) const { return derivatives(t, s, Vec2(u(0), u(1))); }

  // The link model as every arm offers it (design reports, check): n x n and n-vectors.
  JMat mass_matrix(const JVec& q) const { return mass(Vec2(q(0), q(1))); }
  JVec gravity_torque(const JVec& q) const { return gravity(Vec2(q(0), q(1))); }
  /// Viscous damping per joint (x4, x5), N·m·s/rad.
  JVec viscous() const { return Vec2(x_(3), x_(4)); }
  /// Its logged quantities: x1..x7 after the events (the run keeps the arm in place).
  void channels(ChannelList& c) const {
    c.push_back({"plant/x", "", "physical parameters x1..x7 (3.6.3), after events", 7, x_.data(),
                 {"x1 [kg*m^2]", "x2 [kg*m^2]", "x3 [kg*m^2]", "x4 [N*m*s/rad]", "x5 [N*m*s/rad]", "x6 [N*m]", "x7 [N*m]"}});
  }

  /// Event: parameter `name` (see event_parameters) := value, *= value or += value.
  using Op = ParamOp;
  void apply(const std::string& name, Op op, double value);

 private:
  void recompute_x();

  bool direct_;  // x given directly
  double m1_, m2_, l1_, l2_, g0_;
  Vec2 damping_;
  ArmX x_;
  Vec2 Dc_;
  double kc_;
  DisturbanceConfig dist_;
  Vec2 d_const_;
  Vec2 d_amp_;
  bool coulomb_ = false, disturbed_ = false;  // Coulomb friction on; a disturbance given
};

[[gnu::always_inline]] inline RigidArm::State RigidArm::derivatives(double t, const State& s, const Vec2& u) const {
  // Inline (here, not in rigid_arm.cpp): the integrator's seven stages call it without a call.
  // M, C q', g written out with each trig function evaluated once (the same
  // expressions as mass(), coriolis(), gravity(); the tests hold them equal).
  // Switched-off parts cost nothing: without Coulomb friction the viscous term alone,
  // without a disturbance no d(t) (subtracting a zero d changed no bit).
  const double qd1 = s(2), qd2 = s(3);
  const detail::ArmAngles a(s(0), s(1));
  const double c2 = a.c2, s2 = a.s2, c1 = a.c1, c12 = a.c12;
  const double m11 = x_(0) + 2 * x_(1) * c2 + x_(2), m12 = x_(0) + x_(1) * c2, m22 = x_(0);
  const double h = x_(1) * s2;
  double fr1 = x_(3) * qd1, fr2 = x_(4) * qd2;
  if (coulomb_) {
    fr1 += Dc_(0) * std::tanh(kc_ * qd1);
    fr2 += Dc_(1) * std::tanh(kc_ * qd2);
  }
  const double g2 = x_(5) * c12;
  double rhs1 = u(0) + h * qd2 * qd1 + h * (qd1 + qd2) * qd2 - fr1 - (g2 + x_(6) * c1);
  double rhs2 = u(1) - h * qd1 * qd1 - fr2 - g2;
  if (disturbed_) {
    const Vec2 d = disturbance(t);
    rhs1 -= d(0);
    rhs2 -= d(1);
  }
  // q'' = M⁻¹ rhs, closed form (M is symmetric positive definite).
  const double det = m11 * m22 - m12 * m12;
  State out;
  out << qd1, qd2, (m22 * rhs1 - m12 * rhs2) / det, (m11 * rhs2 - m12 * rhs1) / det;
  return out;
}

}  // namespace racsim::model
