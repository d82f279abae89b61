#include "racsim/model/rigid_arm.h"

#include <cmath>
#include <stdexcept>

namespace racsim::model {

std::vector<std::string> rigid2_event_parameters(const PlantConfig& cfg) {
  if (cfg.x) return {"x1", "x2", "x3", "x4", "x5", "x6", "x7"};
  return {"m1", "m2", "l1", "l2", "g0", "d1", "d2"};
}

RigidArm::RigidArm(const PlantConfig& cfg, const DisturbanceConfig& dist)
    : direct_(cfg.x.has_value()),
      m1_(cfg.m1), m2_(cfg.m2), l1_(cfg.l1), l2_(cfg.l2), g0_(cfg.g0),
      damping_(cfg.damping.at(0), cfg.damping.at(1)),
      Dc_(cfg.coulomb.Dc.at(0), cfg.coulomb.Dc.at(1)),
      kc_(cfg.coulomb.k),
      dist_(dist),
      d_const_(dist.constant.expand<Vec2>(kDof)),
      d_amp_(Vec2::Zero()) {
  if (dist.sine) d_amp_ = dist.sine->amplitude.expand<Vec2>(kDof);
  coulomb_ = Dc_(0) != 0.0 || Dc_(1) != 0.0;
  disturbed_ = dist_.sine.has_value() || d_const_(0) != 0.0 || d_const_(1) != 0.0;
  if (direct_) {
    for (int i = 0; i < 7; ++i) x_(i) = cfg.x->at(i);
  } else {
    recompute_x();
  }
}

void RigidArm::recompute_x() {
  x_(0) = l2_ * l2_ * m2_;
  x_(1) = l1_ * l2_ * m2_;
  x_(2) = l1_ * l1_ * (m1_ + m2_);
  x_(3) = damping_(0);
  x_(4) = damping_(1);
  x_(5) = m2_ * l2_ * g0_;
  x_(6) = (m1_ + m2_) * l1_ * g0_;
}

Mat2 RigidArm::mass(const Vec2& q) const {
  const double c2 = std::cos(q(1));
  Mat2 M;
  M << x_(0) + 2 * x_(1) * c2 + x_(2), x_(0) + x_(1) * c2,
       x_(0) + x_(1) * c2, x_(0);
  return M;
}

Mat2 RigidArm::coriolis(const Vec2& q, const Vec2& qd) const {
  const double h = x_(1) * std::sin(q(1));
  Mat2 C;
  C << -h * qd(1), -h * (qd(0) + qd(1)),
        h * qd(0), 0.0;
  return C;
}

Vec2 RigidArm::gravity(const Vec2& q) const {
  const detail::ArmAngles a(q(0), q(1));
  return Vec2(x_(5) * a.c12 + x_(6) * a.c1, x_(5) * a.c12);
}

Vec2 RigidArm::friction(const Vec2& qd) const {
  Vec2 f(x_(3) * qd(0), x_(4) * qd(1));
  if (coulomb_) {
    f(0) += Dc_(0) * std::tanh(kc_ * qd(0));
    f(1) += Dc_(1) * std::tanh(kc_ * qd(1));
  }
  return f;
}

Vec2 RigidArm::disturbance(double t) const {
  if (!dist_.sine) return d_const_;
  return d_const_ + d_amp_ * std::sin(dist_.sine->omega * t + dist_.sine->phase);
}

void RigidArm::apply(const std::string& name, Op op, double value) {
  double* p = nullptr;
  if (direct_) {
    if (name.size() == 2 && name[0] == 'x' && name[1] >= '1' && name[1] <= '7') p = &x_(name[1] - '1');
  } else if (name == "m1") p = &m1_;
  else if (name == "m2") p = &m2_;
  else if (name == "l1") p = &l1_;
  else if (name == "l2") p = &l2_;
  else if (name == "g0") p = &g0_;
  else if (name == "d1") p = &damping_(0);
  else if (name == "d2") p = &damping_(1);
  if (!p) throw std::invalid_argument("unknown plant parameter for an event: " + name);
  apply_op(*p, op, value);
  if (!direct_) recompute_x();
}

}  // namespace racsim::model
