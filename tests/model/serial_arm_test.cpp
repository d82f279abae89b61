// The serial arm's recursive dynamics (model/serial_arm.h) against independent
// facts: the closed-form two-link arm (SPEC 1.1) written as a serial arm; on the
// 6-DOF PUMA 560 (SPEC 9) at random states, M symmetric positive definite,
// M' − 2C skew with M' by finite differences along a motion, the Christoffel
// symmetry C(q, x) y = C(q, y) x, Y π equal to the Newton–Euler torque, the base
// regressor times the base parameters equal to the full product, the forward
// dynamics inverting the inverse dynamics, and the published gravity load g(qn).
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <limits>
#include <random>
#include <string>
#include <vector>

#include "racsim/io/scenario_yaml.h"
#include "racsim/model/rigid_arm.h"
#include "racsim/model/serial_arm.h"
#include "racsim/model/serial_description.h"
#include "racsim/model/serial_regressors.h"
#include "serial_fixtures.h"

namespace racsim::model {
namespace {

using testing_support::puma560_dh;
using testing_support::thesis_two_link_dh;

JVec random_vec(std::mt19937& rng, int n, double a) {
  std::uniform_real_distribution<double> U(-a, a);
  JVec v(n);
  for (int i = 0; i < n; ++i) v(i) = U(rng);
  return v;
}

double rel(const JVec& a, const JVec& b) { return (a - b).cwiseAbs().maxCoeff() / (1 + b.cwiseAbs().maxCoeff()); }
double rel(const JMat& a, const JMat& b) { return (a - b).cwiseAbs().maxCoeff() / (1 + b.cwiseAbs().maxCoeff()); }

TEST(SerialTwoLink, EqualsTheClosedFormArm) {
  const RigidArm closed(PlantConfig{}, DisturbanceConfig{});
  const SerialArm serial(serial_description(thesis_two_link_dh()));
  ASSERT_EQ(serial.dof(), 2);
  std::mt19937 rng(1);
  for (int trial = 0; trial < 200; ++trial) {
    const JVec q = random_vec(rng, 2, M_PI), qd = random_vec(rng, 2, 3), v = random_vec(rng, 2, 3),
               a = random_vec(rng, 2, 10);
    const Vec2 q2(q(0), q(1)), qd2(qd(0), qd(1));
    EXPECT_LT(rel(serial.mass_matrix(q), JMat(closed.mass(q2))), 1e-12);
    EXPECT_LT(rel(serial.coriolis(q, qd), JMat(closed.coriolis(q2, qd2))), 1e-12);
    EXPECT_LT(rel(serial.gravity_torque(q), JVec(closed.gravity(q2))), 1e-12);
    // The regressors: Y π (standard and base) against the thesis's W7 x, both M a + C v + D v + g.
    const TwoLinkRegressors two;
    const auto W7 = two.make("coupled7");
    RegressorMat W;
    W7->evaluate(q, qd, v, a, W);
    const JVec want = W * W7->true_parameters({closed.x(), {}, {}});
    const SerialRegressors family(serial_description(thesis_two_link_dh()), serial.drive_terms());
    for (const char* name : {"standard", "base"}) {
      const auto Y = family.make(name);
      RegressorMat Ym;
      Y->evaluate(q, qd, v, a, Ym);
      const JVec got = Ym * Y->true_parameters({serial.parameters(), {}, {}});
      EXPECT_LT(rel(got, want), 1e-12) << name;
    }
  }
}

TEST(SerialTwoLink, BaseParametersAreThoseOfThePlanarTwoLinkArm) {
  // A planar 2R arm under in-plane gravity has 6 base inertial parameters (Khalil & Dombre:
  // ZZ1R = ZZ1 + l1² m2, MX1R = MX1 + l1 m2, MY1, ZZ2, MX2, MY2), here with the 2 viscous
  // coefficients: 8 of the 24 standard ones. (The thesis's 7 x's also assume the centres of
  // mass on the links' axes, MY1 = MY2 = 0, which is a value, not a structure.)
  const SerialArm serial(serial_description(thesis_two_link_dh()));
  ASSERT_EQ(serial.parameter_count(), 2 * 10 + 2);
  const BaseParameters b = find_base_parameters(serial);
  EXPECT_EQ(b.rank(), 8);
}

TEST(SerialDrives, FrictionAndArmatureFollowTheGearRatiosSquareAndMagnitude) {
  // SPEC 9: a gear G < 0 (the motor turns the other way) reflects Jm G², B G² and |G| Tc, so
  // friction opposes the joint's velocity whatever the sign of G. Hand values for G = −50:
  // B G² = 1e-3 · 2500 = 2.5, |G| Tc+ = 20, |G| Tc− = −15; M = 0.01 + 1 · 0.2² + 2e-4 · 2500.
  PlantConfig c;
  c.type = "serial";
  c.dh = {{0, 0.4, 0}};
  LinkConfig l;
  l.m = 1;
  l.r = {-0.2, 0, 0};
  l.I = {0.01, 0.01, 0.01, 0, 0, 0};
  c.links = {l};
  c.drives.Jm = 2e-4;
  c.drives.G = -50.0;
  c.drives.B = 1e-3;
  c.drives.Tc_pos = 0.4;
  c.drives.Tc_neg = -0.3;
  const SerialArm arm(serial_description(c));
  JVec v(1), q(1);
  v << 0.2;
  q << 0.7;
  EXPECT_NEAR(arm.friction(v)(0), 2.5 * 0.2 + 20, 1e-12);
  EXPECT_NEAR(arm.friction(-v)(0), -2.5 * 0.2 - 15, 1e-12);
  EXPECT_NEAR(arm.mass_matrix(q)(0, 0), 0.01 + 0.04 + 0.5, 1e-14);
  // The same through the regressor's drive columns.
  RegressorMat Y;
  const JVec zero = JVec::Zero(1);
  arm.regressor(q, zero, zero, zero, -v, Y);
  EXPECT_NEAR(JVec(Y * arm.parameters())(0), -2.5 * 0.2 - 15, 1e-12);
}

class Puma : public ::testing::Test {
 protected:
  Puma() : d_(serial_description(puma560_dh())), arm_(d_) {}
  std::shared_ptr<const SerialDescription> d_;
  SerialArm arm_;
};

TEST_F(Puma, PublishedGravityLoadAtQn) {
  // SPEC 9: g(qn) = (0, 31.6399, 6.0351, 0, 0.0283, 0) N m, qn = (0, π/4, π, 0, π/4, 0).
  JVec qn(6);
  qn << 0, M_PI / 4, M_PI, 0, M_PI / 4, 0;
  const JVec g = arm_.gravity_torque(qn);
  const double want[] = {0, 31.6399, 6.0351, 0, 0.0283, 0};
  for (int i = 0; i < 6; ++i) EXPECT_NEAR(g(i), want[i], 5e-5) << "joint " << i + 1;
}

TEST_F(Puma, MassMatrixIsSymmetricPositiveDefinite) {
  std::mt19937 rng(2);
  for (int trial = 0; trial < 200; ++trial) {
    const JMat M = arm_.mass_matrix(random_vec(rng, 6, M_PI));
    EXPECT_LT((M - M.transpose()).cwiseAbs().maxCoeff(), 1e-14 * M.cwiseAbs().maxCoeff());
    EXPECT_GT(Eigen::SelfAdjointEigenSolver<JMat>(M).eigenvalues().minCoeff(), 0);
  }
}

TEST_F(Puma, MdotMinusTwoCIsSkew) {
  std::mt19937 rng(3);
  for (int trial = 0; trial < 50; ++trial) {
    const JVec q = random_vec(rng, 6, M_PI), qd = random_vec(rng, 6, 2);
    const double h = 1e-6;  // central difference of M along the motion q + t q'
    const JMat Mdot = (arm_.mass_matrix(q + h * qd) - arm_.mass_matrix(q - h * qd)) / (2 * h);
    const JMat N = Mdot - 2 * arm_.coriolis(q, qd);
    EXPECT_LT((N + N.transpose()).cwiseAbs().maxCoeff(), 1e-7 * (1 + Mdot.cwiseAbs().maxCoeff()));
    EXPECT_GT(N.cwiseAbs().maxCoeff(), 1e-3);  // skew, not zero
  }
}

TEST_F(Puma, CoriolisIsChristoffelSymmetric) {
  // C(q, x) y = C(q, y) x: the Christoffel symbols are symmetric in their velocity indices.
  std::mt19937 rng(4);
  for (int trial = 0; trial < 50; ++trial) {
    const JVec q = random_vec(rng, 6, M_PI), x = random_vec(rng, 6, 2), y = random_vec(rng, 6, 2);
    const JVec a = arm_.coriolis(q, x) * y, b = arm_.coriolis(q, y) * x;
    EXPECT_LT(rel(a, b), 1e-12);
  }
}

TEST_F(Puma, RegressorTimesStandardParametersIsTheNewtonEulerTorque) {
  std::mt19937 rng(5);
  RegressorMat Y;
  for (int trial = 0; trial < 100; ++trial) {
    const JVec q = random_vec(rng, 6, M_PI), qd = random_vec(rng, 6, 2), qdd = random_vec(rng, 6, 5),
               v = random_vec(rng, 6, 2);
    arm_.regressor(q, qd, qd, qdd, qd, Y);
    EXPECT_LT(rel(Y * arm_.parameters(), arm_.inverse_dynamics(q, qd, qdd)), 1e-12);
    // The Slotine–Li form: M a + C(q, q') v + g + f(v).
    arm_.regressor(q, qd, v, qdd, v, Y);
    const JVec sl = arm_.mass_matrix(q) * qdd + arm_.coriolis(q, qd) * v + arm_.gravity_torque(q) + arm_.friction(v);
    EXPECT_LT(rel(Y * arm_.parameters(), sl), 1e-12);
    EXPECT_LT(rel(arm_.slotine_li(q, qd, v, qdd), sl), 1e-12);
  }
}

TEST_F(Puma, InverseDynamicsIsTheSlotineLiFormAtVEqualQd) {
  // inverse_dynamics takes the plain Newton–Euler recursion, slotine_li the symmetrized one: at
  // v = q' they are the same torque, M q'' + C q' + g + f(q'), built from M, C and g apart.
  std::mt19937 rng(11);
  for (int trial = 0; trial < 100; ++trial) {
    const JVec q = random_vec(rng, 6, M_PI), qd = random_vec(rng, 6, 2), qdd = random_vec(rng, 6, 5);
    const JVec id = arm_.inverse_dynamics(q, qd, qdd);
    EXPECT_LT(rel(id, arm_.slotine_li(q, qd, qd, qdd)), 1e-12);
    const JVec parts = arm_.mass_matrix(q) * qdd + arm_.coriolis(q, qd) * qd + arm_.gravity_torque(q) + arm_.friction(qd);
    EXPECT_LT(rel(id, parts), 1e-12);
  }
}

TEST_F(Puma, BaseRegressorTimesBaseParametersIsTheFullProduct) {
  const SerialRegressors family(d_, arm_.drive_terms());
  const auto base = family.make("base"), full = family.make("standard");
  EXPECT_LT(base->size(), full->size());
  const ParamVec pb = base->true_parameters({arm_.parameters(), {}, {}});
  std::mt19937 rng(6);
  RegressorMat Yb, Y;
  for (int trial = 0; trial < 100; ++trial) {
    const JVec q = random_vec(rng, 6, M_PI), qd = random_vec(rng, 6, 2), v = random_vec(rng, 6, 2),
               a = random_vec(rng, 6, 5);
    base->evaluate(q, qd, v, a, Yb);
    full->evaluate(q, qd, v, a, Y);
    EXPECT_LT(rel(JVec(Yb * pb), JVec(Y * arm_.parameters())), 1e-10);
  }
}

TEST(SerialBase, TheColumnsKeptDoNotDependOnRoundOff) {
  // The PUMA's regressor has columns of equal norm (symmetric links, zero offsets): which of
  // them the pivoting keeps must not follow the last bits of the kinematics. Lengths and twists
  // moved by a few ulps (as a reordered sum moves the regressor's entries) keep the same base
  // columns and the same joint-wise split.
  const PlantConfig nominal = puma560_dh();
  const SerialDescription d0 = *serial_description(nominal);
  const BaseParameters b0 = find_base_parameters(SerialArm(std::make_shared<SerialDescription>(d0)));
  const int jointwise0 = SerialRegressors(std::make_shared<SerialDescription>(d0), d0.drive_terms())
                             .make("jointwise")->size();
  for (int ulps = 1; ulps <= 6; ++ulps) {
    PlantConfig c = nominal;
    for (auto& row : c.dh)
      for (double& x : row) x = x * (1 + ulps * std::numeric_limits<double>::epsilon());
    const auto d = serial_description(c);
    const BaseParameters b = find_base_parameters(SerialArm(d));
    EXPECT_EQ(b.kept, b0.kept) << ulps << " ulps";
    EXPECT_EQ(SerialRegressors(d, d->drive_terms()).make("jointwise")->size(), jointwise0) << ulps << " ulps";
  }
}

TEST_F(Puma, ForwardDynamicsInvertsTheInverseDynamics) {
  std::mt19937 rng(7);
  for (int trial = 0; trial < 100; ++trial) {
    const JVec q = random_vec(rng, 6, M_PI), qd = random_vec(rng, 6, 2), u = random_vec(rng, 6, 50);
    SerialArm::State x(12);
    x << q, qd;
    const SerialArm::State dx = arm_.derivatives(0, x, u);
    EXPECT_EQ(JVec(dx.head(6)), qd);
    EXPECT_LT(rel(arm_.inverse_dynamics(q, qd, dx.tail(6)), u), 1e-10);
  }
}

// Arms of every kind of link: 1 to kMaxJoints standard-DH joints (the PUMA's rows, with its drives
// at 6), the modified-DH and URDF PUMAs, and three general links (turned joint origins, a prismatic
// joint, offset centres of mass and full inertia tensors, armatures).
std::vector<std::shared_ptr<const SerialDescription>> every_kind_of_arm() {
  std::vector<std::shared_ptr<const SerialDescription>> arms;
  for (int n = 1; n <= kMaxJoints; ++n) {
    PlantConfig c = puma560_dh();
    const std::vector<double> extra_dh[] = {{0.1, 0.3, 0.7}, {0.05, 0.2, -1.1}};
    while (static_cast<int>(c.dh.size()) < n) {
      c.dh.push_back(extra_dh[c.dh.size() % 2]);
      c.links.push_back(c.links[2]);
    }
    c.dh.resize(static_cast<std::size_t>(n)), c.links.resize(static_cast<std::size_t>(n));
    if (n != 6) c.drives = DrivesConfig{};
    arms.push_back(serial_description(c));
  }
  for (const char* f : {"puma560_akb_slotine_li.yaml", "puma560_urdf_slotine_li.yaml"})
    arms.push_back(io::load_scenario_file(std::string(RACSIM_SOURCE_DIR "/scenarios/serial/") + f).plant.arm);
  auto general = std::make_shared<SerialDescription>();
  general->source = "three general links";
  const Eigen::Matrix3d R1 = (Eigen::AngleAxisd(0.3, Eigen::Vector3d::UnitX()) *
                              Eigen::AngleAxisd(-0.4, Eigen::Vector3d(0.6, 0, 0.8))).toRotationMatrix();
  const Eigen::Matrix3d R2 = Eigen::AngleAxisd(0.7, Eigen::Vector3d(0, 0.6, 0.8)).toRotationMatrix();
  for (int i = 0; i < 3; ++i) {
    SerialLink l;
    l.name = "l" + std::to_string(i);
    l.prismatic = i == 1;
    l.RA = i == 1 ? R2 : R1, l.pA = Eigen::Vector3d(0.1, -0.2 * i, 0.3);
    l.RP = i == 1 ? R1 : R2.transpose(), l.pP = Eigen::Vector3d(0.05 * i, 0.15, -0.1);
    l.offset = 0.2 * i, l.m = 1.5 + i, l.c = Eigen::Vector3d(0.02, -0.05 * i, 0.1);
    l.Ic << 0.05, 0.004, -0.003, 0.004, 0.04, 0.002, -0.003, 0.002, 0.03;
    l.Jm = 1e-4 * (i + 1), l.G = 20 + i;
    general->links.push_back(l);
  }
  arms.push_back(general);
  return arms;
}

TEST(SerialArms, ForwardDynamicsInvertsTheInverseDynamicsOnEveryKindOfLink) {
  // derivatives() runs its own kernels (in the joints' frames); inverse_dynamics the body frames'.
  std::mt19937 rng(29);
  for (const auto& d : every_kind_of_arm()) {
    const SerialArm arm(d);
    const int n = arm.dof();
    for (int trial = 0; trial < 50; ++trial) {
      const JVec q = random_vec(rng, n, M_PI), qd = random_vec(rng, n, 2), u = random_vec(rng, n, 50);
      SerialArm::State x(2 * n);
      x << q, qd;
      const SerialArm::State dx = arm.derivatives(0, x, u);
      ASSERT_LT(rel(arm.inverse_dynamics(q, qd, dx.tail(n)), u), 1e-10) << d->source << ", " << n << " joints";
      // The factor kept for input_response is M's: M⁻¹ du against M from the body frames' CRBA.
      const JVec du = random_vec(rng, n, 5);
      SerialArm::State dk = SerialArm::State::Zero(2 * n);
      arm.input_response(x, du, dk);
      ASSERT_LT(rel(JVec(arm.mass_matrix(q) * dk.tail(n)), du), 1e-10) << d->source;
      // And the factor made afresh at a state derivatives() has not seen.
      SerialArm::State y(2 * n);
      y << random_vec(rng, n, M_PI), qd;
      dk.setZero();
      arm.input_response(y, du, dk);
      ASSERT_LT(rel(JVec(arm.mass_matrix(y.head(n)) * dk.tail(n)), du), 1e-10) << d->source;
    }
  }
}

// A DH α of ±π/2 or π as a double is the exact quarter or half turn (its cosine 6.1e-17 becomes 0);
// a rotation a little off a signed permutation, or a reflection, is left as it is.
TEST(SerialDescription, QuarterTurnsAreExact) {
  PlantConfig c = puma560_dh();
  c.dh[0][2] = M_PI / 2, c.dh[2][2] = -M_PI / 2, c.dh[3][2] = M_PI, c.dh[4][2] = 0.4;
  const auto d = serial_description(c);
  Eigen::Matrix3d quarter, minus_quarter, half;
  quarter << 1, 0, 0, 0, 0, -1, 0, 1, 0;
  minus_quarter << 1, 0, 0, 0, 0, 1, 0, -1, 0;
  half << 1, 0, 0, 0, -1, 0, 0, 0, -1;
  EXPECT_EQ(d->links[0].RP, quarter);
  EXPECT_EQ(d->links[2].RP, minus_quarter);
  EXPECT_EQ(d->links[3].RP, half);
  EXPECT_EQ(d->links[1].RP, Eigen::Matrix3d::Identity());
  EXPECT_EQ(d->links[4].RP, Eigen::AngleAxisd(0.4, Eigen::Vector3d::UnitX()).toRotationMatrix());
  EXPECT_NE(std::cos(M_PI / 2), 0.0);  // what the snap is for
  const Eigen::Matrix3d off = Eigen::AngleAxisd(M_PI / 2 + 1e-12, Eigen::Vector3d::UnitX()).toRotationMatrix();
  EXPECT_EQ(exact_quarter_turns(off), off);
  const Eigen::Matrix3d reflection = Eigen::Vector3d(1, 1, -1).asDiagonal();
  EXPECT_EQ(exact_quarter_turns(reflection), reflection);
  // The URDF PUMA's joint origins (rpy = ±1.5707963267948966 through a quaternion) as well.
  const auto urdf = io::load_scenario_file(RACSIM_SOURCE_DIR "/scenarios/serial/puma560_urdf_slotine_li.yaml").plant.arm;
  for (const auto& l : urdf->links)
    for (const Eigen::Matrix3d* R : {&l.RA, &l.RP})
      for (int k = 0; k < 9; ++k) EXPECT_TRUE((*R)(k) == 0 || std::abs((*R)(k)) == 1) << l.name << ": " << *R;
}

// The forward dynamics' kernels for quarter and half turns (a permutation with signs) against their
// plane rotation: the same arm with the turns as Eigen makes them (cos(π/2) = 6.1e-17, the general
// kernel), at random states; a wrong sign or swap would be of the order of the torques.
TEST(SerialArms, QuarterTurnKernelsAgreeWithThePlaneRotation) {
  for (const char* convention : {"standard", "modified"}) {
    PlantConfig c = puma560_dh();
    c.convention = convention;
    c.dh[1][2] = M_PI, c.dh[5][2] = -M_PI / 2;  // with the PUMA's ±π/2: every kind of turn
    const auto exact = serial_description(c);
    auto plain = std::make_shared<SerialDescription>(*exact);
    for (std::size_t i = 0; i < plain->links.size(); ++i) {
      const Eigen::Matrix3d R = Eigen::AngleAxisd(c.dh[i][2], Eigen::Vector3d::UnitX()).toRotationMatrix();
      (c.convention == "modified" ? plain->links[i].RA : plain->links[i].RP) = R;
    }
    ASSERT_NE(plain->links[0].RA * plain->links[0].RP, exact->links[0].RA * exact->links[0].RP);
    const SerialArm a(exact), b(plain);
    std::mt19937 rng(31);
    for (int trial = 0; trial < 100; ++trial) {
      SerialArm::State x(12);
      x << random_vec(rng, 6, M_PI), random_vec(rng, 6, 2);
      const JVec u = random_vec(rng, 6, 50);
      const SerialArm::State da = a.derivatives(0, x, u), db = b.derivatives(0, x, u);
      ASSERT_LT(rel(JVec(da.tail(6)), JVec(db.tail(6))), 1e-11) << convention << ": " << da.transpose() << " vs "
                                                               << db.transpose();
      // The body frames' kernels (a standard DH link's two plane rotations): the inverse dynamics,
      // the Slotine–Li form, M and the regressor.
      const JVec q = x.head(6), qd = x.tail(6), v = random_vec(rng, 6, 2), acc = random_vec(rng, 6, 10);
      ASSERT_LT(rel(a.inverse_dynamics(q, qd, acc), b.inverse_dynamics(q, qd, acc)), 1e-11) << convention;
      ASSERT_LT(rel(a.slotine_li(q, qd, v, acc), b.slotine_li(q, qd, v, acc)), 1e-11) << convention;
      ASSERT_LT(rel(a.mass_matrix(q), b.mass_matrix(q)), 1e-11) << convention;
      RegressorMat Ya, Yb;
      a.regressor(q, qd, v, acc, qd, Ya);
      b.regressor(q, qd, v, acc, qd, Yb);
      ASSERT_LT((Ya - Yb).cwiseAbs().maxCoeff() / (1 + Yb.cwiseAbs().maxCoeff()), 1e-11) << convention;
    }
  }
}

// The forward dynamics' AVX2 kernels (chosen at run time where the CPU has AVX2) give the bits of
// the baseline x86-64 ones: the same operations in the same order, no fused multiply-add.
TEST(SerialSimd, Avx2KernelsGiveTheBaselineBits) {
  if (!SerialArm::avx2()) GTEST_SKIP() << "no AVX2 dispatch on this CPU or build";
  const auto arms = every_kind_of_arm();
  std::mt19937 rng(23);
  for (const auto& d : arms) {
    const SerialArm arm(d);
    const int n = arm.dof();
    for (int trial = 0; trial < 50; ++trial) {
      SerialArm::State x(2 * n);
      x << random_vec(rng, n, M_PI), random_vec(rng, n, 2);
      const JVec u = random_vec(rng, n, 50);
      SerialArm::set_avx2(false);
      const SerialArm::State base = arm.derivatives(0.3, x, u);
      SerialArm::set_avx2(true);
      ASSERT_TRUE(SerialArm::avx2());
      const SerialArm::State simd = arm.derivatives(0.3, x, u);
      ASSERT_TRUE(base.allFinite());
      for (int i = 0; i < 2 * n; ++i)
        ASSERT_EQ(std::memcmp(&base(i), &simd(i), sizeof(double)), 0)
            << d->source << ", " << n << " joints, entry " << i << ": " << base(i) << " vs " << simd(i);
    }
  }
}

}  // namespace
}  // namespace racsim::model
