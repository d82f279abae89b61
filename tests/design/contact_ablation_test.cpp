// The ablation of the adaptive hybrid law (docs/contact.md, "Ablation of the adaptive hybrid law")
// on scenarios/contact/puma560_adaptive_hybrid_press.yaml: a table ten times softer than the
// force gains' K_ref, half of every parameter known at t = 0, a 2 kg payload at 3.5 s. The variants
// are ablate's own (without_blocks of the resolved scenario), and each block the study credits buys
// what it says, by a margin well inside the measured one:
//   stiffness_estimate  the force error RMS in contact without it >= 3 x the full law's (measured 5.2 x)
//   projection          the force error RMS without it >= 2.5 x (measured 4.0 x)
//   adaptation          the free directions' position error RMS without it >= 1.5 x (measured 2.1 x)
// and the full law holds 20 N within 0.5 N RMS with no contact loss before the lift-off. The same
// margins fail on the table the gains were tuned for (K_e = K_ref = 1e5 N/m), where the estimate
// has nothing to correct: the test can fail (ContactAblation.TheEstimatesMarginNeedsTheMistunedTable).
#include <gtest/gtest.h>

#include <cmath>
#include <string>
#include <vector>

#include "../support/capture_sink.h"
#include "racsim/design/ablate.h"
#include "racsim/io/scenario_yaml.h"
#include "racsim/sim/simulation.h"

namespace racsim::design {
namespace {

const std::string kScenario = RACSIM_SOURCE_DIR "/scenarios/contact/puma560_adaptive_hybrid_press.yaml";
constexpr double kTarget = 20, kT0 = 2.5, kT1 = 5.0;  // N; the press and the circle, s

struct ContactFigures {
  double force_rms = NAN;  // RMS of |F_z - 20 N| on [2.5, 5) s
  double free_rms = NAN;   // RMS of the tool's x-y position error on [2.5, 5) s, m
  int losses = 0;          // contact-to-free transitions before 5 s
};

/// ablate's variant of the scenario without `removed` (none: the full law), run and measured.
ContactFigures run_variant(const std::vector<std::string>& removed, const std::vector<std::string>& sets = {}) {
  io::LoadOptions o;
  o.sets = sets;
  const std::string resolved = io::to_yaml(io::load_scenario_file(kScenario, o));
  const sim::Scenario s = io::load_scenario_text(without_blocks(resolved, removed), kScenario);
  testing::CaptureSink sink;
  const sim::RunResult r = sim::simulate(s, &sink);
  EXPECT_EQ(r.status, sim::Status::completed) << r.reason;
  const auto& t = sink["time"];
  const auto& F = sink["plant/contact_force"];
  const auto& c = sink["plant/in_contact"];
  const auto& p_ref = sink["reference/tool_p"];
  const auto& p = sink["plant/tool_p"];
  ContactFigures f;
  double sf = 0, se = 0;
  int n = 0;
  for (std::size_t i = 0; i < t.size(); ++i) {
    if (i > 0 && c[i - 1][0] > 0 && c[i][0] == 0 && t[i][0] < kT1) ++f.losses;
    if (t[i][0] < kT0 || t[i][0] >= kT1) continue;
    sf += (F[i][2] - kTarget) * (F[i][2] - kTarget);
    se += std::pow(p_ref[i][0] - p[i][0], 2) + std::pow(p_ref[i][1] - p[i][1], 2);
    ++n;
  }
  EXPECT_GT(n, 2000);  // logged every 1 ms
  f.force_rms = std::sqrt(sf / n);
  f.free_rms = std::sqrt(se / n);
  return f;
}

TEST(ContactAblation, EachBlockOfTheAdaptiveHybridLawBuysWhatTheStudySays) {
  const ContactFigures full = run_variant({});
  EXPECT_LT(full.force_rms, 0.5);
  EXPECT_EQ(full.losses, 0);
  const ContactFigures no_estimate = run_variant({"stiffness_estimate"});
  EXPECT_GT(no_estimate.force_rms, 3 * full.force_rms) << full.force_rms;
  const ContactFigures no_projection = run_variant({"projection"});
  EXPECT_GT(no_projection.force_rms, 2.5 * full.force_rms) << full.force_rms;
  const ContactFigures no_adaptation = run_variant({"adaptation"});
  EXPECT_GT(no_adaptation.free_rms, 1.5 * full.free_rms) << full.free_rms;
  // What the removals do not cost, as the study reports it: the estimate and the projection leave
  // the free directions alone to 10 %, the adaptation the force error (it even lowers it).
  EXPECT_NEAR(no_estimate.free_rms, full.free_rms, 0.1 * full.free_rms);
  EXPECT_LT(no_adaptation.force_rms, 1.5 * full.force_rms);
}

TEST(ContactAblation, TheEstimatesMarginNeedsTheMistunedTable) {
  // On the table the force gains were designed for the estimate has nothing to correct: the
  // margin of the test above is not met (the test is not true of any table).
  const std::vector<std::string> tuned{"environment.plane.K_e=1e5"};
  const ContactFigures full = run_variant({}, tuned);
  const ContactFigures no_estimate = run_variant({"stiffness_estimate"}, tuned);
  EXPECT_LT(no_estimate.force_rms, 3 * full.force_rms) << full.force_rms << " " << no_estimate.force_rms;
}

}  // namespace
}  // namespace racsim::design
