// The kinematics of serial arms (model/kinematics.h) against independent facts: J is the
// derivative of the pose (central differences, orientation by the rotation's log), J'q' the
// derivative of J along q', J q' the velocity of the recursive body velocities; the two-link
// arm's closed forms; sigma_min at a known singularity. Arms: the PUMA 560 (standard DH), its
// URDF (frames that are not DH frames), and a three-joint URDF with a prismatic joint and axes off z.
// KDL's solvers: tests/model/kinematics_kdl_test.cpp.
#include <gtest/gtest.h>

#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <random>

#include "racsim/io/scenario_yaml.h"
#include "racsim/io/urdf_reader.h"
#include "racsim/model/kinematics.h"
#include "racsim/model/serial_description.h"
#include "serial_fixtures.h"

namespace racsim::model {
namespace {

namespace fs = std::filesystem;

std::shared_ptr<const SerialDescription> puma_dh() { return serial_description(testing_support::puma560_dh()); }

std::shared_ptr<const SerialDescription> puma_urdf() {
  return io::load_scenario_file(RACSIM_SOURCE_DIR "/scenarios/serial/puma560_urdf_slotine_li.yaml").plant.arm;
}

// Revolute about an oblique axis with a turned origin, prismatic, revolute about x: no DH frame.
std::shared_ptr<const SerialDescription> three_joint_urdf() {
  const fs::path p = fs::temp_directory_path() / ("racsim_kin_" + std::to_string(::getpid()) + ".urdf");
  const std::string in = "<inertial><mass value=\"1\"/><inertia ixx=\"0.01\" iyy=\"0.01\" izz=\"0.01\" ixy=\"0\" "
                         "iyz=\"0\" ixz=\"0\"/></inertial>";
  std::ofstream(p) << "<?xml version=\"1.0\"?>\n<robot name=\"three\">\n"
                   << "<link name=\"base\"/><link name=\"upper\">" << in << "</link><link name=\"slider\">" << in
                   << "</link><link name=\"hand\">" << in << "</link>\n"
                   << "<joint name=\"j1\" type=\"revolute\"><parent link=\"base\"/><child link=\"upper\"/>"
                   << "<origin xyz=\"0.1 -0.2 0.3\" rpy=\"0.3 -0.4 0.5\"/><axis xyz=\"0.6 0 0.8\"/>"
                   << "<limit lower=\"-3\" upper=\"3\" effort=\"1\" velocity=\"1\"/></joint>\n"
                   << "<joint name=\"j2\" type=\"prismatic\"><parent link=\"upper\"/><child link=\"slider\"/>"
                   << "<origin xyz=\"0 0.4 0\" rpy=\"0 0.7 0\"/><axis xyz=\"0 1 0\"/>"
                   << "<limit lower=\"-1\" upper=\"1\" effort=\"1\" velocity=\"1\"/></joint>\n"
                   << "<joint name=\"j3\" type=\"continuous\"><parent link=\"slider\"/><child link=\"hand\"/>"
                   << "<origin xyz=\"0.25 0 -0.1\" rpy=\"-0.2 0 1.1\"/><axis xyz=\"1 0 0\"/></joint>\n</robot>\n";
  std::vector<std::string> warnings;
  auto d = std::make_shared<SerialDescription>(io::read_urdf(p.string(), &warnings));
  fs::remove(p);
  return d;
}

struct Case {
  const char* name;
  std::shared_ptr<const SerialDescription> d;
};
std::vector<Case> arms() { return {{"puma_dh", puma_dh()}, {"puma_urdf", puma_urdf()}, {"three_urdf", three_joint_urdf()}}; }

// Tools: the last link's own frame, an offset turned tool on it, and one on a middle link.
std::vector<ToolFrame> tools(int n) {
  ToolFrame last;
  last.link = n - 1;
  ToolFrame offset = last;
  offset.R = rpy_rotation(0.4, -0.9, 2.1);
  offset.p = Eigen::Vector3d(0.05, -0.03, 0.12);
  ToolFrame middle;
  middle.link = n / 2;
  middle.R = rpy_rotation(-1.0, 0.2, 0.3);
  middle.p = Eigen::Vector3d(-0.1, 0.2, 0.07);
  return {last, offset, middle};
}

JVec random_vector(std::mt19937& rng, int n, double scale) {
  std::uniform_real_distribution<double> U(-1, 1);
  JVec x(n);
  for (int i = 0; i < n; ++i) x(i) = scale * U(rng);
  return x;
}

// ω with exp([ω]) = R: the rotation's log.
Eigen::Vector3d log_of(const Eigen::Matrix3d& R) {
  const Eigen::AngleAxisd aa(R);
  return aa.angle() * aa.axis();
}

// Calls check(name, arm, tool, q, q') at 20 random states per arm and tool.
template <class Check>
void at_random_states(unsigned seed, Check check) {
  std::mt19937 rng(seed);
  for (const Case& c : arms()) {
    const SerialArm arm(c.d);
    const int n = arm.dof();
    for (const ToolFrame& tool : tools(n))
      for (int trial = 0; trial < 20; ++trial) {
        const JVec q = random_vector(rng, n, M_PI), qd = random_vector(rng, n, 2);
        SCOPED_TRACE(std::string(c.name) + ", tool on link " + std::to_string(tool.link));
        check(arm, tool, q, qd);
      }
  }
}

TEST(Kinematics, JacobianIsTheDerivativeOfThePose) {
  const double h = 1e-6;
  at_random_states(5, [h](const SerialArm& arm, const ToolFrame& tool, const JVec& q, const JVec&) {
    Jacobian J;
    Pose pose;
    jacobian(arm, q, tool, J, &pose);
    const Pose direct = frame_pose(arm, q, tool);
    EXPECT_LT((pose.p - direct.p).norm(), 1e-14);
    EXPECT_LT((pose.R - direct.R).norm(), 1e-14);
    EXPECT_LT((pose.R.transpose() * pose.R - Eigen::Matrix3d::Identity()).norm(), 1e-13);
    for (int i = 0; i < arm.dof(); ++i) {
      JVec qp = q, qm = q;
      qp(i) += h, qm(i) -= h;
      const Pose a = frame_pose(arm, qp, tool), b = frame_pose(arm, qm, tool);
      const Eigen::Vector3d v = (a.p - b.p) / (2 * h), w = log_of(a.R * b.R.transpose()) / (2 * h);
      EXPECT_LT((J.col(i).head<3>() - v).norm(), 1e-8) << "column " << i;
      EXPECT_LT((J.col(i).tail<3>() - w).norm(), 1e-8) << "column " << i;
      if (i > tool.link) {
        EXPECT_EQ(J.col(i).norm(), 0.0);  // a joint past the tool's link does not move it
      }
    }
  });
}

TEST(Kinematics, BiasIsTheDerivativeOfTheJacobianAlongTheVelocity) {
  const double h = 1e-6;
  at_random_states(6, [h](const SerialArm& arm, const ToolFrame& tool, const JVec& q, const JVec& qd) {
    Jacobian Jp, Jm;
    jacobian(arm, q + h * qd, tool, Jp);
    jacobian(arm, q - h * qd, tool, Jm);
    const Vector6d fd = (Jp - Jm) / (2 * h) * qd, bias = jacobian_dot_qdot(arm, q, qd, tool);
    EXPECT_LT((bias - fd).norm(), 1e-7 * (1 + fd.norm())) << bias.transpose() << " vs " << fd.transpose();
  });
}

TEST(Kinematics, JacobianTimesVelocityEqualsTheRecursiveBodyVelocity) {
  at_random_states(7, [](const SerialArm& arm, const ToolFrame& tool, const JVec& q, const JVec& qd) {
    Jacobian J;
    Pose pose;
    jacobian(arm, q, tool, J, &pose);
    const FrameMotion m = frame_motion(arm, q, qd, tool);
    const Vector6d v = J * qd;
    EXPECT_LT((m.velocity - v).norm(), 1e-13 * (1 + v.norm()));
    EXPECT_LT((m.pose.p - pose.p).norm(), 1e-14);
    EXPECT_LT((m.pose.R - pose.R).norm(), 1e-14);
  });
}

// The thesis's two-link arm as a serial arm: the base turns it into the world's x-z plane, where
// p = (l1 c1 + l2 c12, 0, l1 s1 + l2 s12) and ω = −(q1' + q2') y.
TEST(Kinematics, TwoLinkArmMatchesItsClosedForms) {
  const SerialArm arm(serial_description(testing_support::thesis_two_link_dh()));
  const double l1 = 0.432, l2 = 0.432;
  std::mt19937 rng(8);
  ToolFrame tool;
  tool.link = 1;
  for (int trial = 0; trial < 50; ++trial) {
    const JVec q = random_vector(rng, 2, M_PI), qd = random_vector(rng, 2, 2);
    const double c1 = std::cos(q(0)), s1 = std::sin(q(0)), c12 = std::cos(q(0) + q(1)), s12 = std::sin(q(0) + q(1));
    Jacobian J;
    Pose pose;
    jacobian(arm, q, tool, J, &pose);
    EXPECT_LT((pose.p - Eigen::Vector3d(l1 * c1 + l2 * c12, 0, l1 * s1 + l2 * s12)).norm(), 1e-15);
    Jacobian Ja(6, 2);
    Ja << -l1 * s1 - l2 * s12, -l2 * s12, 0, 0, l1 * c1 + l2 * c12, l2 * c12, 0, 0, -1, -1, 0, 0;
    EXPECT_LT((J - Ja).norm(), 1e-15);
    // The bias: d/dt of the linear velocity at q'' = 0, the centripetal terms.
    const double w1 = qd(0), w12 = qd(0) + qd(1);
    const Eigen::Vector3d a(-l1 * c1 * w1 * w1 - l2 * c12 * w12 * w12, 0, -l1 * s1 * w1 * w1 - l2 * s12 * w12 * w12);
    const Vector6d bias = jacobian_dot_qdot(arm, q, qd, tool);
    EXPECT_LT((bias.head<3>() - a).norm(), 1e-14);
    EXPECT_LT(bias.tail<3>().norm(), 1e-15);
    // The position rows' smallest singular value: of the 2x2 planar Jacobian A, by its closed form
    // σ² = (tr AᵀA − sqrt(tr² − 4 det²)) / 2, det A = l1 l2 sin q2.
    const double tr = Ja.topRows<3>().squaredNorm(), det = l1 * l2 * std::sin(q(1));
    const double smin = std::sqrt(std::max(0.0, (tr - std::sqrt(tr * tr - 4 * det * det)) / 2));
    EXPECT_NEAR(sigma_min(J, JacobianRows::linear), smin, 1e-12);
  }
  // Stretched out (q2 = 0) the position rows lose a rank: the two columns are parallel.
  Jacobian J;
  jacobian(arm, JVec::Constant(2, 0.0), tool, J);
  EXPECT_LT(sigma_min(J, JacobianRows::linear), 1e-15);
  JVec q(2);
  q << 0.7, 0.0;
  jacobian(arm, q, tool, J);
  EXPECT_LT(sigma_min(J, JacobianRows::linear), 1e-15);
  // Its angular rows are rank one whatever q: both axes are y.
  EXPECT_LT(sigma_min(J, JacobianRows::angular), 1e-15);
}

// The PUMA's Jacobian determinant (whatever the tool on link 6: a change of reference point or of
// axes has determinant 1) factors into its three singularities, elbow, shoulder and wrist:
//   det J = a2 (d4 c3 + a3 s3) (a2 c2 + a3 c23 − d4 s23) s5
// (the middle factor: the wrist centre's distance from the plane of joints 1 and 2's axes),
// so sigma_min vanishes where a factor does, and only there.
double puma_det(const JVec& q) {
  const double a2 = 0.4318, a3 = 0.0203, d4 = 0.4318;
  return a2 * (d4 * std::cos(q(2)) + a3 * std::sin(q(2))) *
         (a2 * std::cos(q(1)) + a3 * std::cos(q(1) + q(2)) - d4 * std::sin(q(1) + q(2))) * std::sin(q(4));
}

TEST(Kinematics, SigmaMinVanishesAtThePumaSingularitiesOnly) {
  const SerialArm arm(puma_dh());
  std::mt19937 rng(9);
  const double a2 = 0.4318, a3 = 0.0203, d4 = 0.4318;
  for (const ToolFrame& tool : {tools(6)[0], tools(6)[1]}) {
    for (int trial = 0; trial < 50; ++trial) {
      JVec q = random_vector(rng, 6, M_PI);
      Jacobian J;
      jacobian(arm, q, tool, J);
      EXPECT_NEAR((Eigen::Matrix<double, 6, 6>(J).determinant()), puma_det(q), 1e-13) << q.transpose();
      // Off the singularities sigma_min is positive and equals sqrt of JᵀJ's smallest eigenvalue.
      const double s = sigma_min(J);
      const Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> eig(Eigen::MatrixXd(J.transpose() * J));
      EXPECT_NEAR(s, std::sqrt(eig.eigenvalues().minCoeff()), 1e-9) << q.transpose();
      if (std::abs(puma_det(q)) > 1e-3) {
        EXPECT_GT(s, 1e-4) << q.transpose();
      }
      // Wrist: q5 = 0 lines up the axes of joints 4 and 6 through the wrist centre.
      JVec qs = q;
      qs(4) = 0;
      jacobian(arm, qs, tool, J);
      EXPECT_LT(sigma_min(J), 1e-9) << qs.transpose();
      EXPECT_LT((J.col(3) - J.col(5)).norm(), 1e-14);
      // Elbow: stretched, d4 c3 + a3 s3 = 0.
      qs = q;
      qs(2) = std::atan2(d4, -a3);
      jacobian(arm, qs, tool, J);
      EXPECT_LT(sigma_min(J), 1e-9) << qs.transpose();
      // Shoulder: the wrist centre on the plane of joint 1's axis and joint 2's, A c2 + B s2 = 0.
      qs = q;
      const double A = a2 + a3 * std::cos(q(2)) - d4 * std::sin(q(2)), B = -a3 * std::sin(q(2)) - d4 * std::cos(q(2));
      qs(1) = std::atan2(-A, B);
      jacobian(arm, qs, tool, J);
      EXPECT_LT(sigma_min(J), 1e-9) << qs.transpose();
    }
  }
}

TEST(Kinematics, UnknownLinksAreNamedWithTheClosest) {
  const auto d = puma_dh();
  EXPECT_EQ(link_index(*d, "link4"), 3);
  const ToolFrame t = tool_frame(*d, "link6", Eigen::Vector3d(0, 0, 0.1), Eigen::Vector3d(0, 0, M_PI / 2));
  EXPECT_EQ(t.link, 5);
  EXPECT_LT((t.R - rpy_rotation(0, 0, M_PI / 2)).norm(), 1e-16);
  EXPECT_EQ(t.p, Eigen::Vector3d(0, 0, 0.1));
  try {
    link_index(*d, "lnk6");
    ADD_FAILURE() << "no error";
  } catch (const std::invalid_argument& e) {
    const std::string m = e.what();
    EXPECT_NE(m.find("plant.dh"), std::string::npos) << m;
    EXPECT_NE(m.find("no link \"lnk6\" in plant.dh"), std::string::npos) << m;
    EXPECT_NE(m.find("did you mean \"link6\"?"), std::string::npos) << m;
    EXPECT_NE(m.find("link1, link2"), std::string::npos) << m;
  }
  try {
    link_index(*d, "gripper");
    ADD_FAILURE() << "no error";
  } catch (const std::invalid_argument& e) {
    EXPECT_EQ(std::string(e.what()).find("did you mean"), std::string::npos) << e.what();
  }
  const SerialArm arm(d);
  ToolFrame bad;
  bad.link = 6;
  EXPECT_THROW(frame_pose(arm, JVec::Zero(6), bad), std::out_of_range);
}

}  // namespace
}  // namespace racsim::model
