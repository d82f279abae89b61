// W x equals M(q) a + C(q, q') v + D v + g(q) at random states (3.4.11).
#include <gtest/gtest.h>

#include <random>

#include "racsim/model/regressor.h"

namespace racsim::model {
namespace {

TEST(CoupledRegressor7, ReproducesTheDynamicsAtRandomStates) {
  const CoupledRegressor7 W;
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> U(-3, 3), M(5, 20);
  for (int trial = 0; trial < 200; ++trial) {
    RigidArmConfig cfg;
    cfg.m1 = M(rng);
    cfg.m2 = M(rng);
    cfg.damping = {U(rng) + 5, U(rng) + 5};
    const RigidArm arm(cfg, DisturbanceConfig{});
    const Vec2 q(U(rng), U(rng)), qd(U(rng), U(rng)), v(U(rng), U(rng)), a(U(rng), U(rng));
    RegressorMat Wm(2, 7);
    W.evaluate(q, qd, v, a, Wm);
    const Vec2 lhs = Wm * W.true_parameters(arm.x());
    const Vec2 rhs = arm.mass(q) * a + arm.coriolis(q, qd) * v + Vec2(arm.x()(3) * v(0), arm.x()(4) * v(1)) +
                     arm.gravity(q);
    EXPECT_LT((lhs - rhs).cwiseAbs().maxCoeff(), 1e-10 * (1 + rhs.cwiseAbs().maxCoeff()));
  }
}

TEST(CoupledRegressor7, TrueVectorScalesTheGravityColumns) {
  const RigidArm arm(RigidArmConfig{}, DisturbanceConfig{});
  const ParamVec p = CoupledRegressor7().true_parameters(arm.x());
  ASSERT_EQ(p.size(), 7);
  EXPECT_DOUBLE_EQ(p(5), arm.x()(5) / 10);
  EXPECT_DOUBLE_EQ(p(6), arm.x()(6) / 20);
  EXPECT_EQ(make_regressor("coupled7")->size(), 7);
  EXPECT_THROW(make_regressor("nope"), std::invalid_argument);
}

}  // namespace
}  // namespace racsim::model
