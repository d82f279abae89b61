// The flexible-joint arm: at rest under its holding torque; as Kc → ∞ and
// Ja → 0 (N = 1) its link motion approaches the rigid arm's under the same input.
#include <gtest/gtest.h>

#include "racsim/model/flexible_arm.h"
#include "racsim/sim/integrator.h"

namespace racsim::model {
namespace {

PlantConfig flexible(double Kc, double Ja, double N) {
  PlantConfig c;
  c.type = "flexible2";
  c.Kc = Diag(Kc);
  c.Ja = Diag(Ja);
  c.Ba = Diag(0.0);
  c.Fc = Diag(0.0);
  c.N = Diag(N);
  return c;
}

TEST(FlexibleArm, RestsUnderItsHoldingTorque) {
  const FlexibleArm a(flexible(100, 0.005, 100), DisturbanceConfig{});
  const Vec2 ql(-1.0, -0.5);
  FlexibleArm::State x;
  x << ql, a.resting_actuators(ql), Vec2::Zero(), Vec2::Zero();
  const Vec2 v = x.segment<2>(2).cwiseQuotient(a.N()) - ql;
  const Vec2 hold = a.Kc().cwiseProduct(v).cwiseQuotient(a.N());  // N⁻¹ Kc v
  EXPECT_LT(a.derivatives(0, x, hold).cwiseAbs().maxCoeff(), 1e-12);
  EXPECT_LT((a.Kc().cwiseProduct(v) - a.link().gravity(ql)).cwiseAbs().maxCoeff(), 1e-12);  // springs hold gravity
}

TEST(FlexibleArm, ApproachesTheRigidArmAsTheJointsStiffen) {
  // Open loop, the same input: gravity at the start plus a sinusoid, 0.3 s.
  const RigidArm rigid(PlantConfig{}, DisturbanceConfig{});
  const Vec2 q0(-0.8, 0.6);
  auto u_of = [&](double t) -> Vec2 { return rigid.gravity(q0) + Vec2(20 * std::sin(7 * t), 8 * std::cos(5 * t)); };
  RigidArm::State xr;
  xr << q0, Vec2::Zero();
  sim::Stepper<RigidArm::State> sr(sim::Method::rk45);
  for (int k = 0; k < 3000; ++k) {
    const Vec2 u = u_of(k * 1e-4);
    sr.invalidate();  // the input changed: no FSAL reuse
    sr.step([&](double t, const RigidArm::State& x) { return rigid.derivatives(t, x, u); }, k * 1e-4, xr, 1e-4);
  }
  double last = HUGE_VAL;
  for (const double Kc : {1e2, 1e3, 1e4}) {  // Kc → ∞ and Ja = 1e-3/Kc → 0 together
    const FlexibleArm a(flexible(Kc, 1e-3 / Kc, 1.0), DisturbanceConfig{});
    FlexibleArm::State x;
    x << q0, a.resting_actuators(q0), Vec2::Zero(), Vec2::Zero();
    sim::Stepper<FlexibleArm::State> st(sim::Method::rk45_adaptive, 1e-10, 1e-12);
    for (int k = 0; k < 3000; ++k) {
      const Vec2 u = u_of(k * 1e-4);
      st.invalidate();
      st.step([&](double t, const FlexibleArm::State& s) { return a.derivatives(t, s, u); }, k * 1e-4, x, 1e-4);
    }
    const double diff = (x.segment<2>(0) - xr.head<2>()).cwiseAbs().maxCoeff();
    EXPECT_LT(diff, 0.5 * last) << "Kc = " << Kc;  // converges as the joint stiffens
    last = diff;
  }
  EXPECT_LT(last, 1e-7);
}

TEST(FlexDesign, KtAndPuEqualTheThesisValues) {
  // Case A: Kc = 100, K_cp = 150 Kc, K_nt = (12e3, 6e3): K_t = 15e3, P_u = (0.8, 0.4).
  // Case B: Kc = 10, K_cp = 900 Kc, K_nt = (8e4, 4e4): K_t = 9e4, P_u = (8/9, 4/9).
  // (K_t = N⁻¹ Kc ... = 15001 and 90001 exactly; the thesis prints them rounded.)
  const struct {
    double Kc, Kcv, Kcp, kt;
    Vec2 Knt, Pu;
  } cases[] = {{100, 500, 15000, 15e3, Vec2(12e3, 6e3), Vec2(0.8, 0.4)},
               {10, 300, 9000, 9e4, Vec2(8e4, 4e4), Vec2(8.0 / 9, 4.0 / 9)}};
  for (const auto& c : cases) {
    PlantConfig cfg;
    cfg.type = "flexible2";
    cfg.Kc = Diag(c.Kc);
    const FlexibleArm a(cfg, DisturbanceConfig{});
    const FlexDesign d = flex_design(a.N(), a.Kc(), a.Ja(), a.Ba(), Vec2::Constant(c.Kcv), Vec2::Constant(c.Kcp), c.Knt);
    for (int i = 0; i < 2; ++i) {
      EXPECT_NEAR(d.Kt(i), c.kt, 1e-4 * c.kt) << c.Kc;
      EXPECT_NEAR(d.Pu(i), c.Pu(i), 1e-4) << c.Kc;
    }
    // The uncompensated prefilter: sqrt(2) and sqrt(0.2) rad/s; compensated ζ above 1/√3.
    EXPECT_NEAR(d.wn_uncompensated(0), std::sqrt(c.Kc / 50), 1e-12);
    EXPECT_GT(d.zeta(0), 1 / std::sqrt(3.0));
  }
}

}  // namespace
}  // namespace racsim::model
