// The thesis's claims (SPEC 5), checked on the scenarios in scenarios/thesis/
// under the pinned semantics (SPEC 8). Where a claim holds, it is asserted with
// margin; where it does not, what racsim finds is asserted, next to the variant
// (another reading, or gains found by search) under which it does hold.
// docs/thesis.md gives the numbers.
#include <gtest/gtest.h>

#include <numeric>

#include "../support/capture_sink.h"
#include "racsim/io/scenario_yaml.h"
#include "racsim/sim/simulation.h"

namespace racsim {
namespace {

sim::Scenario load(const std::string& name, const std::vector<std::string>& sets = {}) {
  io::LoadOptions o;
  o.sets = sets;
  return io::load_scenario_file(RACSIM_SOURCE_DIR "/scenarios/thesis/" + name + ".yaml", o);
}
sim::RunResult run(const std::string& name, const std::vector<std::string>& sets = {}) {
  return sim::simulate(load(name, sets), nullptr);
}

// ---- chapter 3 ---------------------------------------------------------------------

TEST(Chapter3, SlotineLiIsTwoNormWithoutRhoAndBlocks) {
  const auto sl = run("ch3_slotine_single_zero");
  const auto tn = run("ch3_two_norm_single_zero",
                      {"controller.feedforward.rho=0", "controller.adaptive_feedback=[]"});
  EXPECT_EQ(sl.metrics.max_abs_e, tn.metrics.max_abs_e);  // bit for bit: the same blocks
  EXPECT_EQ(sl.metrics.rms_e, tn.metrics.rms_e);
  EXPECT_EQ(sl.metrics.peak_xbar_norm, tn.metrics.peak_xbar_norm);
}

TEST(Chapter3, TwoNormCutsSlotineLiErrorsUnderTheUnitGainReading) {
  // Thesis: "reduces the tracking errors of Slotine's scheme by up to 2/3".
  for (const char* x0 : {"zero", "true"}) {
    SCOPED_TRACE(x0);
    const auto sl = run(std::string("ch3_slotine_single_") + x0);
    const auto tn = run(std::string("ch3_two_norm_single_") + x0 + "_unitgain");
    ASSERT_EQ(tn.status, sim::Status::completed);
    const Vec2 ratio = tn.metrics.max_abs_e.cwiseQuotient(sl.metrics.max_abs_e);
    EXPECT_LT(ratio.maxCoeff(), 0.55) << ratio.transpose();  // measured 0.42 / 0.35 (zero), 0.35 / 0.46 (true)
    EXPECT_LT(ratio.minCoeff(), 0.40) << ratio.transpose();  // "up to 2/3"
  }
}

TEST(Chapter3, LiteralReadingOfFcheckDiverges) {
  // Pinned default: F_check = 20*20/(s+20), DC gain 20. racsim finds divergence within 0.1 s.
  for (const char* name : {"ch3_two_norm_single_zero", "ch3_two_norm_single_true"}) {
    const auto r = run(name);
    EXPECT_EQ(r.status, sim::Status::diverged) << name;
    EXPECT_LT(r.diverged_time, 0.1) << name;
  }
}

TEST(Chapter3, BothSchemesNearZeroBeforeTwoSecondsWithExactEstimates) {
  // Thesis (Fig. 3.8): "the tracking errors between 0 and 2 seconds are almost zero".
  for (const char* name : {"ch3_slotine_single_true", "ch3_two_norm_single_true_unitgain"}) {
    const auto r = run(name, {"duration=1.995", "metrics.settle_time=0.1", "expect={}"});
    ASSERT_EQ(r.status, sim::Status::completed) << name;
    EXPECT_LT(r.metrics.max_abs_e.maxCoeff(), 1e-3) << name;
    // ... and the mass change at 2 s is what makes them grow (same run to 4 s).
    const auto after = run(name, {"duration=4", "metrics.settle_time=2", "expect={}"});
    EXPECT_GT(after.metrics.max_abs_e.maxCoeff(), 2 * r.metrics.max_abs_e.maxCoeff()) << name;
  }
}

TEST(Chapter3, DualTimingWithTheThesisGainsDivergesAndAStableGainExists) {
  for (const char* name : {"ch3_slotine_dual_zero", "ch3_slotine_dual_true", "ch3_two_norm_dual_zero",
                           "ch3_two_norm_dual_true"}) {
    const auto r = run(name);
    EXPECT_EQ(r.status, sim::Status::diverged) << name;
    EXPECT_LT(r.diverged_time, 0.5) << name;
  }
  // The critical adaptation gain lies between 5 and 10 (bisection: 7.1 from zero, 7.8 from true).
  for (const char* x0 : {"zero", "true"}) {
    const std::string base = std::string("ch3_slotine_dual_") + x0;
    EXPECT_EQ(run(base, {"controller.adaptation.P=5"}).status, sim::Status::completed) << x0;
    EXPECT_EQ(run(base, {"controller.adaptation.P=10"}).status, sim::Status::diverged) << x0;
    EXPECT_EQ(run(base + "_P5").status, sim::Status::completed) << x0;
  }
}

TEST(Chapter3, DualTimingClaimHoldsWithRhoAtTheFeedbackRateAndTheSearchedGain) {
  // Readings: ρ M̄ y with the 2 ms feedback, unit-gain F̌, P = 5 (the thesis's 40 diverges).
  for (const char* x0 : {"zero", "true"}) {
    SCOPED_TRACE(x0);
    const auto sl = run(std::string("ch3_slotine_dual_") + x0 + "_P5");
    const auto tn = run(std::string("ch3_two_norm_dual_") + x0 + "_P5_rhofb");
    ASSERT_EQ(tn.status, sim::Status::completed);
    const Vec2 ratio = tn.metrics.max_abs_e.cwiseQuotient(sl.metrics.max_abs_e);
    EXPECT_LT(ratio.maxCoeff(), 0.75) << ratio.transpose();  // measured 0.62 / 0.25 (zero), 0.43 / 0.32 (true)
    EXPECT_LT(ratio.minCoeff(), 0.40) << ratio.transpose();
    // Without the split (ρ M̄ y at 10 ms) the same gains diverge.
    EXPECT_EQ(run(std::string("ch3_two_norm_dual_") + x0 + "_P5_rhofb", {"controller.feedforward.rho_task=feedforward"})
                  .status,
              sim::Status::diverged);
  }
}

// ---- chapter 4 ---------------------------------------------------------------------

TEST(Chapter4, ThesisGainsDivergeUnderThePinnedSemantics) {
  const auto prev = run("ch4_previous");
  const auto pres = run("ch4_present");
  EXPECT_EQ(prev.status, sim::Status::diverged);  // the thesis: "instability occurs" (after a drift)
  EXPECT_LT(prev.diverged_time, 5);
  EXPECT_EQ(pres.status, sim::Status::diverged);  // the thesis: bounded. Not reproduced.
  EXPECT_LT(pres.diverged_time, 1);
}

TEST(Chapter4, IntegratorLawDriftsAndDivergesWhereSigmaModStaysBounded) {
  // At the searched gain P1 = 50 (same noise, same seed, 200 s).
  const auto integ = run("ch4_previous_P50");
  const auto sigma = run("ch4_present_P50");
  EXPECT_EQ(integ.status, sim::Status::diverged);
  EXPECT_GT(integ.diverged_time, 20);  // a slow drift first, not an immediate instability
  ASSERT_EQ(sigma.status, sim::Status::completed);
  EXPECT_LT(sigma.metrics.peak_xbar_norm, 2 * 18.7);
  EXPECT_LT(sigma.metrics.max_abs_e.maxCoeff(), 0.006);
}

TEST(Chapter4, ImprovedLawsStayBoundedWithNoise) {
  for (const char* name : {"ch4_improved_abs", "ch4_improved_pos"}) {
    const auto r = run(name);
    ASSERT_EQ(r.status, sim::Status::completed) << name;
    EXPECT_LT(r.metrics.peak_xbar_norm, 40) << name;
  }
}

TEST(Chapter4, ImprovedLawsLeaveLessResidualErrorThanSigmaModWithoutNoise) {
  const std::vector<std::string> quiet = {"noise.q=0", "noise.qd=0", "duration=60", "metrics.settle_time=40",
                                          "expect={}"};
  const auto sigma = run("ch4_present_P50", quiet);
  for (const char* name : {"ch4_improved_abs", "ch4_improved_pos"}) {
    const auto r = run(name, quiet);
    ASSERT_EQ(r.status, sim::Status::completed) << name;
    // Lower than sigma-mod on both joints (measured ~25 %), but not zero: the delay leaves a residual.
    EXPECT_LT(r.metrics.rms_e(0), 0.9 * sigma.metrics.rms_e(0)) << name;
    EXPECT_LT(r.metrics.rms_e(1), 0.9 * sigma.metrics.rms_e(1)) << name;
    EXPECT_GT(r.metrics.rms_e.minCoeff(), 1e-5) << name;
  }
}

// ---- chapter 5 ---------------------------------------------------------------------

/// RMS over both joints of u minus its centred moving average over `window` rows.
double spikiness(const testing::CaptureSink& s, int window) {
  const auto& u = s["input/u"];
  double sum = 0;
  long n = 0;
  for (std::size_t j = 0; j < 2; ++j)
    for (std::size_t k = window; k + window < u.size(); ++k) {
      double avg = 0;
      for (std::size_t i = k - window / 2; i < k - window / 2 + window; ++i) avg += u[i][j];
      avg /= window;
      sum += (u[k][j] - avg) * (u[k][j] - avg);
      ++n;
    }
  return std::sqrt(sum / n);
}

TEST(Chapter5, PresentSchemeHasMuchSmallerErrorsThanPd) {
  const auto pd = run("ch5_pd");
  const auto pr = run("ch5_present");
  const Vec2 ratio = pr.metrics.max_abs_e.cwiseQuotient(pd.metrics.max_abs_e);
  EXPECT_LT(ratio.maxCoeff(), 0.5) << ratio.transpose();  // measured 0.40, 0.30
}

TEST(Chapter5, WithNoisePdInputSpikesAndThePresentSchemeDoesNot) {
  testing::CaptureSink pd, pr;
  sim::simulate(load("ch5_pd_noise"), &pd);
  sim::simulate(load("ch5_present_noise"), &pr);
  const double s_pd = spikiness(pd, 25), s_pr = spikiness(pr, 25);  // 50 ms at 2 ms rows
  EXPECT_GT(s_pd, 4 * s_pr) << s_pd << " vs " << s_pr;           // measured 138 vs 18 N*m
  // Without noise PD has no such spikes: the noise excites them.
  testing::CaptureSink quiet;
  sim::simulate(load("ch5_pd"), &quiet);
  EXPECT_GT(s_pd, 4 * spikiness(quiet, 25));
}

}  // namespace
}  // namespace racsim
