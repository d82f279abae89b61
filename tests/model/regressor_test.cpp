// W x equals M(q) a + C(q, q') v + D v + g(q) at random states (3.4.11).
#include <gtest/gtest.h>

#include <random>

#include "racsim/model/regressor.h"
#include "racsim/model/rigid_arm.h"

namespace racsim::model {
namespace {

TEST(CoupledRegressor7, ReproducesTheDynamicsAtRandomStates) {
  const CoupledRegressor7 W;
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> U(-3, 3), M(5, 20);
  for (int trial = 0; trial < 200; ++trial) {
    PlantConfig cfg;
    cfg.m1 = M(rng);
    cfg.m2 = M(rng);
    cfg.damping = {U(rng) + 5, U(rng) + 5};
    const RigidArm arm(cfg, DisturbanceConfig{});
    const Vec2 q(U(rng), U(rng)), qd(U(rng), U(rng)), v(U(rng), U(rng)), a(U(rng), U(rng));
    RegressorMat Wm(2, 7);
    W.evaluate(q, qd, v, a, Wm);
    const Vec2 lhs = Wm * W.true_parameters({arm.x(), {}, {}});
    const Vec2 rhs = arm.mass(q) * a + arm.coriolis(q, qd) * v + Vec2(arm.x()(3) * v(0), arm.x()(4) * v(1)) +
                     arm.gravity(q);
    EXPECT_LT((lhs - rhs).cwiseAbs().maxCoeff(), 1e-10 * (1 + rhs.cwiseAbs().maxCoeff()));
  }
}

// M a + C v + D w + g for random plant parameters, with w the damping argument.
struct Case {
  RigidArm arm;
  Vec2 q, qd, v, a;
};
std::vector<Case> random_cases(int n) {
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> U(-3, 3), M(5, 20);
  std::vector<Case> out;
  for (int i = 0; i < n; ++i) {
    PlantConfig cfg;
    cfg.m1 = M(rng);
    cfg.m2 = M(rng);
    cfg.l1 = 0.2 + 0.05 * M(rng) / 5;
    cfg.damping = {U(rng) + 5, U(rng) + 5};
    out.push_back({RigidArm(cfg, DisturbanceConfig{}), Vec2(U(rng), U(rng)), Vec2(U(rng), U(rng)),
                   Vec2(U(rng), U(rng)), Vec2(U(rng), U(rng))});
  }
  return out;
}

TEST(JointRegressor10, ReproducesTheDynamicsWithDampingOnQdot) {
  const JointRegressor10 W;
  for (const auto& c : random_cases(200)) {
    RegressorMat Wm(2, 10);
    W.evaluate(c.q, c.qd, c.v, c.a, Wm);
    const Vec2 lhs = Wm * W.true_parameters({c.arm.x(), {}, {}});
    const Vec2 rhs = c.arm.mass(c.q) * c.a + c.arm.coriolis(c.q, c.qd) * c.v +
                     Vec2(c.arm.x()(3) * c.qd(0), c.arm.x()(4) * c.qd(1)) + c.arm.gravity(c.q);
    EXPECT_LT((lhs - rhs).cwiseAbs().maxCoeff(), 1e-10 * (1 + rhs.cwiseAbs().maxCoeff()));
    // Joint-wise: row 1 uses columns 1-6 only, row 2 columns 7-10 only.
    EXPECT_EQ(Wm.block(0, 6, 1, 4).cwiseAbs().sum(), 0.0);
    EXPECT_EQ(Wm.block(1, 0, 1, 6).cwiseAbs().sum(), 0.0);
  }
}

TEST(JointRegressor11, ReproducesTheDynamicsWithTheReflectedActuatorTerms) {
  // W x = M a + C v + D q' + g + diag(Je) a + diag(Be) q' (6.6.11)-(6.6.12), (6.3.5).
  const JointRegressor11 W;
  const Vec2 Je(0.003, 0.004), Be(0.01, 0.02);
  for (const auto& c : random_cases(100)) {
    RegressorMat Wm(2, 11);
    W.evaluate(c.q, c.qd, c.v, c.a, Wm);
    const ParamVec p = W.true_parameters({c.arm.x(), Je, Be});
    const Vec2 rhs = c.arm.mass(c.q) * c.a + c.arm.coriolis(c.q, c.qd) * c.v +
                     Vec2(c.arm.x()(3) * c.qd(0), c.arm.x()(4) * c.qd(1)) + c.arm.gravity(c.q) +
                     Je.cwiseProduct(c.a) + Be.cwiseProduct(c.qd);
    const Vec2 lhs = Wm * p;
    EXPECT_LT((lhs - rhs).cwiseAbs().maxCoeff(), 1e-10 * (1 + rhs.cwiseAbs().maxCoeff()));
  }
}

TEST(DecoupledRegressor4, IsTheDiagonalModel) {
  const DecoupledRegressor4 W;
  for (const auto& c : random_cases(50)) {
    RegressorMat Wm(2, 4);
    W.evaluate(c.q, c.qd, c.v, c.a, Wm);
    ParamVec p(4);
    p << 2.0, 0.5, 3.0, 1.5;  // M_d = diag(2, 0.5), D = diag(3, 1.5)
    const Vec2 u = Wm * p;
    EXPECT_NEAR(u(0), 2.0 * c.a(0) + 3.0 * c.v(0), 1e-12);
    EXPECT_NEAR(u(1), 0.5 * c.a(1) + 1.5 * c.v(1), 1e-12);
  }
  const ParamVec t = W.true_parameters({RigidArm(PlantConfig{}, DisturbanceConfig{}).x(), {}, {}});
  const ArmX x = RigidArm(PlantConfig{}, DisturbanceConfig{}).x();
  EXPECT_DOUBLE_EQ(t(0), x(0) + x(2));  // M11 averaged over q2
  EXPECT_DOUBLE_EQ(t(1), x(0));
}

TEST(CoupledRegressor7, TrueVectorScalesTheGravityColumns) {
  const RigidArm arm(PlantConfig{}, DisturbanceConfig{});
  const ParamVec p = CoupledRegressor7().true_parameters({arm.x(), {}, {}});
  ASSERT_EQ(p.size(), 7);
  EXPECT_DOUBLE_EQ(p(5), arm.x()(5) / 10);
  EXPECT_DOUBLE_EQ(p(6), arm.x()(6) / 20);
  EXPECT_EQ(TwoLinkRegressors().make("coupled7")->size(), 7);
  EXPECT_THROW(TwoLinkRegressors().make("nope"), std::invalid_argument);
}

}  // namespace
}  // namespace racsim::model
