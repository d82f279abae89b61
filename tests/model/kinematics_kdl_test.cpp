// racsim's kinematics (model/kinematics.h) against KDL's solvers at random states: the pose
// (ChainFkSolverPos_recursive), the Jacobian (ChainJntToJacSolver) and J'q'
// (ChainJntToJacDotSolver, its default HYBRID representation). KDL's conventions, which racsim's
// match: the Jacobian and J'q' of the chain's tip frame with the tip's origin as reference point,
// in the base's coordinates, linear rows (KDL's Twist.vel) above angular (Twist.rot). A tool is a
// fixed segment after the tool's link; a tool on a middle link, the chain cut after that link.
#include <gtest/gtest.h>

#include <kdl/chainfksolverpos_recursive.hpp>
#include <kdl/chainjnttojacdotsolver.hpp>
#include <kdl/chainjnttojacsolver.hpp>

#include <random>

#include "kdl_chain.h"
#include "racsim/io/scenario_yaml.h"
#include "racsim/model/kinematics.h"
#include "racsim/model/serial_description.h"
#include "serial_fixtures.h"

namespace racsim::model {
namespace {

// The KDL chain of links 0..tool.link of `full` (one segment per link, or two for Craig's table:
// `per_link`), then the tool as a fixed segment.
KDL::Chain tool_chain(const KDL::Chain& full, int per_link, const ToolFrame& tool) {
  KDL::Chain c;
  for (int s = 0; s < per_link * (tool.link + 1); ++s) c.addSegment(full.getSegment(static_cast<unsigned>(s)));
  const Eigen::Matrix3d& R = tool.R;
  c.addSegment(KDL::Segment(KDL::Joint(KDL::Joint::None),
                            KDL::Frame(KDL::Rotation(R(0, 0), R(0, 1), R(0, 2), R(1, 0), R(1, 1), R(1, 2), R(2, 0),
                                                     R(2, 1), R(2, 2)),
                                       KDL::Vector(tool.p(0), tool.p(1), tool.p(2)))));
  return c;
}

void compare_with_kdl(const PlantConfig& cfg, int per_link) {
  const SerialArm arm(serial_description(cfg));
  const KDL::Chain full = testing_support::kdl_chain(cfg);
  const int n = arm.dof();
  ASSERT_EQ(static_cast<int>(full.getNrOfSegments()), per_link * n);
  std::mt19937 rng(21);
  std::uniform_real_distribution<double> U(-1, 1);
  std::vector<ToolFrame> tools(3);
  tools[0].link = n - 1;
  tools[1].link = n - 1, tools[1].R = rpy_rotation(0.4, -0.9, 2.1), tools[1].p = Eigen::Vector3d(0.05, -0.03, 0.12);
  tools[2].link = 2, tools[2].R = rpy_rotation(-1.0, 0.2, 0.3), tools[2].p = Eigen::Vector3d(-0.1, 0.2, 0.07);
  for (const ToolFrame& tool : tools) {
    const KDL::Chain chain = tool_chain(full, per_link, tool);
    const unsigned m = chain.getNrOfJoints();
    ASSERT_EQ(static_cast<int>(m), tool.link + 1);
    KDL::ChainFkSolverPos_recursive fk(chain);
    KDL::ChainJntToJacSolver jac(chain);
    KDL::ChainJntToJacDotSolver jacdot(chain);  // HYBRID: the tip's origin, base coordinates
    for (int trial = 0; trial < 100; ++trial) {
      JVec q(n), qd(n);
      for (int i = 0; i < n; ++i) q(i) = M_PI * U(rng), qd(i) = 2 * U(rng);
      KDL::JntArray kq(m), kqd(m);
      kq.data = q.head(m), kqd.data = qd.head(m);
      KDL::Frame F;
      ASSERT_GE(fk.JntToCart(kq, F), 0);
      KDL::Jacobian kJ(m);
      ASSERT_GE(jac.JntToJac(kq, kJ), 0);
      KDL::Twist kb;
      ASSERT_GE(jacdot.JntToJacDot(KDL::JntArrayVel(kq, kqd), kb), 0);

      Jacobian J;
      Pose pose;
      jacobian(arm, q, tool, J, &pose);
      const Vector6d bias = jacobian_dot_qdot(arm, q, qd, tool);
      for (int r = 0; r < 3; ++r) {
        EXPECT_NEAR(pose.p(r), F.p(r), 1e-14);
        for (int c = 0; c < 3; ++c) EXPECT_NEAR(pose.R(r, c), F.M(r, c), 1e-14);
      }
      EXPECT_LT((J.leftCols(m) - kJ.data).norm(), 1e-14) << "link " << tool.link;
      EXPECT_EQ(J.rightCols(n - m).norm(), 0.0);
      Vector6d kbias;
      kbias << kb.vel.x(), kb.vel.y(), kb.vel.z(), kb.rot.x(), kb.rot.y(), kb.rot.z();
      EXPECT_LT((bias - kbias).norm(), 1e-13 * (1 + kbias.norm())) << "link " << tool.link << ": " << bias.transpose()
                                                                   << " vs " << kbias.transpose();
    }
  }
}

TEST(KinematicsKdl, PumaPoseJacobianAndBiasAgree) { compare_with_kdl(testing_support::puma560_dh(), 1); }

TEST(KinematicsKdl, TheModifiedDhPumaAgrees) {
  PlantConfig cfg = io::load_scenario_file(RACSIM_SOURCE_DIR "/scenarios/serial/puma560_akb_slotine_li.yaml").plant;
  ASSERT_EQ(cfg.convention, "modified");
  ASSERT_FALSE(cfg.base);
  cfg.arm.reset();
  compare_with_kdl(cfg, 2);
}

}  // namespace
}  // namespace racsim::model
