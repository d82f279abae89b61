// The task-space blocks (control/force_blocks.h) and their geometry (control/task_space.h): the
// selection matrices are orthogonal projections that sum to I; the orientation error is the
// rotation vector that takes the measured axes to the reference's; each block's wrench, mapped back
// from its joint torques through Jᵀ, is the law of its header written out by hand, with the force
// integral the trapezoid rule at the task's period.
#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <stdexcept>

#include "racsim/control/force_blocks.h"
#include "racsim/control/task_space.h"

namespace racsim::control {
namespace {

Eigen::Matrix3d random_rotation(std::mt19937& g) {
  std::normal_distribution<double> n(0, 1);
  return Eigen::Quaterniond(n(g), n(g), n(g), n(g)).normalized().toRotationMatrix();
}

TEST(TaskSpace, SelectionsAreOrthogonalProjectionsThatSumToIdentity) {
  std::mt19937 g(7);
  for (int trial = 0; trial < 64; ++trial) {
    const Eigen::Matrix3d R = random_rotation(g);
    Vec6 s;
    for (int i = 0; i < 6; ++i) s(i) = (trial >> i) & 1;
    const Mat6 S = selection(R, s), Sf = selection(R, Vec6::Ones() - s);
    EXPECT_TRUE(is_orthogonal_projection(S));
    EXPECT_TRUE(is_orthogonal_projection(Sf));
    EXPECT_LT((S + Sf - Mat6::Identity()).cwiseAbs().maxCoeff(), 1e-14);
    EXPECT_LT((S * Sf).cwiseAbs().maxCoeff(), 1e-14);
    EXPECT_NEAR(S.trace(), s.sum(), 1e-12);  // the rank: the number of motion directions
  }
  // An entry other than 0 and 1 is not a projection (the scenario reader refuses it).
  Vec6 half = Vec6::Ones();
  half(2) = 0.5;
  EXPECT_FALSE(is_orthogonal_projection(selection(Eigen::Matrix3d::Identity(), half)));
}

TEST(TaskSpace, OrientationErrorIsTheRotationVectorFromMeasuredToReference) {
  std::mt19937 g(11);
  std::uniform_real_distribution<double> u(0, 1);
  for (const double theta : {0.0, 1e-10, 1e-5, 0.3, 1.5, 3.0, M_PI - 1e-7, M_PI - 1e-10}) {
    for (int trial = 0; trial < 8; ++trial) {
      const Eigen::Matrix3d R = random_rotation(g);
      const Eigen::Vector3d k = random_rotation(g).col(0);
      const Eigen::Matrix3d Rr = Eigen::AngleAxisd(theta, k).toRotationMatrix() * R;
      const Eigen::Vector3d e = orientation_error(Rr, R);
      // Near π the axis's sense is ambiguous (θ k̂ and −θ k̂ are one rotation): compare as rotations.
      const Eigen::Matrix3d back = Eigen::AngleAxisd(e.norm(), e.norm() > 0 ? e.normalized() : k).toRotationMatrix();
      EXPECT_LT((back * R - Rr).cwiseAbs().maxCoeff(), 1e-9) << theta;
      EXPECT_NEAR(e.norm(), theta, 1e-9 + 1e-9 * theta) << theta;
      if (theta < 3.0) {
        EXPECT_LT((e - theta * k).norm(), 1e-9) << theta;
      }
    }
  }
}

// A sample's task signals with an invertible J (6 joints), so a block's wrench is J⁻ᵀ u.
struct Fixture {
  TaskSignals ts;
  Signals s;
  Fixture() {
    std::mt19937 g(3);
    std::uniform_real_distribution<double> u(-1, 1);
    ts.J.resize(6, 6);
    for (int i = 0; i < 6; ++i)
      for (int j = 0; j < 6; ++j) ts.J(i, j) = u(g) + (i == j ? 3.0 : 0.0);
    ts.ref.pose.R = random_rotation(g);
    ts.ref.pose.p = Eigen::Vector3d(0.4, -0.1, 0.3);
    ts.measured.pose.R = Eigen::AngleAxisd(0.02, Eigen::Vector3d(1, 2, 3).normalized()).toRotationMatrix() * ts.ref.pose.R;
    ts.measured.pose.p = ts.ref.pose.p + Eigen::Vector3d(0.003, -0.002, 0.001);
    for (int i = 0; i < 6; ++i) ts.ref.velocity(i) = u(g), ts.measured.velocity(i) = u(g);
    ts.has_ref = ts.has_measured = true;
    s.task = &ts;
  }
  Vec6 wrench_of(const JVec& u) const { return ts.J.transpose().lu().solve(Vec6(u)); }
};

TEST(ForceBlocks, TaskMotionIsThePdOfTheMotionDirectionsInTheTaskFrame) {
  Fixture f;
  std::mt19937 g(5);
  const Eigen::Matrix3d Rt = random_rotation(g);
  Vec6 s, Kp, Kd;
  s << 1, 0, 1, 1, 0, 1;
  Kp << 2000, 3000, 4000, 50, 60, 70;
  Kd << 100, 110, 120, 5, 6, 7;
  TaskMotionBlock b(Rt, s, Kp, Kd);
  const Vec6 F = f.wrench_of(b.update(f.s));
  // By hand: the errors in the task frame, then back to the base.
  const Mat6 Rb = twist_rotation(Rt);
  Vec6 ex;
  ex << f.ts.ref.pose.p - f.ts.measured.pose.p, orientation_error(f.ts.ref.pose.R, f.ts.measured.pose.R);
  const Vec6 ev = f.ts.ref.velocity - f.ts.measured.velocity;
  const Vec6 want = Rb * s.cwiseProduct(Kp.cwiseProduct(Rb.transpose() * ex) + Kd.cwiseProduct(Rb.transpose() * ev));
  EXPECT_LT((F - want).cwiseAbs().maxCoeff(), 1e-9 * want.cwiseAbs().maxCoeff());
  // Nothing in a force direction: the task-frame wrench's y and ry are zero.
  const Vec6 Ft = Rb.transpose() * F;
  EXPECT_NEAR(Ft(1), 0, 1e-9);
  EXPECT_NEAR(Ft(4), 0, 1e-9);
  // Isotropic gains in every direction do not depend on the task frame.
  TaskMotionBlock iso1(Rt, Vec6::Ones(), Vec6::Constant(1000), Vec6::Constant(50));
  TaskMotionBlock iso2(Eigen::Matrix3d::Identity(), Vec6::Ones(), Vec6::Constant(1000), Vec6::Constant(50));
  EXPECT_LT((iso1.update(f.s) - iso2.update(f.s)).cwiseAbs().maxCoeff(), 1e-9);
}

TEST(ForceBlocks, ForceIntegralIsTheTrapezoidRuleOnTheForceDirectionsOnly) {
  Fixture f;
  const double T = 0.002;
  Vec6 s, Fd, Ki, zero = Vec6::Zero(), none = Vec6::Constant(HUGE_VAL);
  s << 1, 1, 0, 1, 1, 1;  // force along z
  Fd << 0, 0, 20, 0, 0, 0;
  Ki << 7, 7, 5, 7, 7, 7;
  ForceBlock b(Eigen::Matrix3d::Identity(), s, Fd, zero, Ki, zero, none, T);
  // The tool applies 12 N along z and 3 N along x: the environment's wrench on it is the opposite.
  f.ts.wrench << -3, 0, -12, 0, 0, 0;
  f.ts.has_wrench = true;
  const double e = 20 - 12;
  for (int k = 0; k < 5; ++k) {
    const Vec6 F = f.wrench_of(b.update(f.s));
    // I_k = T e (k + 1/2): the trapezoid from rest (e_{-1} = 0).
    const double I = T * e * (k + 0.5);
    EXPECT_NEAR(F(2), 20 + 5 * I, 1e-9) << k;
    for (int i : {0, 1, 3, 4, 5}) EXPECT_NEAR(F(i), 0, 1e-9) << k << " " << i;
  }
  // Proportional gain, active damping and the windup clamp.
  Vec6 Kf = Vec6::Constant(0.5), Kd = Vec6::Constant(30), w = Vec6::Constant(1e-3);
  ForceBlock c(Eigen::Matrix3d::Identity(), s, Fd, Kf, Ki, Kd, w, T);
  for (int k = 0; k < 3; ++k) {
    const Vec6 F = f.wrench_of(c.update(f.s));
    const double I = std::min(T * e * (k + 0.5), 1e-3);
    EXPECT_NEAR(F(2), 20 + 0.5 * e + 5 * I - 30 * f.ts.measured.velocity(2), 1e-9) << k;
  }
  c.reset();
  const Vec6 F0 = f.wrench_of(c.update(f.s));
  EXPECT_NEAR(F0(2), 20 + 0.5 * e + 5 * std::min(T * e / 2, 1e-3) - 30 * f.ts.measured.velocity(2), 1e-9);
}

TEST(ForceBlocks, ImpedanceIsASpringAndDamperToTheReferencePlusTheWrench) {
  Fixture f;
  Vec6 K, D, Fd;
  K << 1000, 1500, 2000, 20, 30, 40;
  D << 50, 60, 70, 2, 3, 4;
  Fd << 0, 0, -10, 0, 0, 0.5;
  ImpedanceBlock b(Eigen::Matrix3d::Identity(), K, D, Fd);
  Vec6 ex;
  ex << f.ts.ref.pose.p - f.ts.measured.pose.p, orientation_error(f.ts.ref.pose.R, f.ts.measured.pose.R);
  const Vec6 want = K.cwiseProduct(ex) + D.cwiseProduct(f.ts.ref.velocity - f.ts.measured.velocity) + Fd;
  EXPECT_LT((f.wrench_of(b.update(f.s)) - want).cwiseAbs().maxCoeff(), 1e-9 * want.cwiseAbs().maxCoeff());
}

TEST(TaskSpace, MotionProjectionKeepsTheMotionDirectionsAndIsAProjection) {
  Fixture f;  // an invertible 6 x 6 J
  std::mt19937 g(9);
  Vec6 s;
  s << 1, 0, 1, 1, 1, 0;
  const Mat6 S = selection(random_rotation(g), s);
  const JMat P = motion_projection(f.ts.J, S);
  EXPECT_LT((P * P - P).cwiseAbs().maxCoeff(), 1e-6);
  EXPECT_LT((f.ts.J * P - S * f.ts.J).cwiseAbs().maxCoeff(), 1e-6);  // J P = S J
  EXPECT_NEAR(P.trace(), s.sum(), 1e-6);
  // On an arm of two joints (a planar one's J: rows x, z and ry), the least-squares realization:
  // the residual J P e − S J e is orthogonal to J's range, and S = I gives P = I.
  model::Jacobian J2 = model::Jacobian::Zero(6, 2);
  J2(0, 0) = 0.8, J2(0, 1) = 0.3, J2(2, 0) = -0.2, J2(2, 1) = 0.5, J2(4, 0) = 1, J2(4, 1) = 1;
  Vec6 only_x = Vec6::Zero();
  only_x(0) = 1;
  const Mat6 Sx = selection(Eigen::Matrix3d::Identity(), only_x);
  const JMat P2 = motion_projection(J2, Sx);
  const JVec e = JVec::LinSpaced(2, 0.3, -0.7);
  EXPECT_LT((J2.transpose() * (J2 * (P2 * e) - Sx * (J2 * e))).cwiseAbs().maxCoeff(), 1e-6);
  EXPECT_LT((motion_projection(J2, Mat6::Identity()) - JMat::Identity(2, 2)).cwiseAbs().maxCoeff(), 1e-6);
}

TEST(ForceBlocks, AdmittanceMovesTheReferenceByTheForceErrorsIntegral) {
  // M = 0, K = 0: D dx' = e_F, so dx is the trapezoid integral of e_F / D and dx' = e_F / D;
  // the joints' offset dq = J⁻¹ dx (J square), and u = K1 (y + dq' + Λ dq).
  Fixture f;
  const double T = 0.001, D = 500;
  Vec6 Fd;
  Fd << 0, 0, -20, 0, 0, 0;  // press down with 20 N
  f.ts.wrench << 0, 0, 8, 0, 0, 0;  // the surface pushes back 8 N: e_F = -20 + 8 = -12 along z
  f.ts.has_wrench = true;
  f.s.y = JVec::LinSpaced(6, 0.01, 0.06);
  const JVec K1 = JVec::Constant(6, 40), lambda = JVec::Constant(6, 20);
  AdmittanceBlock b(Eigen::Matrix3d::Identity(), Vec6::Zero(), Vec6::Constant(D), Vec6::Zero(), Fd, K1, lambda, T);
  const double e = -12;
  for (int k = 0; k < 4; ++k) {
    const JVec u = b.update(f.s);
    Vec6 dx = Vec6::Zero(), dv = Vec6::Zero();
    dx(2) = T * e / D * (k + 0.5);
    dv(2) = e / D;
    const JVec dq = f.ts.J.lu().solve(dx), dqd = f.ts.J.lu().solve(dv);
    const JVec want = K1.cwiseProduct(f.s.y + dqd + lambda.cwiseProduct(dq));
    EXPECT_LT((u - want).cwiseAbs().maxCoeff(), 1e-6 * want.cwiseAbs().maxCoeff()) << k;
  }
  // Second order with a spring: the offset settles at e_F / K (the DC gain 1/K).
  AdmittanceBlock c(Eigen::Matrix3d::Identity(), Vec6::Constant(2), Vec6::Constant(D), Vec6::Constant(4000), Fd, K1,
                    lambda, T);
  ChannelList ch;
  c.channels(ch);
  for (int k = 0; k < 20000; ++k) c.update(f.s);
  ASSERT_EQ(ch[0].path, "controller/admittance/dx");
  EXPECT_NEAR(ch[0].data[2], e / 4000, 1e-9);
  EXPECT_NEAR(ch[0].data[0], 0, 1e-15);
}

TEST(ForceBlocks, StiffnessEstimateFindsTheSpringAndScalesTheForceGains) {
  // The tool pressed along −z on a spring of K = 3e4 N/m whose surface is at z_s: the applied force
  // F_a,z = K (z − z_s) (downward pushing is negative). Samples at varying depths, noise-free: the
  // recursive least squares recovers K from K0 = 1e5; outside contact (|F| < F_min) nothing moves.
  Fixture f;
  f.ts.has_wrench = true;
  const double K = 3e4, zs = 0.62;
  StiffnessEstimateBlock est(Eigen::Matrix3d::Identity(), 2, 1e5, 1e5, 0.995, 1.0);
  f.ts.measured.pose.p.z() = 0.70;  // above the surface: no force
  f.ts.wrench.setZero();
  est.update(f.s);
  EXPECT_DOUBLE_EQ(est.estimate(), 1e5);
  for (int k = 0; k < 400; ++k) {
    const double z = zs - 1e-3 - 5e-4 * std::sin(0.05 * k);  // 0.5 to 1.5 mm deep
    f.ts.measured.pose.p.z() = z;
    f.ts.wrench << 0, 0, -K * (z - zs), 0, 0, 0;  // the surface pushes up
    est.update(f.s);
  }
  EXPECT_NEAR(est.estimate(), K, 1e-3 * K);
  // The force block's Ki and Kf at K_ref / K_hat: with K_hat = K, Ki's share is (1e5 / 3e4) times
  // the unscaled block's.
  Vec6 s, Fd, Ki = Vec6::Constant(10), zero = Vec6::Zero(), none = Vec6::Constant(HUGE_VAL);
  s << 1, 1, 0, 1, 1, 1;
  Fd << 0, 0, -20, 0, 0, 0;
  ForceBlock plain(Eigen::Matrix3d::Identity(), s, Fd, zero, Ki, zero, none, 0.001);
  ForceBlock scaled(Eigen::Matrix3d::Identity(), s, Fd, zero, Ki, zero, none, 0.001);
  scaled.set_stiffness_estimate(&est);
  const double Fp = f.wrench_of(plain.update(f.s))(2), Fs = f.wrench_of(scaled.update(f.s))(2);
  EXPECT_NEAR(Fs - (-20), (1e5 / est.estimate()) * (Fp - (-20)), 1e-9);
}

TEST(ForceBlocks, PhasesSwitchTheSelectionAtTheirSamples) {
  // z in motion until 1 s, in force from then on: the force block outputs nothing before (and its
  // integral stays 0), its press from the sample at t = 1 s; the motion block the reverse along z.
  Fixture f;
  f.ts.has_wrench = true;
  f.ts.wrench.setZero();
  Vec6 all = Vec6::Ones(), press = Vec6::Ones();
  press(2) = 0;
  Vec6 Fd = Vec6::Zero(), Ki = Vec6::Constant(5), zero = Vec6::Zero(), none = Vec6::Constant(HUGE_VAL);
  Fd(2) = -20;
  ForceBlock b(Eigen::Matrix3d::Identity(), all, Fd, zero, Ki, zero, none, 0.5);
  b.set_phases({{1.0, press}});
  TaskMotionBlock m(Eigen::Matrix3d::Identity(), all, Vec6::Constant(1000), Vec6::Zero());
  m.set_phases({{1.0, press}});
  f.s.t = 0.5;
  EXPECT_LT(f.wrench_of(b.update(f.s)).cwiseAbs().maxCoeff(), 1e-12);
  EXPECT_GT(std::abs(f.wrench_of(m.update(f.s))(2)), 1.0);
  f.s.t = 1.0;
  // e_F = -20 from rest: I = (T/2)(e + 0) = -5, F = -20 + 5 (-5).
  EXPECT_NEAR(f.wrench_of(b.update(f.s))(2), -20 + 5 * (0.25 * -20), 1e-9);
  EXPECT_NEAR(f.wrench_of(m.update(f.s))(2), 0, 1e-9);
}

TEST(ForceBlocks, WithoutTaskSignalsABlockRefusesToRun) {
  Signals s;
  TaskMotionBlock b(Eigen::Matrix3d::Identity(), Vec6::Ones(), Vec6::Ones(), Vec6::Ones());
  EXPECT_THROW(b.update(s), std::logic_error);
  Fixture f;  // task signals, but no sensor: the force block needs one
  ForceBlock c(Eigen::Matrix3d::Identity(), Vec6::Zero(), Vec6::Zero(), Vec6::Zero(), Vec6::Ones(), Vec6::Zero(),
               Vec6::Constant(HUGE_VAL), 0.001);
  EXPECT_THROW(c.update(f.s), std::logic_error);
}

}  // namespace
}  // namespace racsim::control
