// An independent implementation: KDL (Orocos, Debian's liborocos-kdl-dev, used
// by this test only) gives the same inverse dynamics, mass matrix, Coriolis
// and gravity torques as racsim's recursive algorithms for the PUMA 560 (SPEC 9,
// standard DH) at random states. KDL has no gear or motor friction model, so
// the comparison is of the arm's rigid-body dynamics (drives off; their terms,
// diagonal, are checked by the regressor identities in serial_arm_test.cpp).
#include <gtest/gtest.h>

#include <kdl/chaindynparam.hpp>
#include <kdl/chainidsolver_recursive_newton_euler.hpp>

#include <random>

#include "racsim/io/scenario_yaml.h"
#include "racsim/model/serial_arm.h"
#include "racsim/model/serial_description.h"
#include "kdl_chain.h"
#include "serial_fixtures.h"

namespace racsim::model {
namespace {

void compare_with_kdl(const PlantConfig& cfg);

TEST(SerialKdl, PumaInverseDynamicsMassCoriolisAndGravityAgree) {
  PlantConfig cfg = testing_support::puma560_dh();
  cfg.drives = DrivesConfig{};  // rigid-body dynamics only
  compare_with_kdl(cfg);
}

TEST(SerialKdl, RandomInertialDataOnThePumaKinematicsAgree) {
  // Every standard parameter exercised: random masses, centres of mass and full inertia tensors.
  std::mt19937 rng(12);
  std::uniform_real_distribution<double> U(-1, 1);
  for (int arm = 0; arm < 5; ++arm) {
    PlantConfig cfg = testing_support::puma560_dh();
    cfg.drives = DrivesConfig{};
    for (auto& l : cfg.links) {
      l.m = 1 + 5 * std::abs(U(rng));
      l.r = {0.2 * U(rng), 0.2 * U(rng), 0.2 * U(rng)};
      Eigen::Matrix3d A = Eigen::Matrix3d::Random() * 0.3;
      const Eigen::Matrix3d I = A * A.transpose() + 0.01 * Eigen::Matrix3d::Identity();
      l.I = {I(0, 0), I(1, 1), I(2, 2), I(0, 1), I(1, 2), I(0, 2)};
    }
    compare_with_kdl(cfg);
  }
}

TEST(SerialKdl, TheModifiedDhPumaOfArmstrongKhatibAndBurdickAgrees) {
  // Craig's convention: the shipped puma560_akb scenario's table, drives off.
  PlantConfig cfg = io::load_scenario_file(RACSIM_SOURCE_DIR "/scenarios/serial/puma560_akb_slotine_li.yaml").plant;
  ASSERT_EQ(cfg.convention, "modified");
  cfg.drives = DrivesConfig{};
  cfg.arm.reset();  // rebuilt without the drives
  compare_with_kdl(cfg);
}

void compare_with_kdl(const PlantConfig& cfg) {
  const SerialArm arm(serial_description(cfg));
  const KDL::Chain chain = testing_support::kdl_chain(cfg);
  ASSERT_EQ(chain.getNrOfJoints(), 6u);
  KDL::ChainIdSolver_RNE rne(chain, KDL::Vector(0, 0, -cfg.g0));
  KDL::ChainDynParam dyn(chain, KDL::Vector(0, 0, -cfg.g0));
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> U(-1, 1);
  for (int trial = 0; trial < 200; ++trial) {
    KDL::JntArray q(6), qd(6), qdd(6), tau(6), grav(6), cor(6);
    JVec jq(6), jqd(6), jqdd(6);
    for (int i = 0; i < 6; ++i) {
      jq(i) = q(i) = M_PI * U(rng);
      jqd(i) = qd(i) = 2 * U(rng);
      jqdd(i) = qdd(i) = 5 * U(rng);
    }
    KDL::Wrenches f_ext(chain.getNrOfSegments(), KDL::Wrench::Zero());
    ASSERT_GE(rne.CartToJnt(q, qd, qdd, f_ext, tau), 0);
    KDL::JntSpaceInertiaMatrix H(6);
    ASSERT_GE(dyn.JntToMass(q, H), 0);
    ASSERT_GE(dyn.JntToGravity(q, grav), 0);
    ASSERT_GE(dyn.JntToCoriolis(q, qd, cor), 0);
    const JVec id = arm.inverse_dynamics(jq, jqd, jqdd), g = arm.gravity_torque(jq);
    const JMat M = arm.mass_matrix(jq);
    const JVec Cqd = arm.coriolis(jq, jqd) * jqd;
    for (int i = 0; i < 6; ++i) {
      EXPECT_NEAR(id(i), tau(i), 1e-10 * (1 + std::abs(tau(i)))) << "joint " << i + 1;
      EXPECT_NEAR(g(i), grav(i), 1e-10 * (1 + std::abs(grav(i)))) << "joint " << i + 1;
      EXPECT_NEAR(Cqd(i), cor(i), 1e-10 * (1 + std::abs(cor(i)))) << "joint " << i + 1;
      for (int j = 0; j < 6; ++j) EXPECT_NEAR(M(i, j), H(i, j), 1e-10 * (1 + std::abs(H(i, j))));
    }
  }
}

}  // namespace
}  // namespace racsim::model
