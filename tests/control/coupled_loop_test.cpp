// The whole-loop analysis (control/coupled_loop.h) against independent facts:
// with the link immovable it reduces to the link-held loop of flex_loop.h (an
// independent construction: hand-written closed-loop rows there, matrix
// exponential and a monodromy by unit vectors here); the hyperperiod; the
// torque loop's bandwidth limit on the link-side gain. Its verdict against the
// full nonlinear plant: tests/sim/flex_report_test.cpp.
#include <gtest/gtest.h>

#include <cmath>

#include "racsim/control/coupled_loop.h"
#include "racsim/control/flex_loop.h"

namespace racsim::control {
namespace {

CoupledLoopModel thesis_actuators(double Kcv, double Kcp, double P6) {
  CoupledLoopModel m;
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

}  // namespace
}  // namespace racsim::control
