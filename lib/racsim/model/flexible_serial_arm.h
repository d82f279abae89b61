#pragma once
// A serial arm of n joints with flexible joints (Spong's model, SPEC 1.2 for
// any n): the link side is the serial arm (serial_arm.h) driven by the springs,
// each joint an actuator of its own:
//
//   M(ql) ql'' + C ql' + g(ql) + f(ql') + d(t) = Kc v,     v = N⁻¹ qa − ql
//   Ja qa'' + Ba qa' + N⁻¹ Kc v + Fc tanh(kf qa')   = ua
//
// per joint N, Kc, Ja, Ba, Fc (plant keys as flexible2). State (ql, qa, ql', qa').
// The link side's standard parameters carry armature and viscous columns, so
// that a regressor's true vector can hold the reflected actuator terms (6.3.5).

#include <memory>

#include "racsim/model/plant_config.h"
#include "racsim/model/serial_arm.h"

namespace racsim::model {

class FlexibleSerialArm {
 public:
  static constexpr int kDof = Eigen::Dynamic;
  using State = Eigen::Matrix<double, Eigen::Dynamic, 1, 0, 4 * kMaxJoints, 1>;

  FlexibleSerialArm(const PlantConfig& cfg, std::shared_ptr<const SerialDescription> d, const DisturbanceConfig& dist);

  int dof() const { return n_; }
  State derivatives(double t, const State& x, const JVec& ua) const;
  /// Actuator angles that hold the arm at rest at ql: qa = N (ql + Kc⁻¹ g(ql)).
  JVec resting_actuators(const JVec& ql) const;
  void apply(const std::string& name, ParamOp op, double value) { link_.apply(name, op, value); }

  const SerialArm& link() const { return link_; }
  const JVec& N() const { return N_; }
  const JVec& Ja() const { return Ja_; }
  const JVec& Ba() const { return Ba_; }
  const JVec& Kc() const { return Kc_; }
  double stiffest_rate() const { return (Fc_ * kf_).cwiseQuotient(Ja_).maxCoeff(); }

  /// The drive columns of the link side's parameters: armature and viscous always (Je, Be).
  static DriveTerms link_terms(const SerialDescription& d) { return {true, true, d.drive_terms().coulomb}; }

 private:
  SerialArm link_;
  int n_;
  JVec N_, Ja_, Ba_, Kc_, Fc_;
  double kf_;
};

}  // namespace racsim::model
