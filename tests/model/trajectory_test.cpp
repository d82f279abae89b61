// Trajectories: derivatives agree with finite differences; the quintic move
// starts and ends at rest at its end points.
#include <gtest/gtest.h>

#include "racsim/model/trajectory.h"

namespace racsim::model {
namespace {

Trajectory make() {
  JointTrajectoryConfig j1, j2;
  j1.cos = {CosineTerm{0.2, 1.0, 5.0, 0.3}, CosineTerm{0.0, -0.5, 2.0, 0.0}};
  j2.quintic = QuinticMove{-0.5, 1.0, 0.5, 2.5};
  return Trajectory({j1, j2});
}

TEST(Trajectory, DerivativesMatchFiniteDifferences) {
  const Trajectory tr = make();
  const double h = 1e-5;
  for (double t = 0.05; t < 3.0; t += 0.137) {
    const auto r = tr.at(t), rp = tr.at(t + h), rm = tr.at(t - h);
    EXPECT_LT(((rp.r - rm.r) / (2 * h) - r.rd).cwiseAbs().maxCoeff(), 1e-6) << t;
    EXPECT_LT(((rp.rd - rm.rd) / (2 * h) - r.rdd).cwiseAbs().maxCoeff(), 1e-5) << t;
  }
}

TEST(Trajectory, CosineSumValues) {
  const auto r = make().at(0.0);
  EXPECT_DOUBLE_EQ(r.r(0), 0.2 + std::cos(0.3) - 0.5);
}

TEST(Trajectory, CosineOnlyPathsAreTheGeneralSumsBitForBit) {
  // at() sums cosine-only references from flat arrays (one term per joint, or several); joint(),
  // the general sum, must give the same bits, with the derivatives matching finite differences too.
  JointTrajectoryConfig one1, one2, many;
  one1.cos = {CosineTerm{0.1, 1.0, 5.0, 0.0}};
  one2.cos = {CosineTerm{-0.3, 0.7, 3.0, 0.4}};
  many.cos = {CosineTerm{0.2, 1.0, 5.0, 0.3}, CosineTerm{0.0, -0.5, 2.0, 0.0}, CosineTerm{0.05, 0.1, 11.0, 1.0}};
  for (const Trajectory& tr : {Trajectory({one1, one2}), Trajectory({many, one1}), Trajectory({one2})}) {
    for (double t = 0.0; t < 4.0; t += 0.0173) {
      Eigen::VectorXd r(tr.dof()), rd(tr.dof()), rdd(tr.dof());
      tr.at(t, r, rd, rdd);
      for (int i = 0; i < tr.dof(); ++i) {
        double r0, rd0, rdd0;
        tr.joint(i, t, &r0, &rd0, &rdd0);
        ASSERT_EQ(r(i), r0) << "joint " << i << " t " << t;
        ASSERT_EQ(rd(i), rd0);
        ASSERT_EQ(rdd(i), rdd0);
      }
      const double h = 1e-5;
      const auto p = tr.at(t + h), m = tr.at(t - h);
      EXPECT_LT(((p.r - m.r) / (2 * h) - rd).cwiseAbs().maxCoeff(), 1e-6);
    }
  }
}

TEST(Trajectory, QuinticMoveEndsAtRest) {
  const Trajectory tr = make();
  for (double t : {0.0, 0.5, 2.5, 4.0}) {
    const auto r = tr.at(t);
    EXPECT_DOUBLE_EQ(r.r(1), t <= 0.5 ? -0.5 : 1.0);
    EXPECT_EQ(r.rd(1), 0.0);
    EXPECT_EQ(r.rdd(1), 0.0);
  }
  EXPECT_NEAR(tr.at(1.5).r(1), 0.25, 1e-15);  // midpoint of the move
}

TEST(Trajectory, FilteredStepSolvesTheReferenceModel) {
  // y'' + κ1 y' + κ2 (y − A) = 0 after t0, at rest at t0, settling at A; under-,
  // over- and critically damped.
  for (const double k1 : {4.0, 20.0, 50.0}) {
    const FilteredStep f{0.8, 0.5, k1, 100.0};
    SCOPED_TRACE(k1);
    double y, yd, ydd;
    filtered_step(f, 0.5, &y, &yd, &ydd);
    EXPECT_NEAR(y, 0, 1e-15);
    EXPECT_NEAR(yd, 0, 1e-12);
    EXPECT_NEAR(ydd, 0.8 * 100, 1e-9);  // the step's first effect: y'' = κ2 A
    for (double t = 0.51; t < 3; t += 0.07) {
      filtered_step(f, t, &y, &yd, &ydd);
      EXPECT_NEAR(ydd + k1 * yd + 100 * (y - 0.8), 0, 1e-9);
      double yp, ydp, yddp, ym, ydm, yddm;
      filtered_step(f, t + 1e-6, &yp, &ydp, &yddp);
      filtered_step(f, t - 1e-6, &ym, &ydm, &yddm);
      EXPECT_NEAR((yp - ym) / 2e-6, yd, 1e-6);
      EXPECT_NEAR((ydp - ydm) / 2e-6, ydd, 1e-5);
    }
    filtered_step(f, 20, &y, &yd, &ydd);
    EXPECT_NEAR(y, 0.8, 1e-9);
    filtered_step(f, 0.2, &y, &yd, &ydd);
    EXPECT_EQ(y, 0.0);  // before t0
  }
}

}  // namespace
}  // namespace racsim::model
