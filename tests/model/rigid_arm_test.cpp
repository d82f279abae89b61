// Rigid arm identities: the dynamics equation, M symmetric positive definite,
// M' − 2C skew-symmetric, events changing the x parameters.
#include <gtest/gtest.h>

#include <random>

#include "racsim/model/rigid_arm.h"

namespace racsim::model {
namespace {

RigidArm thesis_arm() { return RigidArm(PlantConfig{}, DisturbanceConfig{}); }

TEST(RigidArm, ParametersFollowTheThesisFormulas) {
  const RigidArm arm = thesis_arm();
  const double m1 = 15.91, m2 = 11.36, l = 0.432, g = 9.81;
  EXPECT_DOUBLE_EQ(arm.x()(0), l * l * m2);
  EXPECT_DOUBLE_EQ(arm.x()(1), l * l * m2);
  EXPECT_DOUBLE_EQ(arm.x()(2), l * l * (m1 + m2));
  EXPECT_DOUBLE_EQ(arm.x()(3), 10.8);
  EXPECT_DOUBLE_EQ(arm.x()(4), 3.2);
  EXPECT_DOUBLE_EQ(arm.x()(5), m2 * l * g);
  EXPECT_DOUBLE_EQ(arm.x()(6), (m1 + m2) * l * g);
}

TEST(RigidArm, MassMatrixIsSymmetricPositiveDefinite) {
  const RigidArm arm = thesis_arm();
  for (double q2 = -3.0; q2 <= 3.0; q2 += 0.25) {
    const Mat2 M = arm.mass(Vec2(0.3, q2));
    EXPECT_DOUBLE_EQ(M(0, 1), M(1, 0));
    EXPECT_GT(M(0, 0), 0);
    EXPECT_GT(M.determinant(), 0);
  }
}

TEST(RigidArm, MdotMinus2CIsSkewSymmetric) {
  const RigidArm arm = thesis_arm();
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> U(-3, 3);
  for (int trial = 0; trial < 100; ++trial) {
    const Vec2 q(U(rng), U(rng)), qd(U(rng), U(rng));
    // M' along the motion by a central difference (independent of C).
    const double eps = 1e-6;
    const Mat2 Mdot = (arm.mass(q + eps * qd) - arm.mass(q - eps * qd)) / (2 * eps);
    const Mat2 N = Mdot - 2 * arm.coriolis(q, qd);
    EXPECT_LT((N + N.transpose()).cwiseAbs().maxCoeff(), 1e-7) << "q = " << q.transpose();
    EXPECT_GT(N.cwiseAbs().maxCoeff(), 1e-3);  // skew, not zero
  }
}

TEST(RigidArm, DerivativesSatisfyTheEquationOfMotion) {
  PlantConfig cfg;
  cfg.coulomb.Dc = {2.0, 1.0};
  DisturbanceConfig d;
  d.constant = Diag(std::vector<double>{0.5, -0.25});
  d.sine = SineDisturbanceConfig{Diag(std::vector<double>{1.0, 2.0}), 3.0, 0.1};
  const RigidArm arm(cfg, d);
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> U(-2, 2);
  for (int trial = 0; trial < 50; ++trial) {
    RigidArm::State s;
    s << U(rng), U(rng), U(rng), U(rng);
    const Vec2 u(50 * U(rng), 20 * U(rng));
    const double t = std::abs(U(rng));
    const auto xd = arm.derivatives(t, s, u);
    const Vec2 q = s.head<2>(), qd = s.tail<2>(), qdd = xd.tail<2>();
    EXPECT_EQ(xd.head<2>(), qd);
    // M q'' + C q' + D q' + Dc tanh(k q') + g + d = u, written out independently.
    Vec2 lhs = arm.mass(q) * qdd + arm.coriolis(q, qd) * qd + arm.gravity(q);
    lhs(0) += 10.8 * qd(0) + 2.0 * std::tanh(1000 * qd(0)) + 0.5 + 1.0 * std::sin(3 * t + 0.1);
    lhs(1) += 3.2 * qd(1) + 1.0 * std::tanh(1000 * qd(1)) - 0.25 + 2.0 * std::sin(3 * t + 0.1);
    EXPECT_LT((lhs - u).cwiseAbs().maxCoeff(), 1e-10);
  }
}

TEST(RigidArm, MassEventsChangeTheParameters) {
  RigidArm arm = thesis_arm();
  const ArmX before = arm.x();
  arm.apply("m2", RigidArm::Op::scale, 2.0);
  EXPECT_DOUBLE_EQ(arm.x()(0), 2 * before(0));
  EXPECT_DOUBLE_EQ(arm.x()(5), 2 * before(5));
  EXPECT_DOUBLE_EQ(arm.x()(3), before(3));
  arm.apply("m2", RigidArm::Op::scale, 0.5);
  EXPECT_EQ(arm.x(), before);  // exact: scaling by 2 and 1/2 is exact in binary
  arm.apply("m2", RigidArm::Op::add, 5.0);
  EXPECT_DOUBLE_EQ(arm.x()(0), 0.432 * 0.432 * 16.36);
  EXPECT_THROW(arm.apply("x1", RigidArm::Op::set, 1.0), std::invalid_argument);

  PlantConfig direct;
  direct.x = std::vector<double>{1, 2, 3, 4, 5, 6, 7};
  RigidArm d(direct, DisturbanceConfig{});
  d.apply("x4", RigidArm::Op::set, 40.0);
  EXPECT_EQ(d.x()(3), 40.0);
  EXPECT_THROW(d.apply("m2", RigidArm::Op::set, 1.0), std::invalid_argument);
}

}  // namespace
}  // namespace racsim::model
