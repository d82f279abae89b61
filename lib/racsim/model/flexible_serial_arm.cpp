#include "racsim/model/flexible_serial_arm.h"

#include <cmath>

namespace racsim::model {

FlexibleSerialArm::FlexibleSerialArm(const PlantConfig& cfg, std::shared_ptr<const SerialDescription> d,
                                     const DisturbanceConfig& dist)
    : link_(d, dist, link_terms(*d)), n_(link_.dof()), kf_(cfg.kf) {
  N_ = cfg.N.expand<JVec>(n_);
  Ja_ = cfg.Ja.expand<JVec>(n_);
  Ba_ = cfg.Ba.expand<JVec>(n_);
  Kc_ = cfg.Kc.expand<JVec>(n_);
  Fc_ = cfg.Fc.expand<JVec>(n_);
}

FlexibleSerialArm::State FlexibleSerialArm::derivatives(double t, const State& x, const JVec& ua) const {
  const int n = n_;
  const JVec ql = x.segment(0, n), qa = x.segment(n, n), qld = x.segment(2 * n, n), qad = x.segment(3 * n, n);
  const JVec spring = Kc_.cwiseProduct(qa.cwiseQuotient(N_) - ql);
  SerialArm::State link(2 * n);
  link << ql, qld;
  const SerialArm::State dl = link_.derivatives(t, link, spring);
  State out(4 * n);
  out.segment(0, n) = qld;
  out.segment(n, n) = qad;
  out.segment(2 * n, n) = dl.tail(n);
  for (int i = 0; i < n; ++i)
    out(3 * n + i) = (ua(i) - Ba_(i) * qad(i) - spring(i) / N_(i) - Fc_(i) * std::tanh(kf_ * qad(i))) / Ja_(i);
  return out;
}

JVec FlexibleSerialArm::resting_actuators(const JVec& ql) const {
  return N_.cwiseProduct(ql + link_.gravity_torque(ql).cwiseQuotient(Kc_));
}

}  // namespace racsim::model
