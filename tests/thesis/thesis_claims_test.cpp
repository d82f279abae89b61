// The thesis's claims (SPEC 5), checked on the scenarios in scenarios/thesis/
// under the pinned semantics (SPEC 8). Where a claim holds, it is asserted with
// margin; where it does not, what racsim finds is asserted, next to the variant
// (another reading, or gains found by search) under which it does hold.
// docs/thesis.md gives the numbers.
#include <gtest/gtest.h>

#include <numeric>

#include "../support/capture_sink.h"
#include "racsim/io/scenario_yaml.h"
#include "racsim/sim/flex_report.h"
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

// ---- chapter 6 ---------------------------------------------------------------------

constexpr double kDeg = M_PI / 180;

// The design report's discrete-time verdict on joint 1's flexibility loop (link held).
control::FlexLoopReport flex_loop(const sim::Scenario& s) { return sim::flex_report(s).held[0]; }

TEST(Chapter6, ThesisGainsDivergeUnderThePinnedSemantics) {
  for (const char* name : {"ch6_case_a", "ch6_case_b"}) {
    const auto r = run(name);
    EXPECT_EQ(r.status, sim::Status::diverged) << name;  // the thesis: about 1 degree. Not reproduced.
    EXPECT_LT(r.diverged_time, 0.5) << name;
  }
  // Case A's compensator is unstable with its 1 ms delay; case B's is stable (link held), so
  // case B diverges through the link-side gains K1 = diag(720, 840).
  EXPECT_FALSE(flex_loop(load("ch6_case_a")).stable());
  EXPECT_TRUE(flex_loop(load("ch6_case_b")).stable());
}

TEST(Chapter6, SearchedGainsTrackBothStiffnessesToAboutADegreeWithinSaturation) {
  for (const char* name : {"ch6_case_a_tuned", "ch6_case_b_tuned"}) {
    testing::CaptureSink log;
    const auto s = load(name);
    sim::simulate(s, &log);
    const auto& r = log.result;
    ASSERT_EQ(r.status, sim::Status::completed) << name;
    EXPECT_LT(r.metrics.max_abs_e.maxCoeff(), 1.2 * kDeg) << name;  // measured 1.00, 0.62 deg
    // The input respects the limit by saturation, and the limit is rarely active: at the start,
    // while the estimates are at 1/4-1/2 of the true values, and just after the payload changes.
    const auto& sat = log["input/saturated"];
    const auto& t = log["time"];
    std::size_t clipped = 0, clipped_late = 0;
    for (std::size_t k = 0; k < sat.size(); ++k) {
      if (sat[k][0] + sat[k][1] == 0) continue;
      ++clipped;
      const double tk = t[k][0];
      const bool near_event = (tk >= 2 && tk < 2.05) || (tk >= 5 && tk < 5.05);
      if (tk > 0.2 && !near_event) ++clipped_late;
    }
    EXPECT_LT(static_cast<double>(clipped) / sat.size(), 0.01) << name;  // measured 0.45 %, 0.47 %
    EXPECT_EQ(clipped_late, 0u) << name;
    for (const auto& u : log["input/u"])
      for (int j = 0; j < 2; ++j) EXPECT_LE(std::abs(u[j]), s.saturation.values[0]);
  }
}

TEST(Chapter6, LongCaseBRunHasNoParameterDrift) {
  testing::CaptureSink log;
  sim::simulate(load("ch6_case_b_long"), &log);
  ASSERT_EQ(log.result.status, sim::Status::completed);
  const auto& t = log["time"];
  const auto& x = log["controller/feedforward/x_bar"];
  auto norm_at = [&](double when) {
    std::size_t k = 0;
    while (k + 1 < t.size() && t[k][0] < when) ++k;
    double n2 = 0;
    for (double v : x[k]) n2 += v * v;
    return std::sqrt(n2);
  };
  // Bounded, and settled: |x_bar| changes by less than 2 % over the second 100 s.
  EXPECT_LT(log.result.metrics.peak_xbar_norm, 20);
  EXPECT_LT(std::abs(norm_at(200) - norm_at(100)), 0.02 * norm_at(100));
  // The error shrinks rather than grows: the last 100 s below a third of the first 10 s.
  const auto& e = log["error/e"];
  double first = 0, last = 0;
  for (std::size_t k = 0; k < t.size(); ++k) {
    const double m = std::max(std::abs(e[k][0]), std::abs(e[k][1]));
    if (t[k][0] <= 10) first = std::max(first, m);
    if (t[k][0] >= 100) last = std::max(last, m);
  }
  EXPECT_LT(last, first / 3) << last << " vs " << first;  // measured 0.23 vs 1.00 deg
}

TEST(Chapter6, DesignReportVerdictAgreesWithTheFullPlant) {
  // The searched link side, with compensators on both sides of the report's boundary. Without
  // saturation an unstable verdict diverges and a stable one completes; with the 700 N*m limit an
  // unstable loop either diverges or rings at the limits (the thesis's case A compensator does:
  // bang-bang at +-700 N*m most of the time while the link still tracks).
  struct Case {
    const char* flex;
    bool stable;
  };
  for (const Case& c : {Case{"{Kcv: 220, Kcp: 9000, P6: 300, Knc: 100}", true},
                        Case{"{Kcv: 250, Kcp: 9000, P6: 300, Knc: 100}", true},
                        Case{"{Kcv: 450, Kcp: 9000, P6: 300, Knc: 100}", false},
                        Case{"{Kcv: 500, Kcp: 15000, P6: 300, Knc: 100}", false},  // the thesis's case A
                        Case{"{Kcv: 400, Kcp: 12000, P6: 1000, Knc: 100}", false}}) {
    const std::string flex = std::string("controller.flexibility=") + c.flex;
    const auto s = load("ch6_case_a_tuned", {flex, "expect={}"});
    EXPECT_EQ(flex_loop(s).stable(), c.stable) << c.flex;
    const auto free = sim::simulate(load("ch6_case_a_tuned", {flex, "expect={}", "saturation=.inf"}), nullptr);
    EXPECT_EQ(free.status, c.stable ? sim::Status::completed : sim::Status::diverged) << c.flex;
    testing::CaptureSink log;
    sim::simulate(s, &log);
    std::size_t clipped = 0;
    for (const auto& row : log["input/saturated"]) clipped += row[0] + row[1] > 0;
    const double fraction = static_cast<double>(clipped) / log.rows();
    if (c.stable) {
      EXPECT_EQ(log.result.status, sim::Status::completed) << c.flex;
      EXPECT_LT(fraction, 0.01) << c.flex;
    } else {
      EXPECT_TRUE(log.result.status == sim::Status::diverged || fraction > 0.5) << c.flex << ": " << fraction;
    }
  }
}

}  // namespace
}  // namespace racsim
