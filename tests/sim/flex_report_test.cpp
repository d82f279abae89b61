// The design report's whole-loop verdict (sim/flex_report.h) against full runs
// of the nonlinear flexible arm (friction, Coriolis, gravity, the moving
// configuration): case A tracking under the link-side PD with exact fixed
// estimates, no saturation, over a grid of K_cp (K_cv = K_cp / 30), K1 and λ on
// both sides of the boundary. A verdict of stable completes, unstable diverges.
#include <gtest/gtest.h>

#include "racsim/io/scenario_yaml.h"
#include "racsim/sim/flex_report.h"
#include "racsim/sim/simulation.h"

#include <cmath>

namespace racsim::sim {
namespace {

Scenario pd_case_a(int Kcp, int K1, int lambda) {
  io::LoadOptions o;
  o.sets = {"expect={}", "saturation=.inf", "controller.adaptation.P=0", "controller.feedforward.x0=true",
            "controller.adaptive_feedback=[]",
            "controller.flexibility={Kcv: " + std::to_string(Kcp / 30) + ", Kcp: " + std::to_string(Kcp) +
                ", P6: 300, Knc: 100}",
            "controller.feedback.K1=[" + std::to_string(K1) + ", " + std::to_string(K1 * 2 / 5) + "]",
            "controller.lambda=" + std::to_string(lambda)};
  return io::load_scenario_file(RACSIM_SOURCE_DIR "/scenarios/thesis/ch6_case_a_tuned.yaml", o);
}

TEST(FlexReport, WholeLoopVerdictAgreesWithTheNonlinearPlant) {
  struct Point {
    int Kcp, K1, lambda;
    bool stable;  // the verdict, which the run must agree with
  };
  // Worst spectral radii (frozen along the reference): 0.995, 1.025, 1.092, 1.038, 0.985, 0.987, 1.021.
  for (const Point& p : {Point{1500, 100, 5, true}, Point{1500, 200, 10, false}, Point{1500, 600, 20, false},
                         Point{3000, 400, 10, false}, Point{6000, 400, 10, true}, Point{9000, 600, 10, true},
                         Point{6000, 600, 20, false}}) {
    const Scenario s = pd_case_a(p.Kcp, p.K1, p.lambda);
    const FlexReport r = flex_report(s);
    EXPECT_EQ(r.coupled_worst.stable(), p.stable) << p.Kcp << " " << p.K1 << " " << p.lambda;
    const RunResult run = simulate(s, nullptr);
    EXPECT_EQ(run.status, r.coupled_worst.stable() ? Status::completed : Status::diverged)
        << p.Kcp << " " << p.K1 << " " << p.lambda << ": radius " << r.coupled_worst.spectral_radius;
  }
}

TEST(FlexReport, TheSearchedGainsAreStableAndTheThesisCaseAIsNot) {
  io::LoadOptions o;
  auto thesis = [&](const std::string& name) {
    return io::load_scenario_file(RACSIM_SOURCE_DIR "/scenarios/thesis/" + name + ".yaml", o);
  };
  for (const char* name : {"ch6_case_a_tuned", "ch6_case_b_tuned"}) {
    const FlexReport r = flex_report(thesis(name));
    EXPECT_TRUE(r.held[0].stable() && r.held[1].stable()) << name;
    EXPECT_TRUE(r.coupled_worst.stable()) << name;
    EXPECT_EQ(r.coupled_samples, 81);
  }
  const FlexReport a = flex_report(thesis("ch6_case_a"));
  EXPECT_FALSE(a.coupled_start.stable());  // radius 1.72 per 10 ms: unstable already at q(0)
  EXPECT_GT(a.coupled_worst.spectral_radius, 1.5);
}

TEST(FlexReport, SpectralRadiusIsTheGrowthOfTheHyperperiodMapAndIsWellConditioned) {
  // Case B at q(0): the map mixes radians and 1e4 N*m, and its dominant eigenvalue is nearly
  // defective (the two joints' loops are alike): its digits beyond ~1e-3 are round-off. The
  // spectral radius must equal the growth of the map's powers, lim ||Phi^k||^(1/k) (k = 2^14),
  // and must not move when the model changes by round-off. Without balancing, the eigenvalues
  // are off by 7e-3 and move by 5e-3 under a 1e-14 change.
  const Scenario s = io::load_scenario_file(RACSIM_SOURCE_DIR "/scenarios/thesis/ch6_case_b.yaml");
  const model::FlexibleArm arm(s.plant, s.disturbance);
  const JVec q0 = Vec2(s.initial.q->at(0), s.initial.q->at(1));
  const auto m = coupled_model(s, arm, q0);
  const double radius = control::analyze_coupled_loop(m).spectral_radius;
  Eigen::MatrixXd P = control::coupled_loop_monodromy(m);
  double log_norm = 0;
  int k = 1;
  for (int i = 0; i < 14; ++i, k *= 2) {
    P = P * P;
    const double nrm = P.norm();
    log_norm = 2 * log_norm + std::log(nrm);
    P /= nrm;
  }
  const double growth = std::exp(log_norm / k);  // ||Phi^k||^(1/k)
  EXPECT_NEAR(growth, radius, 3e-3);
  for (const double eps : {1e-14, 1e-12, 1e-10}) {
    auto perturbed = m;
    perturbed.M0(0, 0) *= 1 + eps;
    EXPECT_NEAR(control::analyze_coupled_loop(perturbed).spectral_radius, radius, 2e-3) << eps;
  }
}

}  // namespace
}  // namespace racsim::sim
