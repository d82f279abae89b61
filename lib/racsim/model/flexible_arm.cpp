#include "racsim/model/flexible_arm.h"

#include <cmath>

namespace racsim::model {

FlexibleArm::FlexibleArm(const RigidArmConfig& cfg, const DisturbanceConfig& dist)
    : link_(cfg, dist),
      N_(cfg.N.expand<Vec2>(kJoints)),
      Ja_(cfg.Ja.expand<Vec2>(kJoints)),
      Ba_(cfg.Ba.expand<Vec2>(kJoints)),
      Kc_(cfg.Kc.expand<Vec2>(kJoints)),
      Fc_(cfg.Fc.expand<Vec2>(kJoints)),
      kf_(cfg.kf) {}

FlexibleArm::State FlexibleArm::derivatives(double t, const State& s, const Vec2& ua) const {
  const Vec2 ql = s.segment<2>(0), qa = s.segment<2>(2), qld = s.segment<2>(4), qad = s.segment<2>(6);
  const Vec2 v = qa.cwiseQuotient(N_) - ql;
  const Vec2 spring = Kc_.cwiseProduct(v);
  // Link side: the rigid arm with the spring torque as its input.
  RigidArm::State link;
  link << ql, qld;
  const RigidArm::State dl = link_.derivatives(t, link, spring);
  // Actuators.
  Vec2 qadd;
  for (int i = 0; i < kJoints; ++i)
    qadd(i) = (ua(i) - Ba_(i) * qad(i) - spring(i) / N_(i) - Fc_(i) * std::tanh(kf_ * qad(i))) / Ja_(i);
  State out;
  out << qld, qad, dl.tail<2>(), qadd;
  return out;
}

Vec2 FlexibleArm::resting_actuators(const Vec2& ql) const {
  return N_.cwiseProduct(ql + link_.gravity(ql).cwiseQuotient(Kc_));
}

FlexDesign flex_design(const FlexibleArm& a, const Vec2& Kcv, const Vec2& Kcp, const Vec2& Knt) {
  FlexDesign d;
  const Vec2 N = a.N(), Kc = a.Kc(), Ja = a.Ja(), Ba = a.Ba();
  d.Kt = torque_gain(N, Kc, Kcp);
  d.Pu = Knt.cwiseQuotient(d.Kt);
  d.wn_uncompensated = Kc.cwiseQuotient(N.cwiseProduct(N).cwiseProduct(Ja)).cwiseSqrt();
  const Vec2 Jc = N.cwiseProduct(N).cwiseProduct(Ja).cwiseQuotient(d.Kt);
  const Vec2 Cc = N.cwiseProduct(N.cwiseProduct(Ba) + Kcv).cwiseQuotient(d.Kt);
  d.wn = Kc.cwiseQuotient(Jc).cwiseSqrt();
  d.zeta = Cc.cwiseQuotient(2 * Jc.cwiseProduct(Kc).cwiseSqrt());
  return d;
}

Vec2 torque_gain(const Vec2& N, const Vec2& K, const Vec2& Kcp) {
  return (K.cwiseQuotient(N) + Kcp).cwiseQuotient(K).cwiseProduct(N);
}

ParamVec flexible_true_parameters(const Regressor& W, const FlexibleArm& arm, const Vec2& Kcp) {
  ParamVec p = W.true_parameters(arm.link().x());
  if (p.size() == 11) {
    const Vec2 n2 = arm.N().cwiseProduct(arm.N()).cwiseQuotient(torque_gain(arm.N(), arm.Kc(), Kcp));
    JointRegressor11::add_actuator(p, n2.cwiseProduct(arm.Ja()), n2.cwiseProduct(arm.Ba()));
  }
  return p;
}

}  // namespace racsim::model
