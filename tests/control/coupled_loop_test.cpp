// The whole-loop analysis (control/coupled_loop.h) against independent facts:
// with the link immovable it reduces to the link-held loop of flex_loop.h (an
// independent construction: hand-written closed-loop rows there, matrix
// exponential and a monodromy by unit vectors here); the hyperperiod; the
// torque loop's bandwidth limit on the link-side gain; the rigid arm as the joints
// stiffen (against a hand-derived map of the sampled rigid loop). Its verdict against the
// full nonlinear plant: tests/sim/flex_report_test.cpp.
#include <gtest/gtest.h>

#include <cmath>

#include <Eigen/Dense>
#include <unsupported/Eigen/MatrixFunctions>

#include "racsim/control/coupled_loop.h"
#include "racsim/control/flex_loop.h"

namespace racsim::control {
namespace {

CoupledLoopModel thesis_actuators(double Kcv, double Kcp, double P6) {
  CoupledLoopModel m;
  m.M0 = Mat2::Identity();
  m.D = m.G = Mat2::Zero();
  m.N = Vec2(100, 100);
  m.Ja = Vec2(0.005, 0.005);
  m.Ba = Vec2(0.02, 0.02);
  m.Kc = Vec2(100, 100);
  m.Knt = Vec2(9001, 9001);
  m.Kcv = Vec2::Constant(Kcv);
  m.Kcp = Vec2::Constant(Kcp);
  m.P6 = Vec2::Constant(P6);
  m.flex_period = 1;
  m.flex_delay = 1;
  m.tick = 1e-3;
  return m;
}

TEST(CoupledLoop, WithTheLinkImmovableItIsTheLinkHeldLoop) {
  for (const double Kcv : {50.0, 220.0, 300.0, 500.0}) {
    CoupledLoopModel m = thesis_actuators(Kcv, 30 * Kcv, 300);
    // A link of huge inertia held by a huge critically damped stiffness (poles at -2000 rad/s):
    // it does not move, and its own modes decay far faster than the actuators'.
    const double M = 1e12, w = 2000;
    m.M0 = M * Mat2::Identity();
    m.D = 2 * w * M * Mat2::Identity();
    m.G = w * w * M * Mat2::Identity();
    const auto held = analyze_flex_loop(0.5, 2, 1, Kcv, 30 * Kcv, 300, 1e-3, 1);
    const auto whole = analyze_coupled_loop(m);
    EXPECT_DOUBLE_EQ(whole.hyperperiod, 1e-3);
    EXPECT_NEAR(whole.spectral_radius, held.spectral_radius, 1e-6) << Kcv;
    EXPECT_EQ(whole.stable(), held.stable()) << Kcv;
  }
}

TEST(CoupledLoop, HyperperiodIsTheCommonPeriodOfTheTasks) {
  CoupledLoopModel m = thesis_actuators(220, 9000, 300);
  m.M0 << 9.5, 3.3, 3.3, 2.1;
  m.link.push_back(LinkTask{2, 1, Mat2::Identity() * 300, Mat2::Identity() * 5400});
  m.link.push_back(LinkTask{10, 1, Mat2::Identity(), Mat2::Identity() * 18});
  EXPECT_NEAR(analyze_coupled_loop(m).hyperperiod, 0.010, 1e-15);
}

TEST(CoupledLoop, LinkSideGainBeyondTheTorqueLoopsBandwidthIsUnstable) {
  // The searched case A gains are stable at q(0); five times the link-side gain is not: the
  // compensated actuator's torque lags (slow pole near -K_cp/K_cv = -41 rad/s).
  CoupledLoopModel m = thesis_actuators(220, 9000, 300);
  m.M0 << 9.5, 3.3, 3.3, 2.12;
  m.D = Vec2(10.8, 3.2).asDiagonal();
  const Vec2 K1(300, 120);
  m.link.push_back(LinkTask{2, 1, Mat2(K1.asDiagonal()), Mat2((18 * K1).asDiagonal())});
  EXPECT_TRUE(analyze_coupled_loop(m).stable());
  m.link[0].Kd *= 5;
  m.link[0].Kp *= 5;
  EXPECT_FALSE(analyze_coupled_loop(m).stable());
}

TEST(CoupledLoop, StiffJointsWithoutCompensatorAreTheSampledRigidArm) {
  // Kc -> infinity (well damped), no compensator, K_nt = N: the link sees u_ta through a rigid
  // joint and the reflected actuator, M0 + N^2 Ja, D + N^2 Ba. The rigid arm under PD on a 2 ms
  // task with one sample of delay has, over one period, the map (x = (q, q'), o = the output
  // computed at the previous sample, which acts now):
  //   x+ = Phi^2 x + (Phi + I) Gam o,   o+ = -(Kp q + Kd q'),   Phi, Gam: ZOH over 1 ms.
  CoupledLoopModel m = thesis_actuators(0, 0, 300);
  m.N = Vec2(1, 1);
  m.Ja = Vec2(1e-4, 1e-4);
  m.Ba = Vec2(1.0, 1.0);
  m.Knt = m.N;
  m.M0 << 9.5, 3.3, 3.3, 2.12;
  m.D = Vec2(10.8, 3.2).asDiagonal();
  m.G << -40, -20, -20, -20;
  const Mat2 Kd = Vec2(300, 120).asDiagonal(), Kp = 18 * Kd;
  const Mat2 Mr = m.M0 + Mat2(m.Ja.asDiagonal()), Dr = m.D + Mat2(m.Ba.asDiagonal());
  Eigen::Matrix<double, 6, 6> F = Eigen::Matrix<double, 6, 6>::Zero();
  F.block<2, 2>(0, 2).setIdentity();
  F.block<2, 2>(2, 0) = -Mr.inverse() * m.G;
  F.block<2, 2>(2, 2) = -Mr.inverse() * Dr;
  F.block<2, 2>(2, 4) = Mr.inverse();
  const Eigen::Matrix<double, 6, 6> E = (F * 1e-3).exp();
  const Eigen::Matrix4d Phi = E.block<4, 4>(0, 0);
  const Eigen::Matrix<double, 4, 2> Gam = E.block<4, 2>(0, 4);
  auto rigid = [&](double gain) {  // the hand-derived map's spectral radius
    Eigen::Matrix<double, 6, 6> mono = Eigen::Matrix<double, 6, 6>::Zero();
    mono.block<4, 4>(0, 0) = Phi * Phi;
    mono.block<4, 2>(0, 4) = (Phi + Eigen::Matrix4d::Identity()) * Gam;
    mono.block<2, 2>(4, 0) = -gain * Kp;
    mono.block<2, 2>(4, 2) = -gain * Kd;
    return mono.eigenvalues().cwiseAbs().maxCoeff();
  };
  auto whole = [&](double Kc, double gain) {  // joint mode near sqrt(Kc / Ja), damping ratio Ba / (2 sqrt(Kc Ja))
    CoupledLoopModel k = m;
    k.Kc = Vec2(Kc, Kc);
    k.link.push_back(LinkTask{2, 1, gain * Kd, gain * Kp});
    return analyze_coupled_loop(k).spectral_radius;
  };
  // A stable and an unstable gain (6x): the whole loop converges to the rigid map like 1/Kc
  // (measured for the unstable gain: 1.8e-4, 1.8e-5, 1.9e-6 at Kc = 1e6, 1e7, 1e8).
  EXPECT_LT(rigid(1), 1);
  EXPECT_GT(rigid(6), 1);
  for (const double gain : {1.0, 6.0}) {
    const double r = rigid(gain);
    EXPECT_LT(std::abs(whole(1e8, gain) - r), 1e-5 * r) << gain;
  }
  const double d6 = std::abs(whole(1e6, 6) - rigid(6)), d7 = std::abs(whole(1e7, 6) - rigid(6)),
               d8 = std::abs(whole(1e8, 6) - rigid(6));
  EXPECT_GT(d6 / d7, 5);
  EXPECT_GT(d7 / d8, 5);
}

}  // namespace
}  // namespace racsim::control
