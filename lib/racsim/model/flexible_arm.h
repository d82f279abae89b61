#pragma once
// Flexible-joint two-link arm (SPEC 1.2, thesis (6.2.1)-(6.2.2), (6.6.1)-(6.6.2)):
//
//   M(ql) ql'' + C ql' + D ql' + g(ql) + d(t) = Kc v,        v = N⁻¹ qa − ql
//   Ja qa'' + Ba qa' + N⁻¹ Kc v + Fc tanh(kf qa')   = ua
//
// The link side is the rigid arm (rigid_arm.h) driven by the spring torque
// Kc v. State (ql1, ql2, qa1, qa2, ql1', ql2', qa1', qa2'). The friction slope
// Fc kf on Ja makes the plant stiff near qa' = 0 (Ja/(Fc kf) = 2 µs for the
// thesis values): integrate it with rk45_adaptive, or a very small fixed step.

#include "racsim/model/regressor.h"
#include "racsim/model/rigid_arm.h"

namespace racsim::model {

class FlexibleArm {
 public:
  using State = Eigen::Matrix<double, 8, 1>;
  FlexibleArm(const RigidArmConfig& cfg, const DisturbanceConfig& dist);

  State derivatives(double t, const State& s, const Vec2& ua) const;
  /// Actuator angles that hold the arm at rest at ql: qa = N (ql + Kc⁻¹ g(ql)).
  Vec2 resting_actuators(const Vec2& ql) const;
  void apply(const std::string& name, ParamOp op, double value) { link_.apply(name, op, value); }

  const RigidArm& link() const { return link_; }
  const Vec2& N() const { return N_; }
  const Vec2& Ja() const { return Ja_; }
  const Vec2& Ba() const { return Ba_; }
  const Vec2& Kc() const { return Kc_; }
  /// The stiffest rate of the actuator dynamics, Fc kf / Ja (1/s): what a fixed explicit step must resolve.
  double stiffest_rate() const { return (Fc_ * kf_).cwiseQuotient(Ja_).maxCoeff(); }

 private:
  RigidArm link_;
  Vec2 N_, Ja_, Ba_, Kc_, Fc_;
  double kf_;
};

/// The flexibility compensator's design quantities, per joint (6.2.16)-(6.2.24):
///   K_t = (N⁻¹ Kc + K_cp) Kc⁻¹ N,  P_u = K_nt K_t⁻¹,
///   uncompensated prefilter ωn = sqrt(Kc / (N² Ja)),
///   compensated J_c = N² K_t⁻¹ Ja, C_c = N K_t⁻¹ (N Ba + K_cv): ωn = sqrt(Kc/J_c), ζ = C_c / (2 sqrt(J_c Kc)).
/// The analysis needs ζ > 1/√3 (6.4 remark 5).
struct FlexDesign {
  Vec2 Kt, Pu, wn_uncompensated, wn, zeta;
};
FlexDesign flex_design(const FlexibleArm& arm, const Vec2& Kcv, const Vec2& Kcp, const Vec2& Knt);

/// (N⁻¹ K + K_cp) K⁻¹ N per joint (6.2.16): K_t for the true stiffness K = Kc, and K_nt
/// for a nominal stiffness K = K_nc.
Vec2 torque_gain(const Vec2& N, const Vec2& K, const Vec2& Kcp);

/// The regressor's true parameter vector on the flexible arm under a compensator
/// with K_cp: the link side's, and for the 11-parameter regressor the reflected
/// actuator terms Je = K_t⁻¹ N² Ja, Be = K_t⁻¹ N² Ba (6.3.5) added.
ParamVec flexible_true_parameters(const Regressor& W, const FlexibleArm& arm, const Vec2& Kcp);

}  // namespace racsim::model
