// Sweeps: grid expansion, a 3x3 grid of real runs, isolation of crashing and
// hanging runs with resume, sharding and merging, bisection against a fine grid.
#include <gtest/gtest.h>
#include <sys/resource.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <csignal>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <thread>

#include "racsim/core/error.h"
#include "racsim/core/strings.h"
#include "racsim/io/hdf5_reader.h"
#include "racsim/sim/metrics.h"
#include "racsim/sweep/bound.h"
#include "racsim/sweep/kept_rows.h"
#include "racsim/sweep/sweep.h"

namespace racsim::sweep {
namespace {

namespace fs = std::filesystem;

std::string read_file(const std::string& p) {
  std::ifstream in(p);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

// Chapter 3 dual timing at 2 s: stable below P ~ 7, unstable above.
SweepSpec dual_timing(std::vector<Axis> axes) {
  SweepSpec s;
  s.source = RACSIM_SOURCE_DIR "/scenarios/thesis/ch3_slotine_dual_zero_P5.yaml";
  s.scenario_text = read_file(s.source);
  s.sets = {"duration=2", "expect={}"};
  s.grid = Grid(std::move(axes));
  return s;
}

struct TempDir {
  fs::path p = fs::temp_directory_path() /
               ("racsim_sweep_" + std::to_string(::getpid()) + "_" +
                ::testing::UnitTest::GetInstance()->current_test_info()->name());
  TempDir() { fs::create_directories(p); }
  ~TempDir() { fs::remove_all(p); }
  std::string operator/(const std::string& f) const { return (p / f).string(); }
};

// Whether the rows of the summary `path` are in index order (as racsim writes them).
bool in_index_order(const std::string& path) {
  SummaryReader r(path);
  RowColumns c;
  while (r.next(&c, 1000)) {
  }
  return r.in_order();
}

// A stand-in for run i of `spec`, a function of its index, so that a large sweep stays cheap:
// diverged when i % 13 == 0, else failed when failed_every > 0 and i % failed_every == failed_at.
RunOutcome stand_in_run(const SweepSpec& spec, std::size_t i, std::size_t failed_every = 0, std::size_t failed_at = 0) {
  RunOutcome r;
  r.status = i % 13 == 0                                   ? RunStatus::diverged
             : failed_every && i % failed_every == failed_at ? RunStatus::failed
                                                             : RunStatus::completed;
  r.diverged_time = r.status == RunStatus::diverged ? 0.001 * static_cast<double>(i) : 0;
  r.reason = r.status == RunStatus::diverged ? "|x| > 1e6, a \"quoted\", reason" : r.status == RunStatus::failed ? "error: x" : "";
  r.metrics = sim::Metrics(2);
  r.metrics.max_abs_e << 1e-3 * std::sqrt(static_cast<double>(i)), 1.0 / (1.0 + static_cast<double>(i));
  r.metrics.drift = std::exp(-static_cast<double>(i) / 1000.0);
  r.seed = seed_of(spec, i);
  r.wall_time = 1e-6 * static_cast<double>(i % 7);
  return r;
}

TEST(Grid, ExpandsListsRangesAndKeepsYamlValuesWhole) {
  EXPECT_EQ(expand_values("1,2.5,x", "t"), (std::vector<std::string>{"1", "2.5", "x"}));
  EXPECT_EQ(expand_values("lin(0,1,5)", "t"), (std::vector<std::string>{"0", "0.25", "0.5", "0.75", "1"}));
  EXPECT_EQ(expand_values("log(1,1000,4)", "t"), (std::vector<std::string>{"1", "10", "100", "1000"}));
  EXPECT_EQ(expand_values("[400, 150],[600, 225]", "t"), (std::vector<std::string>{"[400, 150]", "[600, 225]"}));
  EXPECT_THROW(expand_values("lin(0,1)", "t"), InputError);
  EXPECT_THROW(expand_values("log(0,1,3)", "t"), InputError);
  EXPECT_THROW(parse_axis("noequals", false), InputError);
}

TEST(Grid, ProductOrderZipAndShards) {
  const Grid g({parse_axis("a=1,2,3", false), parse_axis("b=x,y", false), parse_axis("c=10,20", true),
                parse_axis("d=p,q", true)});
  ASSERT_EQ(g.size(), 12u);  // 3 x 2 x (zip of 2)
  EXPECT_EQ(g.assignments(0), (std::vector<std::string>{"a=1", "b=x", "c=10", "d=p"}));
  EXPECT_EQ(g.assignments(1), (std::vector<std::string>{"a=1", "b=x", "c=20", "d=q"}));  // zip: paired
  EXPECT_EQ(g.assignments(2), (std::vector<std::string>{"a=1", "b=y", "c=10", "d=p"}));
  EXPECT_EQ(g.assignments(11), (std::vector<std::string>{"a=3", "b=y", "c=20", "d=q"}));
  EXPECT_THROW(Grid({parse_axis("c=1,2", true), parse_axis("d=1,2,3", true)}), InputError);
  EXPECT_EQ(shard_indices(10, 2, 3).to_vector(), (std::vector<std::size_t>{1, 4, 7}));
  EXPECT_EQ(shard_indices(10, 1, 3).to_vector(), (std::vector<std::size_t>{0, 3, 6, 9}));
  EXPECT_EQ(shard_indices(9, 3, 3).to_vector(), (std::vector<std::size_t>{2, 5, 8}));
  EXPECT_TRUE(shard_indices(2, 3, 3).empty());  // more shards than runs
  EXPECT_EQ(shard_indices(1000000, 7, 1000).size(), 1000u);
  EXPECT_EQ(shard_indices(1000000, 7, 1000)[999], 999006u);
  EXPECT_EQ(RunList({5, 3}).to_vector(), (std::vector<std::size_t>{5, 3}));
  std::vector<std::size_t> walked;
  for (const std::size_t i : shard_indices(10, 2, 3)) walked.push_back(i);
  EXPECT_EQ(walked, (std::vector<std::size_t>{1, 4, 7}));
  EXPECT_EQ(parse_shard("2/8"), std::make_pair(2, 8));
  EXPECT_THROW(parse_shard("9/8"), InputError);
  EXPECT_NE(derived_seed(1, 0), derived_seed(1, 1));
  EXPECT_EQ(derived_seed(1, 5), derived_seed(1, 5));
}

TEST(Sweep, ThreeByThreeGridGivesNineRowsWithTheRightValuesAndStatuses) {
  TempDir tmp;
  const SweepSpec spec = dual_timing({parse_axis("controller.adaptation.P=2,5,20", false),
                                      parse_axis("controller.lambda=15,20,25", false)});
  ExecuteOptions o;
  o.out = tmp / "s.h5";
  o.pool.jobs = 2;
  const SweepTable t = execute(spec, o);
  ASSERT_EQ(t.rows.size(), 9u);
  for (std::size_t i = 0; i < 9; ++i) {
    const auto& r = t.rows[i];
    EXPECT_EQ(r.index, i);
    EXPECT_EQ(r.values[0], (std::vector<std::string>{"2", "5", "20"})[i / 3]);
    EXPECT_EQ(r.values[1], (std::vector<std::string>{"15", "20", "25"})[i % 3]);
    // P = 2 is stable, P = 20 (above the critical ~7) diverges.
    if (i / 3 == 0) {
      EXPECT_EQ(r.outcome.status, RunStatus::completed) << i;
    }
    if (i / 3 == 2) {
      EXPECT_EQ(r.outcome.status, RunStatus::diverged) << i;
    }
    EXPECT_EQ(r.outcome.seed, derived_seed(spec.base_seed, i));
  }
  // The summary files read back to the same rows.
  write_table_h5(o.out, t);
  const SweepTable back = read_table_h5(o.out);
  ASSERT_EQ(back.rows.size(), 9u);
  for (std::size_t i = 0; i < 9; ++i) EXPECT_EQ(csv_line(back.rows[i], 2), csv_line(t.rows[i], 2));
  EXPECT_EQ(back.id, sweep_id(spec));
}

// The 1-DOF slider pressed on its wall (scenarios/contact/slider_force_loop.yaml) over the grid.
SweepSpec slider(double duration, std::vector<Axis> axes) {
  SweepSpec s;
  s.source = RACSIM_SOURCE_DIR "/scenarios/contact/slider_force_loop.yaml";
  s.scenario_text = read_file(s.source);
  s.sets = {"duration=" + format_number(duration), "expect={}"};
  s.grid = Grid(std::move(axes));
  return s;
}

// A sweep of a plant with an environment has the contact metrics as columns (docs/output.md):
// each row's are its run's, in the summary read back, in the CSV, and through a resume from the
// journal; a sweep without an environment keeps its columns as they were.
TEST(Sweep, AContactSweepHasTheContactMetricsAsColumns) {
  TempDir tmp;
  const SweepSpec spec = slider(1, {parse_axis("controller.force.Ki=2,6,30", false)});  // 30: past Ki* = 12.5
  ExecuteOptions o;
  o.out = tmp / "c.h5";
  o.pool.jobs = 2;
  const SweepTable t = execute(spec, o);
  ASSERT_TRUE(t.contact);
  ASSERT_EQ(t.rows.size(), 3u);
  for (std::size_t i = 0; i < 3; ++i) {
    const RunOutcome direct = run_scenario(scenario_of(spec, i));
    const auto& m = t.rows[i].outcome.metrics;
    ASSERT_TRUE(m.contact) << i;
    EXPECT_EQ(m.impact_peak, direct.metrics.impact_peak) << i;
    EXPECT_EQ(m.contact_losses, direct.metrics.contact_losses) << i;
    EXPECT_EQ(std::isnan(m.force_error_rms) ? -1.0 : m.force_error_rms,
              std::isnan(direct.metrics.force_error_rms) ? -1.0 : direct.metrics.force_error_rms) << i;
  }
  EXPECT_EQ(t.rows[2].outcome.status, RunStatus::diverged);
  write_table_h5(tmp / "back.h5", t);
  write_table_csv(tmp / "c.csv", t);
  const SweepTable back = read_table_h5(tmp / "back.h5");
  ASSERT_TRUE(back.contact);
  for (std::size_t i = 0; i < 3; ++i) EXPECT_EQ(csv_line(back.rows[i], back.shape()), csv_line(t.rows[i], t.shape()));
  const std::string csv = read_file(tmp / "c.csv");
  for (const char* c : sim::kContactMetrics) EXPECT_NE(csv.find(c), std::string::npos) << c;
  // Resumed from a journal of row 0: the same rows, the contact columns read back from it.
  {
    std::ofstream j(journal_path(o.out));
    j << csv_header(t.paths, t.shape()) << "\n" << csv_line(t.rows[0], t.shape()) << "\n";
  }
  std::vector<std::size_t> rerun;
  o.resume = true;
  o.pool.on_done = [&](std::size_t i, const RunOutcome&) { rerun.push_back(i); };
  const SweepTable again = execute(spec, o);
  std::sort(rerun.begin(), rerun.end());
  EXPECT_EQ(rerun, (std::vector<std::size_t>{1, 2}));
  // (Rows 1 and 2 ran again: the same line but for the wall time, its last field.)
  auto no_wall = [](const std::string& l) { return l.substr(0, l.rfind(',')); };
  for (std::size_t i = 0; i < 3; ++i)
    EXPECT_EQ(no_wall(csv_line(again.rows[i], again.shape())), no_wall(csv_line(t.rows[i], t.shape()))) << i;
  // Without an environment: no contact columns.
  EXPECT_EQ(csv_header({"x"}, 2).find("impact_peak"), std::string::npos);
}

// A seeded contact sweep, written as its runs finish, in which every member of one point fails:
// /points keeps one row per point with the contact metrics' quantiles (NaN for the failed point,
// the members' for the others), the same as the summary of all the rows written at once.
TEST(Sweep, AContactEnsembleWithAFailedPointKeepsItsPointsTable) {
  TempDir tmp;
  SweepSpec spec = slider(0.3, {parse_axis("controller.force.Ki=2,6,9", false)});
  spec.seeds = 2;
  ExecuteOptions o;
  o.out = tmp / "e.h5";
  o.pool.jobs = 2;
  o.job = [&](std::size_t i) {
    if (i / 2 != 1) return run_point(spec, i);
    RunOutcome r;  // point 1: both members fail (no metrics)
    r.status = RunStatus::failed;
    r.reason = "error: injected";
    r.seed = seed_of(spec, i);
    return r;
  };
  SummaryWriter w(o.out, tmp / "e.csv");
  const SweepTable head = execute(spec, o, w);
  w.finish();
  ASSERT_TRUE(head.contact);
  const SweepTable whole = execute(spec, o);
  const auto st = point_stats(whole);
  ASSERT_EQ(st.size(), 3u);
  EXPECT_TRUE(std::isnan(st[1].quantile[2].impact_peak));      // no completed member
  EXPECT_FALSE(std::isnan(st[0].quantile[2].impact_peak));
  io::H5Reader h(o.out);
  const std::vector<double> peak = h.doubles("/points", "impact_peak", 3, 5);  // 3 points x 5 quantiles
  ASSERT_EQ(peak.size(), 3u * 5u);
  EXPECT_EQ(peak[0], st[0].quantile[0].impact_peak);
  EXPECT_TRUE(std::isnan(peak[5]));
  EXPECT_EQ(peak[10 + 2], st[2].quantile[2].impact_peak);
}

TEST(Sweep, CrashingAndHangingRunsDoNotStopTheSweepAndResumeCompletesIt) {
  TempDir tmp;
  const SweepSpec spec = dual_timing({parse_axis("controller.adaptation.P=1,2,3,4,5,6", false)});
  const std::string healed = tmp / "healed";
  ExecuteOptions o;
  o.out = tmp / "r.h5";
  o.pool.jobs = 2;
  o.pool.timeout = 2.0;
  // First pass: run 1 aborts and run 4 hangs, until the marker file exists.
  o.job = [&](std::size_t i) {
    if (!fs::exists(healed) && i == 1) std::abort();
    if (!fs::exists(healed) && i == 4) std::this_thread::sleep_for(std::chrono::seconds(60));
    return run_point(spec, i);
  };
  const auto t1 = std::chrono::steady_clock::now();
  const SweepTable first = execute(spec, o);
  EXPECT_LT(std::chrono::duration<double>(std::chrono::steady_clock::now() - t1).count(), 30);
  ASSERT_EQ(first.rows.size(), 6u);
  EXPECT_EQ(first.rows[1].outcome.status, RunStatus::failed);
  EXPECT_NE(first.rows[1].outcome.reason.find("signal"), std::string::npos) << first.rows[1].outcome.reason;
  EXPECT_EQ(first.rows[4].outcome.status, RunStatus::timed_out);
  for (std::size_t i : {0, 2, 3, 5}) EXPECT_EQ(first.rows[i].outcome.status, RunStatus::completed) << i;
  write_table_h5(o.out, first);
  // Resume: only the failed and timed-out runs run again.
  std::ofstream(healed) << "ok";
  std::vector<std::size_t> rerun;
  o.resume = true;
  o.pool.on_done = [&](std::size_t i, const RunOutcome&) { rerun.push_back(i); };
  const SweepTable second = execute(spec, o);
  std::sort(rerun.begin(), rerun.end());
  EXPECT_EQ(rerun, (std::vector<std::size_t>{1, 4}));
  for (const auto& r : second.rows) EXPECT_EQ(r.outcome.status, RunStatus::completed) << r.index;
  for (std::size_t i : {0, 2, 3, 5})  // kept, not recomputed
    EXPECT_EQ(csv_line(second.rows[i], 2), csv_line(first.rows[i], 2));
}

TEST(Sweep, ResumeFromTheJournalOfAnInterruptedSweep) {
  TempDir tmp;
  const SweepSpec spec = dual_timing({parse_axis("controller.adaptation.P=1,2,3,4", false)});
  ExecuteOptions o;
  o.out = tmp / "j.h5";
  const SweepTable full = execute(spec, o);
  // An interrupted sweep left a journal with runs 0 and 2 (and a torn last line).
  {
    std::ofstream j(journal_path(o.out));
    j << csv_header(full.paths, 2) << "\n" << csv_line(full.rows[0], 2) << "\n" << csv_line(full.rows[2], 2) << "\n3,4,compl";
  }
  std::vector<std::size_t> rerun;
  o.resume = true;
  o.pool.on_done = [&](std::size_t i, const RunOutcome&) { rerun.push_back(i); };
  const SweepTable t = execute(spec, o);
  std::sort(rerun.begin(), rerun.end());
  EXPECT_EQ(rerun, (std::vector<std::size_t>{1, 3}));
  ASSERT_EQ(t.rows.size(), 4u);
  for (std::size_t i = 0; i < 4; ++i) EXPECT_EQ(t.rows[i].outcome.metrics.max_abs_e, full.rows[i].outcome.metrics.max_abs_e);
}

TEST(Sweep, MergeRefusesShardsOfAnotherSweep) {
  TempDir tmp;
  ExecuteOptions o;
  o.out = tmp / "a.h5";
  const SweepTable a = execute(dual_timing({parse_axis("controller.adaptation.P=1,2", false)}), o);
  const SweepTable b = execute(dual_timing({parse_axis("controller.adaptation.P=1,3", false)}), o);
  EXPECT_THROW(merge_tables({a, b}, nullptr), InputError);
  std::vector<std::size_t> missing;
  o.shard_n = 2;
  const SweepTable half = execute(dual_timing({parse_axis("controller.adaptation.P=1,2", false)}), o);
  merge_tables({half}, &missing);
  EXPECT_EQ(missing, std::vector<std::size_t>{1});
}

// racsim merge's path: shards read one at a time as columns (read_table_h5 with RowColumns),
// joined by Merger, written from the columns: the same files, byte for byte in the CSV and row
// for row in the HDF5 file, as the unsharded sweep's; a shard given twice is taken once, and a
// run with two different results is refused.
TEST(Sweep, MergeOfShardsAsColumnsEqualsTheUnshardedSweep) {
  TempDir tmp;
  SweepSpec spec = dual_timing({parse_axis("controller.adaptation.P=1,2,20", false),
                                parse_axis("controller.lambda=15,20", false), parse_axis("controller.feedback.K1=100,200", false)});
  spec.sets.push_back("duration=0.2");
  ExecuteOptions o;
  o.out = tmp / "whole.h5";
  o.pool.jobs = 2;
  // The runs' wall-clock times, the one column that differs between two sweeps, set to 0.
  auto timeless = [](SweepTable t) {
    for (auto& r : t.rows) r.outcome.wall_time = 0;
    return t;
  };
  const SweepTable whole = timeless(execute(spec, o));
  ASSERT_EQ(whole.rows.size(), 12u);
  write_table_h5(o.out, whole);
  write_table_csv(tmp / "whole.csv", whole);
  std::vector<std::string> shards;
  for (int k = 1; k <= 5; ++k) {  // 5 shards of 12 runs: 3, 3, 2, 2, 2 rows
    ExecuteOptions so = o;
    so.shard_i = k, so.shard_n = 5, so.out = tmp / ("s" + std::to_string(k) + ".h5");
    write_table_h5(so.out, timeless(execute(spec, so)));
    shards.push_back(so.out);
  }
  shards.push_back(shards[1]);  // given twice: its rows agree with themselves
  Merger merger;
  for (auto it = shards.rbegin(); it != shards.rend(); ++it) {  // any order
    RowColumns c;
    const SweepTable head = read_table_h5(*it, kDefaultMaxRuns, &c);
    merger.add(head, std::move(c));
  }
  RowColumns rows;
  std::vector<std::size_t> missing{99};
  const SweepTable m = merger.finish(&rows, &missing);
  EXPECT_TRUE(missing.empty());
  ASSERT_EQ(rows.size(), 12u);
  write_table_h5(tmp / "m.h5", m, rows);
  write_table_csv(tmp / "m.csv", m, rows);
  EXPECT_EQ(read_file(tmp / "m.csv"), read_file(tmp / "whole.csv"));
  const SweepTable back = read_table_h5(tmp / "m.h5"), ref = read_table_h5(o.out);
  ASSERT_EQ(back.rows.size(), ref.rows.size());
  for (std::size_t i = 0; i < ref.rows.size(); ++i) EXPECT_EQ(csv_line(back.rows[i], 2), csv_line(ref.rows[i], 2)) << i;
  EXPECT_EQ(back.id, ref.id);
  EXPECT_EQ(back.shard, "1/1");
  // A shard whose run 1 says otherwise.
  SweepTable forged = read_table_h5(shards[1]);
  forged.rows[0].outcome.metrics.max_abs_e[0] *= 2;
  Merger twice;
  for (const auto& t : {read_table_h5(shards[1]), forged}) twice.add(t, columns_of(t));
  EXPECT_THROW(twice.finish(&rows, nullptr), InputError);
}

// A journal of thousands of rows: --resume keeps them and runs only the rest, and the table is
// the uninterrupted sweep's (the runs here are a stand-in job, a function of the index, so that
// a large sweep stays cheap).
TEST(Sweep, ResumeFromALargeJournalEqualsTheUninterruptedSweep) {
  TempDir tmp;
  const SweepSpec spec = dual_timing({parse_axis("controller.adaptation.P=lin(1,6,50)", false),
                                      parse_axis("controller.lambda=lin(10,30,100)", false)});
  auto job = [&](std::size_t i) { return stand_in_run(spec, i); };
  ExecuteOptions o;
  o.out = tmp / "big.h5";
  o.pool.jobs = 2;
  o.job = job;
  const SweepTable full = execute(spec, o);
  ASSERT_EQ(full.rows.size(), 5000u);
  {
    std::ofstream j(journal_path(o.out));
    j << csv_header(full.paths, 2) << "\n";
    for (const auto& r : full.rows)
      if (r.index % 97 != 5) j << csv_line(r, 2) << "\n";
  }
  std::vector<std::size_t> rerun, want;
  for (std::size_t i = 0; i < 5000; ++i)
    if (i % 97 == 5) want.push_back(i);
  o.resume = true;
  o.pool.on_done = [&](std::size_t i, const RunOutcome&) { rerun.push_back(i); };
  const SweepTable t = execute(spec, o);
  std::sort(rerun.begin(), rerun.end());
  EXPECT_EQ(rerun, want);
  ASSERT_EQ(t.rows.size(), full.rows.size());
  for (std::size_t i = 0; i < t.rows.size(); ++i) ASSERT_EQ(csv_line(t.rows[i], 2), csv_line(full.rows[i], 2)) << i;
  // The journal now holds every row once.
  EXPECT_EQ(read_csv_rows(journal_path(o.out), 2, 2).size(), 5000u);
}

// The summary written as the sweep runs (SummaryWriter, a block of rows at a time, rows finishing
// out of order on two workers) is the summary written at the end from all the rows: the CSV byte
// for byte (write_table_csv, its own writer), every row read back from the HDF5 file, and with
// seeds every point's /points row against point_stats of the whole table. 9000 runs: the rows
// cross two of the writer's blocks (4096) and the points nine of its blocks of points (1024).
TEST(Sweep, SummaryWrittenAsTheRunsFinishIsTheSummaryOfAllTheRows) {
  TempDir tmp;
  SweepSpec spec = dual_timing({parse_axis("controller.adaptation.P=lin(1,6,60)", false),
                                parse_axis("controller.lambda=lin(10,30,50)", false)});
  spec.seeds = 3;
  auto job = [&](std::size_t i) {
    if (i % 997 == 3) std::this_thread::sleep_for(std::chrono::milliseconds(30));  // later rows finish first
    return stand_in_run(spec, i, 101, 7);
  };
  ExecuteOptions o;
  o.out = tmp / "streamed.h5";
  o.pool.jobs = 2;
  o.job = job;
  std::vector<std::size_t> order;
  o.pool.on_done = [&](std::size_t i, const RunOutcome&) { order.push_back(i); };
  SummaryWriter w(o.out, tmp / "streamed.csv");
  const SweepTable head = execute(spec, o, w);
  w.finish();
  ASSERT_EQ(order.size(), 9000u);
  EXPECT_FALSE(std::is_sorted(order.begin(), order.end()));  // the window was used
  EXPECT_EQ(w.tally().rows, 9000u);
  EXPECT_EQ(w.tally().points, 3000u);

  o.out = tmp / "whole.h5";
  o.pool.on_done = nullptr;
  const SweepTable whole = execute(spec, o);
  ASSERT_EQ(whole.rows.size(), 9000u);
  write_table_h5(o.out, whole);
  write_table_csv(tmp / "whole.csv", whole);
  EXPECT_EQ(read_file(tmp / "streamed.csv"), read_file(tmp / "whole.csv"));
  const SweepTable back = read_table_h5(tmp / "streamed.h5");
  EXPECT_EQ(back.id, head.id);
  ASSERT_EQ(back.rows.size(), whole.rows.size());
  for (std::size_t i = 0; i < whole.rows.size(); ++i)
    ASSERT_EQ(csv_line(back.rows[i], 2), csv_line(whole.rows[i], 2)) << i;
  const Tally y = tally(whole);
  EXPECT_EQ(w.tally().status[0], y.status[0]);
  EXPECT_EQ(w.tally().status[1], y.status[1]);
  EXPECT_EQ(w.tally().status[2], y.status[2]);
  EXPECT_EQ(w.tally().p_diverged_min, y.p_diverged_min);
  EXPECT_EQ(w.tally().p_diverged_max, y.p_diverged_max);
  const auto st = point_stats(whole);
  ASSERT_EQ(st.size(), 3000u);
  const io::H5Reader h(tmp / "streamed.h5");
  const auto same = [](double a, double b) { return a == b || (std::isnan(a) && std::isnan(b)); };
  const auto p = h.doubles("/points", "p_diverged", 3000);
  const auto index = h.u64s("/points", "point", 3000), done = h.u64s("/points", "completed", 3000);
  const std::size_t nq = sim::kQuantileLevels.size();
  const auto drift = h.doubles("/points", "drift", 3000, nq), dt = h.doubles("/points", "diverged_time", 3000, nq);
  for (std::size_t k = 0; k < 3000; ++k) {
    ASSERT_EQ(index[k], k);
    EXPECT_EQ(done[k], st[k].completed) << k;
    EXPECT_TRUE(same(p[k], st[k].p_diverged)) << k;
    for (std::size_t q = 0; q < nq; ++q) {
      EXPECT_TRUE(same(drift[k * nq + q], st[k].quantile[q].drift)) << k;
      EXPECT_TRUE(same(dt[k * nq + q], st[k].diverged_time[q])) << k;
    }
  }
}

// A seed ensemble's members: a member whose sibling was loaded last is that load with its own
// seed (validated_scenario_of), the same run as the member loaded from the text.
TEST(Sweep, AnEnsembleMemberFromItsSiblingsLoadIsTheMemberLoadedAlone) {
  SweepSpec spec;
  spec.source = RACSIM_SOURCE_DIR "/scenarios/thesis/ch4_present_P50.yaml";
  spec.scenario_text = read_file(spec.source);
  spec.sets = {"duration=0.5", "expect={}"};
  spec.grid = Grid({parse_axis("controller.adaptation.P=20,50", false)});
  spec.seeds = 3;
  for (std::size_t i = 0; i < run_count(spec); ++i) {  // members 0, 1, 2 of point 0, then of point 1
    const RunOutcome cached = run_point(spec, i), alone = run_scenario(scenario_of(spec, i));
    EXPECT_EQ(cached.seed, derived_seed(spec.base_seed, i % 3)) << i;
    EXPECT_EQ(cached.seed, alone.seed) << i;
    EXPECT_EQ(cached.metrics.max_abs_e, alone.metrics.max_abs_e) << i;
    EXPECT_EQ(cached.metrics.rms_u, alone.metrics.rms_u) << i;
  }
  // Members differ (their noise does): the seed reached the run.
  EXPECT_NE(run_point(spec, 0).metrics.rms_e, run_point(spec, 1).metrics.rms_e);
}

// format_number is the fewest digits p for which "%.pg" reads back (then, for everyday
// magnitudes, plain decimals when as short): it now starts at std::to_chars' shortest count.
// The definition's own loop, from p = 1, over random bit patterns, powers of two and their
// neighbours (where the rounding interval is lopsided) and decimal-looking values.
TEST(FormatNumber, IsTheShortestPrintfPrecisionThatReadsBack) {
  auto by_definition = [](double x) {
    char buf[400];
    for (int prec = 1; prec <= 17; ++prec) {
      std::snprintf(buf, sizeof buf, "%.*g", prec, x);
      if (std::strtod(buf, nullptr) == x) break;
    }
    std::string g = buf;
    const double ax = std::fabs(x);
    if (g.find('e') != std::string::npos && ax >= 1e-4 && ax < 1e15) {
      char fixed[400];
      for (int d = 0; d <= 20; ++d) {
        std::snprintf(fixed, sizeof fixed, "%.*f", d, x);
        if (std::strtod(fixed, nullptr) == x) {
          if (std::strlen(fixed) <= g.size() + 2) return std::string(fixed);
          break;
        }
      }
    }
    return g;
  };
  std::vector<double> xs{0.0, -0.0, 1.0, 0.1, 1e-4, 9.999999999999999e14, 1e15, 5e-324, 1.7976931348623157e308,
                         123456789012345678.0, 0.3, 2.0 / 3.0, 1e23, 8.41e21, 5e-5};
  std::uint64_t z = 12345;
  for (int k = 0; k < 200000; ++k) {
    z = derived_seed(z, 1);
    double x;
    std::memcpy(&x, &z, sizeof x);
    if (std::isfinite(x)) xs.push_back(x);
    xs.push_back(static_cast<double>(z % 1000000) / 1000.0);  // decimals
  }
  for (int e = -1074; e <= 1023; ++e) {
    const double p = std::ldexp(1.0, e);
    for (double x : {p, std::nextafter(p, 0.0), std::nextafter(p, HUGE_VAL)}) xs.push_back(x), xs.push_back(-x);
  }
  for (double x : xs) ASSERT_EQ(format_number(x), by_definition(x)) << std::hexfloat << x;
}

// Validation loads the points on several threads and judges them in order: the error names the
// first bad point whatever the threads, and the warning counts are the same.
TEST(Sweep, ValidationOnThreadsNamesTheFirstBadPointAsOneThreadDoes) {
  const SweepSpec bad = dual_timing({parse_axis("controller.adaptation.P=1,2,3,-4,5,6,-7,8", false)});
  std::vector<std::size_t> all(bad.grid.size());
  for (std::size_t i = 0; i < all.size(); ++i) all[i] = i;
  auto error_of = [&](int threads) {
    try {
      validate(bad, all, threads);
    } catch (const InputError& e) {
      return std::string(e.what());
    }
    return std::string("(no error)");
  };
  const std::string one = error_of(1);
  EXPECT_EQ(one.rfind("run 3 (controller.adaptation.P=-4)", 0), 0u) << one;
  // The point's error as a load of the text itself states it (the points are checked from the
  // text parsed once, and a failing one is loaded again for its located message).
  try {
    scenario_of(bad, 3);
    ADD_FAILURE() << "P = -4 loads";
  } catch (const InputError& e) {
    EXPECT_EQ(one, std::string("run 3 (controller.adaptation.P=-4): ") + e.what());
  }
  EXPECT_EQ(error_of(2), one);
  EXPECT_EQ(error_of(3), one);
  // Warnings: a fixed step too coarse for the flexible arm at three of five points.
  SweepSpec flex;
  flex.source = RACSIM_SOURCE_DIR "/scenarios/thesis/ch6_case_a_tuned.yaml";
  flex.scenario_text = read_file(flex.source);
  flex.sets = {"duration=0.1", "expect={}"};
  flex.grid = Grid({parse_axis("integrator.method=rk45_adaptive,rk45,rk45_adaptive,rk45,rk45", false)});
  const std::vector<std::size_t> five{0, 1, 2, 3, 4};
  const std::string w = validate(flex, five, 1);
  EXPECT_EQ(w.rfind("3 of 5 runs have a step too coarse for the plant (run 1: ", 0), 0u) << w;
  EXPECT_EQ(validate(flex, five, 2), w);
}

TEST(Bound, BisectionAgreesWithAFineGrid) {
  // Fine grid over P: the first diverging value brackets the transition to 0.025.
  const SweepSpec grid = dual_timing({parse_axis("controller.adaptation.P=lin(6.5,7.5,41)", false)});
  ExecuteOptions o;
  o.out = (fs::temp_directory_path() / ("racsim_fine_" + std::to_string(::getpid()) + ".h5")).string();
  o.pool.jobs = 2;
  const SweepTable fine = execute(grid, o);
  std::remove(journal_path(o.out).c_str());
  double first_unstable = NAN, last_stable = NAN;
  for (const auto& r : fine.rows) {
    const double P = std::stod(r.values[0]);
    if (r.outcome.status == RunStatus::completed && std::isnan(first_unstable)) last_stable = P;
    if (r.outcome.status != RunStatus::completed && std::isnan(first_unstable)) first_unstable = P;
  }
  ASSERT_FALSE(std::isnan(first_unstable));
  ASSERT_FALSE(std::isnan(last_stable));
  BoundSpec b;
  b.sweep = dual_timing({});
  b.params = {"controller.adaptation.P"};
  b.lo = 1;
  b.hi = 40;
  b.log = true;
  b.rtol = 0.002;
  PoolOptions pool;
  pool.jobs = 2;
  const auto rows = find_bounds(b, pool);
  ASSERT_EQ(rows.size(), 1u);
  EXPECT_TRUE(rows[0].rising);
  // The bisection's bracket lies within the fine grid's, up to its tolerance.
  EXPECT_GE(rows[0].bounded, last_stable * (1 - b.rtol));
  EXPECT_LE(rows[0].unbounded, first_unstable * (1 + b.rtol));
  EXPECT_LE(rows[0].unbounded - rows[0].bounded, b.rtol * rows[0].unbounded * 1.0001);
}

TEST(Bound, ReportsNoTransitionWhenBothEndsAgree) {
  BoundSpec b;
  b.sweep = dual_timing({});
  b.params = {"controller.adaptation.P"};
  b.lo = 1;
  b.hi = 2;
  const auto rows = find_bounds(b, PoolOptions{});
  EXPECT_TRUE(std::isnan(rows[0].critical));
  EXPECT_NE(rows[0].note.find("no transition"), std::string::npos);
}

TEST(Bound, CriteriaBeyondCompletionMakeARunUnbounded) {
  BoundSpec b;
  RunOutcome o;
  o.status = RunStatus::completed;
  o.metrics.drift = 0.01;
  o.metrics.saturated = 0.3;
  EXPECT_EQ(unbounded_reason(o, b), "");  // completion alone
  b.saturated_max = 0.5;
  EXPECT_EQ(unbounded_reason(o, b), "");
  b.saturated_max = 0.1;  // ringing at the limits is not stable
  EXPECT_NE(unbounded_reason(o, b).find("input clipped 0.3 of the time > 0.1"), std::string::npos)
      << unbounded_reason(o, b);
  b.saturated_max.reset();
  b.drift_max = 0.001;
  EXPECT_NE(unbounded_reason(o, b).find("drift 0.01 > 0.001"), std::string::npos) << unbounded_reason(o, b);
  o.status = RunStatus::diverged;
  o.reason = "|e1| > 3.142 rad";
  EXPECT_EQ(unbounded_reason(o, b), "|e1| > 3.142 rad");
  o.status = RunStatus::timed_out;
  o.reason.clear();
  EXPECT_EQ(unbounded_reason(o, b), "timed_out");
}


// --resume's kept rows (KeptRows) against their definition, restated here over the rows held
// whole: the old summary's rows, then the journal's in file order, sorted by index (stably), the
// completed and diverged ones of runs below the total, a run's last row winning. The journal is
// out of order, repeats runs (a later line with other results, a later failed line that must not
// win, run 102's line with other results than the summary's: the journal's wins), has a torn line
// and a run beyond the total; its pieces of 7 lines are merged back from the spill (53 pieces),
// the summary read in blocks of 7 rows (15 blocks), and two passes give the same rows. The same
// summary written in reverse order (held whole and sorted) gives the same rows.
TEST(Sweep, KeptRowsAreTheLastKeptRowOfEachRunInIndexOrder) {
  TempDir tmp;
  const SweepSpec spec = dual_timing({parse_axis("controller.adaptation.P=lin(1,6,20)", false),
                                      parse_axis("controller.lambda=lin(10,30,30)", false)});
  ExecuteOptions o;
  o.out = tmp / "k.h5";
  o.pool.jobs = 2;
  o.job = [&](std::size_t i) { return stand_in_run(spec, i, 11, 0); };
  const SweepTable full = execute(spec, o);
  ASSERT_EQ(full.rows.size(), 600u);
  SweepTable summary = full;  // the old summary: every third run of the first half
  summary.rows.clear();
  for (const auto& r : full.rows)
    if (r.index % 3 == 0 && r.index < 300) summary.rows.push_back(r);
  write_table_h5(o.out, summary);
  std::vector<std::string> lines;  // the journal: runs 100..599 but every fifth, shuffled
  SweepRow both = full.rows[102];  // in the summary and, with other results, in the journal
  both.outcome.metrics.max_abs_e[0] = 43;
  for (const auto& r : full.rows)
    if (r.index >= 100 && r.index % 5 != 0) lines.push_back(csv_line(r.index == 102 ? both : r, 2));
  for (std::size_t k = lines.size(); k > 1; --k) std::swap(lines[k - 1], lines[(k * 7919) % k]);
  SweepRow again = full.rows[151];  // run 151 twice more, later, with other results: the last wins
  again.outcome.metrics.max_abs_e[0] = 41;
  lines.push_back(csv_line(again, 2));
  again.outcome.metrics.max_abs_e[0] = 42;
  lines.push_back(csv_line(again, 2));
  SweepRow failed = full.rows[152];  // run 152 failed later: its completed row stays
  failed.outcome.status = RunStatus::failed;
  lines.push_back(csv_line(failed, 2));
  SweepRow beyond = full.rows[1];
  beyond.index = 600;
  lines.push_back(csv_line(beyond, 2));
  {
    std::ofstream j(journal_path(o.out));
    j << csv_header(full.paths, 2) << "\n";
    for (const auto& l : lines) j << l << "\n";
    j << "3,4,compl";
  }
  // The definition.
  std::vector<SweepRow> all = read_table_h5(o.out).rows;
  for (auto& r : read_csv_rows(journal_path(o.out), 2, 2)) all.push_back(r);
  std::stable_sort(all.begin(), all.end(), [](const SweepRow& a, const SweepRow& b) { return a.index < b.index; });
  std::vector<std::string> want;
  std::vector<bool> kept(600, false);
  for (std::size_t k = 0; k < all.size(); ++k) {
    const auto s = all[k].outcome.status;
    if (all[k].index >= 600 || (s != RunStatus::completed && s != RunStatus::diverged)) continue;
    if (kept[all[k].index]) want.pop_back();
    kept[all[k].index] = true;
    want.push_back(csv_line(all[k], 2));
  }
  ASSERT_GT(want.size(), 400u);
  for (const bool reversed : {false, true}) {
    if (reversed) {
      SweepTable back = summary;
      std::reverse(back.rows.begin(), back.rows.end());
      write_table_h5(o.out, back);
      ASSERT_FALSE(in_index_order(o.out));
    }
    const KeptRows rows(full, o.out, journal_path(o.out), 7, 7);
    EXPECT_EQ(rows.size(), want.size());
    for (std::size_t i = 0; i < 601; ++i) EXPECT_EQ(rows.kept(i), i < 600 && kept[i]) << i;
    for (int pass = 0; pass < 2; ++pass) {
      KeptRows::Pass p = rows.pass();
      std::vector<std::string> got;
      while (p.index() != SIZE_MAX) {
        const std::size_t i = p.index();
        const SweepRow r = p.take();
        EXPECT_EQ(r.index, i);
        got.push_back(csv_line(r, 2));
      }
      EXPECT_EQ(got, want) << "pass " << pass << (reversed ? " (reversed summary)" : "");
    }
  }
  EXPECT_NE(std::find(want.begin(), want.end(), csv_line(again, 2)), want.end());
  EXPECT_NE(std::find(want.begin(), want.end(), csv_line(full.rows[152], 2)), want.end());
  EXPECT_NE(std::find(want.begin(), want.end(), csv_line(both, 2)), want.end());
  // A summary of another sweep is refused before its rows are read (here, a run twice).
  SweepTable other = summary;
  other.id = "another";
  other.rows.resize(2);
  other.rows[1] = other.rows[0];
  write_table_h5(tmp / "other.h5", other);
  try {
    KeptRows k(full, tmp / "other.h5", journal_path(o.out), 7, 7);
    ADD_FAILURE() << "no error";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find(tmp / "other.h5" + " holds another sweep (id another, this one " + full.id + ")"),
              std::string::npos) << e.what();
  }
}

// When the sorted journal cannot be written (here, a file size limit: EFBIG, as a full disk's
// ENOSPC), the KeptRows constructor throws and its temporary file is closed with it (no
// descriptor of a deleted ".sort." file left open).
TEST(Sweep, KeptRowsLeavesNoTemporaryOpenWhenTheSpillCannotBeWritten) {
  TempDir tmp;
  const SweepSpec spec = dual_timing({parse_axis("controller.adaptation.P=lin(1,6,40)", false)});
  ExecuteOptions o;
  o.out = tmp / "k.h5";
  o.job = [&](std::size_t i) { return stand_in_run(spec, i); };
  const SweepTable full = execute(spec, o);
  {
    std::ofstream j(journal_path(o.out));
    j << csv_header(full.paths, 2) << "\n";
    for (const auto& r : full.rows) j << csv_line(r, 2) << "\n";
  }
  auto open_spills = [&] {
    std::size_t n = 0;
    for (const auto& e : fs::directory_iterator("/proc/self/fd")) {
      std::error_code ec;
      const std::string target = fs::read_symlink(e.path(), ec).string();
      if (!ec && target.find(journal_path(o.out) + ".sort.") == 0) ++n;
    }
    return n;
  };
  {
    const KeptRows k(full, tmp / "none.h5", journal_path(o.out), 7);  // it works, its spill open while it lives
    EXPECT_EQ(k.size(), full.rows.size());
    EXPECT_EQ(open_spills(), 1u);
  }
  EXPECT_EQ(open_spills(), 0u);
  struct rlimit old {};
  ASSERT_EQ(::getrlimit(RLIMIT_FSIZE, &old), 0);
  void (*const handler)(int) = std::signal(SIGXFSZ, SIG_IGN);
  struct rlimit small = old;
  small.rlim_cur = 256;  // less than one piece of 7 lines
  ASSERT_EQ(::setrlimit(RLIMIT_FSIZE, &small), 0);
  bool threw = false;
  try {
    KeptRows k(full, tmp / "none.h5", journal_path(o.out), 7);
  } catch (const std::exception&) {
    threw = true;
  }
  ::setrlimit(RLIMIT_FSIZE, &old);
  std::signal(SIGXFSZ, handler);
  EXPECT_TRUE(threw);
  EXPECT_EQ(open_spills(), 0u);
}

// A resume whose journal is out of order and interleaves with the runs still to do (and an old
// summary whose failed rows run again), of one shard of three: its summary files are those of
// the uninterrupted shard byte for byte (HDF5 and CSV), its journal holds the kept rows once in
// index order before the fresh ones, and only the runs without a kept row ran.
TEST(Sweep, ResumeFromAnOutOfOrderJournalWritesTheUninterruptedFiles) {
  TempDir tmp;
  SweepSpec spec = dual_timing({parse_axis("controller.adaptation.P=lin(1,6,30)", false),
                                parse_axis("controller.lambda=lin(10,30,50)", false)});
  spec.seeds = 2;  // /points too (a shard has none: the whole sweep below)
  auto job = [&](std::size_t i) { return stand_in_run(spec, i); };
  for (const int shard_n : {1, 3}) {
    ExecuteOptions o;
    o.pool.jobs = 2;
    o.shard_i = shard_n == 1 ? 1 : 2, o.shard_n = shard_n;
    o.job = job;
    o.out = tmp / "whole.h5";
    SummaryWriter w(o.out, tmp / "whole.csv");
    execute(spec, o, w);
    w.finish();
    const SweepTable whole = read_table_h5(o.out);
    ASSERT_EQ(whole.rows.size(), shard_n == 1 ? 3000u : 1000u);
    // The interrupted sweep: a summary with every fourth row failed, and a journal of the runs
    // i % 6 in {1, 2, 4} (of every shard) in the order 2999, 2998, ... (then their rows again).
    SweepTable old = whole;
    for (auto& r : old.rows)
      if (r.index % 4 == 0) r.outcome.status = RunStatus::failed, r.outcome.reason = "error: x";
    o.out = tmp / "r.h5";
    write_table_h5(o.out, old);
    std::vector<std::size_t> want;
    {
      std::ofstream j(journal_path(o.out));
      j << csv_header(whole.paths, 2) << "\n";
      for (int round = 0; round < 2; ++round)
        for (std::size_t i = 3000; i-- > 0;)
          if (i % 6 == 1 || i % 6 == 2 || i % 6 == 4) j << csv_line(SweepRow{i, spec.grid.values(point_of(spec, i)), job(i)}, 2) << "\n";
    }
    for (const auto& r : old.rows)
      if (r.index % 4 == 0 && !(r.index % 6 == 1 || r.index % 6 == 2 || r.index % 6 == 4)) want.push_back(r.index);
    std::vector<std::size_t> ran;
    o.resume = true;
    o.pool.on_done = [&](std::size_t i, const RunOutcome&) { ran.push_back(i); };
    SummaryWriter rw(o.out, tmp / "r.csv");
    execute(spec, o, rw);
    std::sort(ran.begin(), ran.end());
    EXPECT_EQ(ran, want) << shard_n;
    // The journal: every kept row once (of every shard), in index order, then the fresh rows.
    const std::vector<SweepRow> journal = read_csv_rows(journal_path(o.out), 2, 2);
    std::size_t kept = 0;
    for (std::size_t i = 0; i < 3000; ++i)
      kept += (i % 6 == 1 || i % 6 == 2 || i % 6 == 4) || (i % 4 != 0 && o.shard_n == 3 ? (i % 3 == 1) : i % 4 != 0);
    ASSERT_EQ(journal.size(), kept + want.size()) << shard_n;
    for (std::size_t k = 1; k < kept; ++k) ASSERT_LT(journal[k - 1].index, journal[k].index) << k;
    rw.finish();
    EXPECT_TRUE(read_file(tmp / "r.csv") == read_file(tmp / "whole.csv")) << shard_n;
    // The HDF5 files (their bytes hold the objects' modification times): every row read back,
    // and /points' statistics bit for bit.
    const SweepTable back = read_table_h5(tmp / "r.h5");
    ASSERT_EQ(back.rows.size(), whole.rows.size());
    for (std::size_t k = 0; k < back.rows.size(); ++k)
      ASSERT_EQ(csv_line(back.rows[k], 2), csv_line(whole.rows[k], 2)) << shard_n << " " << k;
    const io::H5Reader a(tmp / "r.h5"), b(tmp / "whole.h5");
    EXPECT_EQ(a.has("/", "points"), shard_n == 1);
    if (shard_n == 1)
      for (const char* d : {"p_diverged", "diverged_time", "drift"}) {
        const std::size_t cols = std::string(d) == "p_diverged" ? 0 : 5;
        const auto x = a.doubles("/points", d, 1500, cols), y = b.doubles("/points", d, 1500, cols);
        EXPECT_TRUE(x.size() == y.size() && std::memcmp(x.data(), y.data(), x.size() * sizeof(double)) == 0) << d;
      }
  }
}


// The files a resume writes when a run is in both the old summary and the journal with other
// results (run 50: the journal's row wins), and when the old summary is not in index order (not
// a file racsim writes: held whole and sorted): those of the uninterrupted sweep, the same
// journal either way, and only the runs without a kept row ran.
TEST(Sweep, AResumeKeepsTheJournalsRowOverTheSummarysAndTakesASummaryInAnyOrder) {
  TempDir tmp;
  const SweepSpec spec = dual_timing({parse_axis("controller.adaptation.P=lin(1,6,10)", false),
                                      parse_axis("controller.lambda=lin(10,30,12)", false)});
  ExecuteOptions o;
  o.pool.jobs = 1;  // the fresh rows appended to the journal in index order
  o.job = [&](std::size_t i) { return stand_in_run(spec, i); };
  o.out = tmp / "whole.h5";
  SummaryWriter w(o.out, tmp / "whole.csv");
  execute(spec, o, w);
  w.finish();
  const SweepTable whole = read_table_h5(o.out);
  ASSERT_EQ(whole.rows.size(), 120u);
  std::string first_journal;
  for (const bool reversed : {false, true}) {
    SweepTable old = whole;  // runs 0..79, run 50 with other results
    old.rows.resize(80);
    old.rows[50].outcome.metrics.max_abs_e[0] = 99;
    if (reversed) std::reverse(old.rows.begin(), old.rows.end());
    o.out = tmp / "r.h5";
    write_table_h5(o.out, old);
    ASSERT_EQ(in_index_order(o.out), !reversed);
    {
      std::ofstream j(journal_path(o.out));  // runs 99 down to 40
      j << csv_header(whole.paths, 2) << "\n";
      for (std::size_t i = 100; i-- > 40;) j << csv_line(whole.rows[i], 2) << "\n";
    }
    std::vector<std::size_t> ran;
    o.resume = true;
    o.pool.on_done = [&](std::size_t i, const RunOutcome&) { ran.push_back(i); };
    SummaryWriter rw(o.out, tmp / "r.csv");
    execute(spec, o, rw);
    rw.finish();
    ASSERT_EQ(ran.size(), 20u) << reversed;
    EXPECT_EQ(ran.front(), 100u) << reversed;
    EXPECT_TRUE(read_file(tmp / "r.csv") == read_file(tmp / "whole.csv")) << reversed;
    const SweepTable back = read_table_h5(o.out);
    ASSERT_EQ(back.rows.size(), whole.rows.size());
    for (std::size_t k = 0; k < back.rows.size(); ++k)
      ASSERT_EQ(csv_line(back.rows[k], 2), csv_line(whole.rows[k], 2)) << reversed << " " << k;
    const std::string journal = read_file(journal_path(o.out));
    if (!reversed) first_journal = journal;
    else EXPECT_TRUE(journal == first_journal);
    fs::remove(journal_path(o.out));
  }
}

// A journal line's numbers are read as std::stod and std::stoull read them (the parse has a
// fast path, std::from_chars, for the usual fields): every field string here, put in a line's
// first metric column or its index, is refused where they throw and read to the same bits
// where they do not; 20000 random doubles in four formats among them.
TEST(Sweep, AJournalLineReadsItsNumbersAsStodAndStoullDo) {
  SweepRow r;
  r.index = 7;
  r.values = {"1.5"};
  r.outcome.status = RunStatus::completed;
  r.outcome.metrics = sim::Metrics(2);
  r.outcome.metrics.max_abs_e << 1, 2;
  const std::string line = csv_line(r, 2);
  std::vector<std::string> fields;
  for (std::size_t a = 0, b; a <= line.size(); a = b + 1) {
    b = std::min(line.find(',', a), line.size());
    fields.push_back(line.substr(a, b - a));
  }
  auto with = [&](std::size_t at, const std::string& v) {
    std::vector<std::string> f = fields;
    f[at] = v;
    return join(f, ",");
  };
  std::vector<std::string> cases{"0", "-0", "0.0", "1", "-1", "1e308", "1.7976931348623157e308", "1.8e308", "1e400",
                                 "-1e400", "1e-400", "4.9e-324", "2.2250738585072009e-308", "2.2250738585072014e-308",
                                 "2.2250738585072012e-308", "-2.2250738585072012e-308",
                                 "inf", "-inf", "infinity", "nan", "NaN", "-nan", " 1", "1 ", "+1", "1e", "1e+", ".5", "5.",
                                 "-.5", "1.5x", "x", "-", "0x10", "0x1p-3", "00012", "1_000", "1e-5", "123456789012345678901234"};
  std::uint64_t state = 12345;
  auto next = [&] { return state = state * 6364136223846793005ULL + 1442695040888963407ULL; };
  for (int k = 0; k < 5000; ++k) {
    const std::uint64_t bits = next();
    double x = 0;
    std::memcpy(&x, &bits, sizeof x);
    if (!std::isfinite(x)) continue;
    char buf[64];
    std::snprintf(buf, sizeof buf, "%.17g", x), cases.push_back(buf);
    std::snprintf(buf, sizeof buf, "%.3e", x), cases.push_back(buf);
    std::snprintf(buf, sizeof buf, "%a", x), cases.push_back(buf);
    cases.push_back(format_number(x));
  }
  const std::size_t metric = 5;  // index, the value, status, diverged_time, reason, then max_abs_e_1
  std::size_t read = 0;
  // What the standard function reads from c, or false where it throws.
  auto standard = [](auto read, const std::string& c, auto* value) {
    try {
      *value = read(c);
      return true;
    } catch (const std::exception&) {
      return false;
    }
  };
  for (const auto& c : cases) {
    double want = 0;
    const bool ok = standard([](const std::string& x) { return std::stod(x); }, c, &want);
    SweepRow got;
    ASSERT_EQ(parse_csv_row(with(metric, c), 1, 2, false, &got), ok) << "\"" << c << "\"";
    if (!ok) continue;
    ++read;
    EXPECT_EQ(std::memcmp(&got.outcome.metrics.max_abs_e[0], &want, sizeof want), 0) << "\"" << c << "\"";
  }
  EXPECT_GT(read, 19000u);
  for (const std::string c : {"12", "-1", " 5", "+5", "5x", "x", "18446744073709551615", "18446744073709551616", "0x10"}) {
    unsigned long long want = 0;
    const bool ok = standard([](const std::string& x) { return std::stoull(x); }, c, &want);
    SweepRow got;
    ASSERT_EQ(parse_csv_row(with(0, c), 1, 2, false, &got), ok) << "\"" << c << "\"";
    if (ok) {
      EXPECT_EQ(got.index, want) << "\"" << c << "\"";
    }
  }
}

}  // namespace
}  // namespace racsim::sweep
