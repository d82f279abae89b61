// Seed-ensemble statistics: the Wilson score interval against published values and its
// identities, type-7 quantiles against their definition, and expect.ensemble's checks.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <random>

#include "racsim/sim/ensemble.h"
#include "racsim/sim/metrics.h"

namespace racsim::sim {
namespace {

TEST(Wilson, MatchesNewcombesTable) {
  // Newcombe (1998), Statistics in Medicine 17:857, Table I, method 3 (score, no continuity
  // correction), to the four decimals printed there.
  struct Case {
    std::size_t k, n;
    double lo, hi;
  };
  for (const Case& c : {Case{81, 263, 0.2553, 0.3662}, Case{15, 148, 0.0624, 0.1605}, Case{0, 20, 0.0, 0.1611},
                        Case{1, 29, 0.0061, 0.1718}}) {
    const Interval w = wilson_interval(c.k, c.n);
    EXPECT_NEAR(w.lo, c.lo, 5e-5) << c.k << "/" << c.n;
    EXPECT_NEAR(w.hi, c.hi, 5e-5) << c.k << "/" << c.n;
  }
}

TEST(Wilson, EdgeCasesAndIdentities) {
  const double z2 = kZ95 * kZ95;
  for (std::size_t n : {1u, 10u, 100u, 1000u}) {
    // 0 of n: [0, z²/(n + z²)]; n of n: its mirror.
    const Interval none = wilson_interval(0, n), all = wilson_interval(n, n);
    EXPECT_EQ(none.lo, 0.0);
    EXPECT_NEAR(none.hi, z2 / (static_cast<double>(n) + z2), 1e-15);
    EXPECT_EQ(all.hi, 1.0);
    EXPECT_NEAR(all.lo, static_cast<double>(n) / (static_cast<double>(n) + z2), 1e-15);
    for (std::size_t k = 0; k <= n; k += std::max<std::size_t>(1, n / 7)) {
      const Interval w = wilson_interval(k, n), m = wilson_interval(n - k, n);
      const double p = static_cast<double>(k) / static_cast<double>(n);
      EXPECT_LE(w.lo, p);  // the estimate is inside
      EXPECT_GE(w.hi, p);
      EXPECT_NEAR(w.lo, 1 - m.hi, 1e-14);  // k successes mirror n − k
      EXPECT_NEAR(w.hi, 1 - m.lo, 1e-14);
      // The ends solve |p̂ − p| = z sqrt(p (1 − p) / n), the score test's boundary.
      for (double e : {w.lo, w.hi}) {
        if (e == 0.0 || e == 1.0) continue;
        EXPECT_NEAR(std::abs(p - e), kZ95 * std::sqrt(e * (1 - e) / static_cast<double>(n)), 1e-12);
      }
    }
  }
  const Interval empty = wilson_interval(0, 0);
  EXPECT_EQ(empty.lo, 0.0);
  EXPECT_EQ(empty.hi, 1.0);
}

TEST(Quantile, Type7Definition) {
  const std::vector<double> x = {1, 2, 4, 8, 16};
  EXPECT_EQ(quantile_sorted(x, 0), 1);
  EXPECT_EQ(quantile_sorted(x, 1), 16);
  EXPECT_EQ(quantile_sorted(x, 0.5), 4);
  EXPECT_DOUBLE_EQ(quantile_sorted(x, 0.05), 1.2);   // h = 0.2
  EXPECT_DOUBLE_EQ(quantile_sorted(x, 0.95), 14.4);  // h = 3.8: 8 + 0.8 · 8
  EXPECT_EQ(quantile_sorted({7}, 0.05), 7);
  EXPECT_TRUE(std::isnan(quantile_sorted({}, 0.5)));
  // Against the definition on random data: the fraction of values strictly below q(p) is
  // at most p, and of those at most q(p) at least p (any quantile's defining property).
  std::mt19937_64 g(3);
  std::vector<double> v(101);
  for (auto& e : v) e = std::uniform_real_distribution<double>(-5, 5)(g);
  std::sort(v.begin(), v.end());
  for (double p : kQuantileLevels) {
    const double q = quantile_sorted(v, p);
    const double below = static_cast<double>(std::count_if(v.begin(), v.end(), [&](double e) { return e < q; }));
    const double upto = static_cast<double>(std::count_if(v.begin(), v.end(), [&](double e) { return e <= q; }));
    EXPECT_LE(below / 101, p + 1e-12);
    EXPECT_GE(upto / 101, p - 1e-12);
    EXPECT_EQ(q, v[static_cast<std::size_t>(100 * p)]);  // n − 1 = 100: every level lands on a value
  }
}

Member member(Member::Kind k, double u1, double td = 0) {
  Member m;
  m.kind = k;
  m.metrics = Metrics(2);
  m.metrics.max_abs_u << u1, 2 * u1;
  m.metrics.drift = u1 / 100;
  m.diverged_time = td;
  return m;
}

TEST(Ensemble, CountsQuantilesOverCompletedAndDivergenceTimesOverAll) {
  std::vector<Member> ms;
  for (int i = 1; i <= 21; ++i) ms.push_back(member(Member::completed, 10.0 * i));  // 10..210
  ms.push_back(member(Member::diverged, 1e9, 4.5));
  ms.push_back(member(Member::diverged, 1e9, 4.1));
  ms.push_back(member(Member::failed, 1e9));
  const EnsembleStats s = ensemble_stats(ms, 2);
  EXPECT_EQ(s.completed, 21u);
  EXPECT_EQ(s.diverged, 2u);
  EXPECT_EQ(s.failed, 1u);
  EXPECT_DOUBLE_EQ(s.p_diverged, 2.0 / 23);
  EXPECT_EQ(s.p_interval.lo, wilson_interval(2, 23).lo);
  // The diverged members' 1e9 never enters: 21 completed, h = 20 p.
  EXPECT_EQ(s.quantile[0].max_abs_u[0], 10);
  EXPECT_EQ(s.quantile[1].max_abs_u[0], 20);  // h = 1
  EXPECT_EQ(s.quantile[2].max_abs_u[1], 220);
  EXPECT_EQ(s.quantile[4].max_abs_u[1], 420);
  EXPECT_DOUBLE_EQ(s.quantile[3].drift, 2.0);  // h = 19: 200 / 100
  EXPECT_EQ(s.diverged_time[0], 4.1);
  EXPECT_EQ(s.diverged_time[4], HUGE_VAL);
  // No completed member: the quantiles are NaN.
  const EnsembleStats none = ensemble_stats({member(Member::diverged, 1, 2)}, 2);
  EXPECT_TRUE(std::isnan(none.quantile[2].max_abs_e[0]));
  EXPECT_EQ(none.p_diverged, 1.0);
}

TEST(Ensemble, ExpectationsOnTheIntervalAndTheQuantiles) {
  std::vector<Member> ms;
  for (int i = 0; i < 79; ++i) ms.push_back(member(Member::completed, 600 + i * 0.5));
  for (int i = 0; i < 21; ++i) ms.push_back(member(Member::diverged, 1e9, 4.2));
  const EnsembleStats s = ensemble_stats(ms, 2);  // 21/100: Wilson [0.142, 0.299]
  EnsembleExpect x;
  x.seeds = 100;
  x.p_diverged = Bound{Diag(0.35), Diag(0.1)};
  x.max_abs_u = QuantileBounds{};
  x.max_abs_u->q95 = Bound{Diag(std::vector<double>{700, 1300}), std::nullopt};
  EXPECT_TRUE(check_ensemble(x, s).empty());
  // The estimate 0.21 is below 0.25, but the interval is not: the statement fails.
  x.p_diverged = Bound{Diag(0.25), std::nullopt};
  auto f = check_ensemble(x, s);
  ASSERT_EQ(f.size(), 1u);
  EXPECT_NE(f[0].find("expect.ensemble.p_diverged.below"), std::string::npos) << f[0];
  EXPECT_NE(f[0].find("21 of 100"), std::string::npos) << f[0];
  x.p_diverged.reset();
  x.max_abs_u->q95 = Bound{Diag(600), std::nullopt};  // joint 1 at 637, joint 2 at 1274
  f = check_ensemble(x, s);
  ASSERT_EQ(f.size(), 2u);
  EXPECT_NE(f[0].find("expect.ensemble.max_abs_u.q95.below: joint 1"), std::string::npos) << f[0];
  x.max_abs_u.reset();
  x.seeds = 200;
  f = check_ensemble(x, s);
  ASSERT_EQ(f.size(), 1u);
  EXPECT_NE(f[0].find("at least 200"), std::string::npos) << f[0];
  // Divergence time: 21 members at 4.2 s, 79 never (+inf): q05 is 4.2 s, the median +inf.
  x.seeds.reset();
  x.diverged_time = QuantileBounds{};
  x.diverged_time->q05 = Bound{std::nullopt, Diag(4)};
  EXPECT_TRUE(check_ensemble(x, s).empty());
  x.diverged_time->q50 = Bound{Diag(100), std::nullopt};
  EXPECT_EQ(check_ensemble(x, s).size(), 1u);  // the median member never diverges
}

}  // namespace
}  // namespace racsim::sim

// The quadratic index's two integrals share one window, t >= settle_time: a constant error and
// input at unit instants (the input held between them) integrate to their squares times the
// window's length (e² from the first instant after settle_time, u² from settle_time itself).
TEST(MetricsWindow, BothIntegralsStartAtTheSettleTime) {
  racsim::sim::MetricsAccumulator<Eigen::Vector2d> acc(2, 2.5, 0.0);
  for (int k = 0; k <= 10; ++k) acc.add(k, Eigen::Vector2d(1.0, -3.0), Eigen::Vector2d(2.0, 0.5), 0.0, false);
  const racsim::sim::Metrics m = acc.result();
  EXPECT_DOUBLE_EQ(m.int_e2(0), 1.0 * (10 - 3));
  EXPECT_DOUBLE_EQ(m.int_e2(1), 9.0 * (10 - 3));
  EXPECT_DOUBLE_EQ(m.int_u2(0), 4.0 * (10 - 2.5));
  EXPECT_DOUBLE_EQ(m.int_u2(1), 0.25 * (10 - 2.5));
  EXPECT_DOUBLE_EQ(m.rms_u(0), 2.0);  // RMS u stays over the whole run
}

// The input's high-frequency power is the power of its first difference: an input alternating
// ±a at the control instants (the Nyquist chatter of a burst) gives (2a)² per update, a ramp
// c t gives (c Δ)² per update (vanishing with the period); instants between the updates, at
// which the held input does not change, add nothing.
TEST(MetricsHighFrequencyPower, IsThePowerOfTheInputsFirstDifference) {
  using V = Eigen::Vector2d;
  auto power = [](int substeps) {
    racsim::sim::MetricsAccumulator<V> acc(2, 0.0, 0.0);
    const double period = 0.01;
    for (int k = 0; k <= 100; ++k)
      for (int s = 0; s < (k < 100 ? substeps : 1); ++s) {
        const double t = k * period + s * period / substeps;
        acc.add(t, V::Zero(), V(k % 2 ? 3.0 : -3.0, 50.0 * k * period), 0.0, false);
      }
    return acc.result().hf_u;
  };
  const V one = power(1), four = power(4);
  EXPECT_NEAR(one(0), 100 * 36.0 / 1.0, 1e-9);         // 100 jumps of 6 over 1 s
  EXPECT_NEAR(one(1), 100 * 0.25 / 1.0, 1e-9);         // 100 increments of 0.5 over 1 s
  EXPECT_NEAR(four(0), one(0), 1e-9);
  EXPECT_NEAR(four(1), one(1), 1e-9);
}
