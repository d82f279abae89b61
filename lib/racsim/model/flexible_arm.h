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
//
// Below it, what every flexible-joint arm shares (any n): the compensator's
// design quantities and the regressor's true vector with the reflected
// actuator terms.

#include "racsim/model/regressor.h"
#include "racsim/model/rigid_arm.h"

namespace racsim::model {

class FlexibleArm {
 public:
  static constexpr int kDof = 2;
  using State = Eigen::Matrix<double, 8, 1>;
  FlexibleArm(const PlantConfig& cfg, const DisturbanceConfig& dist);

  int dof() const { return kDof; }
  State derivatives(double t, const State& s, const JVec& ua) const;
  /// Actuator angles that hold the arm at rest at ql: qa = N (ql + Kc⁻¹ g(ql)).
  JVec resting_actuators(const JVec& ql) const;
  void apply(const std::string& name, ParamOp op, double value) { link_.apply(name, op, value); }

  const RigidArm& link() const { return link_; }
  const JVec& N() const { return Nj_; }
  const JVec& Ja() const { return Jaj_; }
  const JVec& Ba() const { return Baj_; }
  const JVec& Kc() const { return Kcj_; }
  /// The stiffest rate of the actuator dynamics, Fc kf / Ja (1/s): what a fixed explicit step must resolve.
  double stiffest_rate() const { return (Fc_ * kf_).cwiseQuotient(Ja_).maxCoeff(); }

 private:
  RigidArm link_;
  Vec2 N_, Ja_, Ba_, Kc_, Fc_;
  JVec Nj_, Jaj_, Baj_, Kcj_;
  double kf_;
};

/// The flexibility compensator's design quantities, per joint (6.2.16)-(6.2.24):
///   K_t = (N⁻¹ Kc + K_cp) Kc⁻¹ N,  P_u = K_nt K_t⁻¹,
///   uncompensated prefilter ωn = sqrt(Kc / (N² Ja)),
///   compensated J_c = N² K_t⁻¹ Ja, C_c = N K_t⁻¹ (N Ba + K_cv): ωn = sqrt(Kc/J_c), ζ = C_c / (2 sqrt(J_c Kc)).
/// The analysis needs ζ > 1/√3 (6.4 remark 5).
struct FlexDesign {
  JVec Kt, Pu, wn_uncompensated, wn, zeta;
};
FlexDesign flex_design(const JVec& N, const JVec& Kc, const JVec& Ja, const JVec& Ba, const JVec& Kcv,
                       const JVec& Kcp, const JVec& Knt);

/// (N⁻¹ K + K_cp) K⁻¹ N per joint (6.2.16): K_t for the true stiffness K = Kc, and K_nt
/// for a nominal stiffness K = K_nc.
JVec torque_gain(const JVec& N, const JVec& K, const JVec& Kcp);

/// The plant parameters a regressor's true vector is made of on a flexible-joint arm
/// under a compensator with K_cp: the link side's, and the reflected actuator terms
/// Je = K_t⁻¹ N² Ja, Be = K_t⁻¹ N² Ba (6.3.5).
PlantParameters flexible_plant_parameters(const ParamVec& link, const JVec& N, const JVec& Kc, const JVec& Ja,
                                          const JVec& Ba, const JVec& Kcp);

}  // namespace racsim::model
