// Seed ensembles in sweeps and bounds: members are the runs of their seeds, bit for bit;
// shards merge to the unsharded table; an interrupted ensemble resumes; the probability
// bound finds the crossing of a divergence probability known in closed form.
#include <gtest/gtest.h>
#include <unistd.h>

#include <cstring>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "racsim/core/strings.h"
#include "racsim/io/scenario_yaml.h"
#include "racsim/sim/simulation.h"
#include "racsim/sweep/bound.h"
#include "racsim/sweep/sweep.h"

namespace racsim::sweep {
namespace {

namespace fs = std::filesystem;

// Chapter 5's present scheme with the thesis's sensor noise, 1 s: every seed differs.
SweepSpec noisy(std::vector<Axis> axes, std::size_t seeds) {
  SweepSpec s;
  s.source = RACSIM_SOURCE_DIR "/scenarios/thesis/ch5_present_noise.yaml";
  std::ifstream in(s.source);
  std::stringstream text;
  text << in.rdbuf();
  s.scenario_text = text.str();
  s.sets = {"duration=1", "expect={}"};
  s.grid = Grid(std::move(axes));
  s.seeds = seeds;
  s.base_seed = 7;
  return s;
}

std::string temp(const std::string& name) {
  return (fs::temp_directory_path() / ("racsim_ens_" + std::to_string(::getpid()) + "_" + name)).string();
}

bool same_bits(const sim::Metrics& a, const sim::Metrics& b) {
  bool same = a.dof == b.dof;
  std::vector<double> va, vb;
  sim::for_each_metric(a, [&](const char*, int w, bool, const char*, const double* v) { va.insert(va.end(), v, v + w); });
  sim::for_each_metric(b, [&](const char*, int w, bool, const char*, const double* v) { vb.insert(vb.end(), v, v + w); });
  return same && va.size() == vb.size() && std::memcmp(va.data(), vb.data(), va.size() * sizeof(double)) == 0;
}

TEST(Ensemble, MemberKIsTheRunOfItsSeedAloneAtEveryPoint) {
  const SweepSpec spec = noisy({parse_axis("controller.lambda=15,20", false)}, 4);
  ASSERT_EQ(run_count(spec), 8u);
  for (std::size_t i : {1u, 6u}) {
    const std::size_t k = i % 4;
    EXPECT_EQ(point_of(spec, i), i / 4);
    const RunOutcome o = run_point(spec, i);
    EXPECT_EQ(o.seed, derived_seed(7, k));  // the same member seeds at every point
    // The scenario loaded by hand with that seed, as `racsim run --seed S` loads it.
    io::LoadOptions lo;
    lo.sets = spec.sets;
    lo.sets.push_back(i < 4 ? "controller.lambda=15" : "controller.lambda=20");
    lo.seed = o.seed;
    const sim::RunResult alone = sim::simulate(io::load_scenario_text(spec.scenario_text, spec.source, lo), nullptr);
    EXPECT_EQ(alone.seed, o.seed);
    EXPECT_TRUE(same_bits(alone.metrics, o.metrics)) << i;
  }
  // Members differ (the noise does), and member seeds are distinct.
  EXPECT_FALSE(same_bits(run_point(spec, 0).metrics, run_point(spec, 1).metrics));
}

TEST(Ensemble, ShardsMergeToTheUnshardedTableAndPoints) {
  const SweepSpec spec = noisy({parse_axis("controller.lambda=15,20", false)}, 3);
  ExecuteOptions o;
  o.pool.jobs = 2;
  o.out = temp("whole.h5");
  const SweepTable whole = execute(spec, o);
  std::vector<SweepTable> shards;
  for (int s = 1; s <= 3; ++s) {  // 3 shards of 6 runs: every shard has members of both points
    ExecuteOptions so = o;
    so.out = temp("shard" + std::to_string(s) + ".h5");
    so.shard_i = s;
    so.shard_n = 3;
    const SweepTable t = execute(spec, so);
    write_table_h5(so.out, t);
    shards.push_back(read_table_h5(so.out));
    EXPECT_EQ(shards.back().seeds, 3u);
    std::remove(so.out.c_str());
    std::remove(journal_path(so.out).c_str());
  }
  std::vector<std::size_t> missing;
  const SweepTable merged = merge_tables(shards, &missing);
  EXPECT_TRUE(missing.empty());
  ASSERT_EQ(merged.rows.size(), whole.rows.size());
  for (std::size_t i = 0; i < whole.rows.size(); ++i) {
    SweepRow a = whole.rows[i], b = merged.rows[i];
    a.outcome.wall_time = b.outcome.wall_time = 0;
    EXPECT_EQ(csv_line(a, 2), csv_line(b, 2));
  }
  write_table_h5(o.out, merged);
  const SweepTable back = read_table_h5(o.out);
  const auto p1 = point_stats(whole), p2 = point_stats(back);
  ASSERT_EQ(p1.size(), 2u);
  ASSERT_EQ(p2.size(), 2u);
  for (std::size_t p = 0; p < 2; ++p) {
    EXPECT_EQ(p1[p].completed + p1[p].diverged, 3u);
    EXPECT_EQ(p1[p].diverged, p2[p].diverged);
    for (std::size_t q = 0; q < sim::kQuantileLevels.size(); ++q) EXPECT_TRUE(same_bits(p1[p].quantile[q], p2[p].quantile[q]));
  }
  std::remove(o.out.c_str());
  std::remove(journal_path(o.out).c_str());
}

TEST(Ensemble, AnInterruptedEnsembleResumesToTheSameTable) {
  const SweepSpec spec = noisy({}, 5);
  ExecuteOptions o;
  o.pool.jobs = 2;
  o.out = temp("resume.h5");
  const SweepTable whole = execute(spec, o);
  // Members 1 and 3 crash; the resume reruns only those.
  o.job = [&spec](std::size_t i) -> RunOutcome {
    if (i == 1 || i == 3) std::abort();
    return run_point(spec, i);
  };
  const SweepTable partial = execute(spec, o);
  EXPECT_EQ(partial.rows[1].outcome.status, RunStatus::failed);
  o.job = nullptr;
  std::vector<std::size_t> done;
  o.pool.on_done = [&done](std::size_t i, const RunOutcome&) { done.push_back(i); };
  o.resume = true;
  const SweepTable resumed = execute(spec, o);
  std::sort(done.begin(), done.end());
  EXPECT_EQ(done, (std::vector<std::size_t>{1, 3}));
  ASSERT_EQ(resumed.rows.size(), 5u);
  for (std::size_t i = 0; i < 5; ++i) EXPECT_TRUE(same_bits(resumed.rows[i].outcome.metrics, whole.rows[i].outcome.metrics));
  std::remove(journal_path(o.out).c_str());
}

TEST(Bound, ProbabilityCrossingOfAThresholdKnownFromTheEnsemble) {
  // A run diverges when some |e_i| exceeds limits.e_max. With the limit out of reach,
  // member k's largest |e| over the run is M_k; with the limit at x it diverges exactly when
  // M_k > x (the run up to then is the same run). So P(diverged | x) over the N members is
  // #{M_k > x} / N, a known falling staircase, and its crossing of p is known.
  constexpr std::size_t N = 16;
  SweepSpec free = noisy({}, N);
  free.sets.push_back("limits.e_max=.inf");
  ExecuteOptions o;
  o.pool.jobs = 2;
  o.out = temp("free.h5");
  const SweepTable t = execute(free, o);
  std::remove(journal_path(o.out).c_str());
  std::vector<double> m;
  for (const auto& r : t.rows) {
    ASSERT_EQ(r.outcome.status, RunStatus::completed);
    m.push_back(r.outcome.metrics.max_abs_e.maxCoeff());
  }
  std::sort(m.begin(), m.end());
  const double p = 0.3;
  auto fraction_above = [&](double x) {
    return static_cast<double>(std::count_if(m.begin(), m.end(), [&](double v) { return v > x; })) / N;
  };
  BoundSpec b;
  b.sweep = noisy({}, N);
  b.params = {"limits.e_max"};
  b.lo = m.front() * 0.5;
  b.hi = m.back() * 2;
  b.log = true;
  b.rtol = 1e-4;
  b.probability = p;
  PoolOptions pool;
  pool.jobs = 2;
  const auto rows = find_bounds(b, pool);
  ASSERT_EQ(rows.size(), 1u);
  const BoundRow& r = rows[0];
  EXPECT_FALSE(r.rising);  // unbounded (all diverge) at the low limit
  EXPECT_EQ(r.failed, 0);
  // The estimate's bracket: above p on the unbounded side, at most p on the other, and the
  // known staircase agrees at both ends.
  EXPECT_GT(fraction_above(r.unbounded), p);
  EXPECT_LE(fraction_above(r.bounded), p);
  // The staircase steps at an order statistic inside the bracket.
  EXPECT_TRUE(std::any_of(m.begin(), m.end(), [&](double v) { return v >= r.unbounded && v < r.bounded; }))
      << r.unbounded << " " << r.bounded;
  // The interval's ends: where the Wilson upper end of #{M_k > x} drops to p, and where its
  // lower end does, each checked against the staircase on either side of it.
  auto upper = [&](double x) { return sim::wilson_interval(static_cast<std::size_t>(fraction_above(x) * N + 0.5), N).hi; };
  auto lower = [&](double x) { return sim::wilson_interval(static_cast<std::size_t>(fraction_above(x) * N + 0.5), N).lo; };
  ASSERT_FALSE(std::isnan(r.critical_lo));
  ASSERT_FALSE(std::isnan(r.critical_hi));
  EXPECT_LT(r.critical_lo, r.critical);
  EXPECT_GT(r.critical_hi, r.critical);
  EXPECT_GT(lower(r.critical_lo * (1 - 2e-4)), p);  // below it P > p is established
  EXPECT_LE(lower(r.critical_lo * (1 + 2e-4)), p);
  EXPECT_GT(upper(r.critical_hi * (1 - 2e-4)), p);  // above it P < p is
  EXPECT_LE(upper(r.critical_hi * (1 + 2e-4)), p);
  std::remove(o.out.c_str());
}

}  // namespace
}  // namespace racsim::sweep
