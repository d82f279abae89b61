#include "racsim/model/flexible_arm.h"

#include <cmath>

namespace racsim::model {

FlexibleArm::FlexibleArm(const PlantConfig& cfg, const DisturbanceConfig& dist)
    : link_(cfg, dist),
      N_(cfg.N.expand<Vec2>(kDof)),
      Ja_(cfg.Ja.expand<Vec2>(kDof)),
      Ba_(cfg.Ba.expand<Vec2>(kDof)),
      Kc_(cfg.Kc.expand<Vec2>(kDof)),
      Fc_(cfg.Fc.expand<Vec2>(kDof)),
      Nj_(N_), Jaj_(Ja_), Baj_(Ba_), Kcj_(Kc_),
      kf_(cfg.kf) {}

FlexibleArm::State FlexibleArm::derivatives(double t, const State& s, const JVec& ua) const {
  const Vec2 ql = s.segment<2>(0), qa = s.segment<2>(2), qld = s.segment<2>(4), qad = s.segment<2>(6);
  const Vec2 v = qa.cwiseQuotient(N_) - ql;
  const Vec2 spring = Kc_.cwiseProduct(v);
  // Link side: the rigid arm with the spring torque as its input.
  RigidArm::State link;
  link << ql, qld;
  const RigidArm::State dl = link_.derivatives(t, link, spring);
  // Actuators.
  Vec2 qadd;
  for (int i = 0; i < kDof; ++i)
    qadd(i) = (ua(i) - Ba_(i) * qad(i) - spring(i) / N_(i) - Fc_(i) * std::tanh(kf_ * qad(i))) / Ja_(i);
  State out;
  out << qld, qad, dl.tail<2>(), qadd;
  return out;
}

JVec FlexibleArm::resting_actuators(const JVec& ql) const {
  const Vec2 q(ql(0), ql(1));
  return N_.cwiseProduct(q + link_.gravity(q).cwiseQuotient(Kc_));
}

FlexDesign flex_design(const JVec& N, const JVec& Kc, const JVec& Ja, const JVec& Ba, const JVec& Kcv,
                       const JVec& Kcp, const JVec& Knt) {
  FlexDesign d;
  d.Kt = torque_gain(N, Kc, Kcp);
  d.Pu = Knt.cwiseQuotient(d.Kt);
  d.wn_uncompensated = Kc.cwiseQuotient(N.cwiseProduct(N).cwiseProduct(Ja)).cwiseSqrt();
  const JVec Jc = N.cwiseProduct(N).cwiseProduct(Ja).cwiseQuotient(d.Kt);
  const JVec Cc = N.cwiseProduct(N.cwiseProduct(Ba) + Kcv).cwiseQuotient(d.Kt);
  d.wn = Kc.cwiseQuotient(Jc).cwiseSqrt();
  d.zeta = Cc.cwiseQuotient(2 * Jc.cwiseProduct(Kc).cwiseSqrt());
  return d;
}

JVec torque_gain(const JVec& N, const JVec& K, const JVec& Kcp) {
  return (K.cwiseQuotient(N) + Kcp).cwiseQuotient(K).cwiseProduct(N);
}

PlantParameters flexible_plant_parameters(const ParamVec& link, const JVec& N, const JVec& Kc, const JVec& Ja,
                                          const JVec& Ba, const JVec& Kcp) {
  const JVec n2 = N.cwiseProduct(N).cwiseQuotient(torque_gain(N, Kc, Kcp));
  return {link, n2.cwiseProduct(Ja), n2.cwiseProduct(Ba)};
}

}  // namespace racsim::model
