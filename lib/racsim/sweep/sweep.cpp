#include "racsim/sweep/sweep.h"

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <exception>
#include <filesystem>
#include <optional>
#include <thread>

#include "racsim/analysis/analyze.h"
#include "racsim/core/error.h"
#include "racsim/core/strings.h"
#include "racsim/core/version.h"
#include "racsim/io/hdf5_writer.h"
#include "racsim/io/scenario_yaml.h"
#include "racsim/sim/plants.h"
#include "racsim/sim/simulation.h"
#include "racsim/sweep/kept_rows.h"

namespace racsim::sweep {

namespace {
bool sweeps_seed(const Grid& g) {
  for (const auto& a : g.axes())
    if (a.path == "noise.seed") return true;
  return false;
}
}  // namespace

std::size_t run_count(const SweepSpec& spec) { return spec.grid.size() * std::max<std::size_t>(spec.seeds, 1); }
std::size_t point_of(const SweepSpec& spec, std::size_t i) { return spec.seeds ? i / spec.seeds : i; }
std::uint64_t seed_of(const SweepSpec& spec, std::size_t i) {
  if (sweeps_seed(spec.grid)) return 0;
  return derived_seed(spec.base_seed, spec.seeds ? i % spec.seeds : i);
}

namespace {
io::LoadOptions options_of(const SweepSpec& spec, std::size_t i) {
  io::LoadOptions o;
  o.sets = spec.sets;
  for (const auto& s : spec.grid.assignments(point_of(spec, i))) o.sets.push_back(s);
  if (!sweeps_seed(spec.grid)) o.seed = seed_of(spec, i);
  o.limits = spec.limits;
  if (spec.keep_runs_dir.empty()) o.limits->max_log_bytes = HUGE_VAL;  // nothing is logged
  return o;
}

/// The scenarios validate() loaded, by grid point, for the runs: a point is loaded once, to check
/// it and to run it (the workers fork after validate() and inherit them). The first kKeptPoints of
/// a sweep (about 24 KB each for the two-link arm: 25 MB at most); a run of a later point loads it
/// again (docs/performance.md: 1.09 against 1.13 of the simulation's CPU for the ch. 4 case).
constexpr std::size_t kKeptPoints = 1024;
struct ValidatedPoints {
  std::string text, source, grid;
  std::vector<std::string> sets;
  std::size_t seeds = 0;
  double max_steps = 0, max_log_bytes = 0;
  std::string keep_runs_dir;
  std::vector<std::pair<std::size_t, sim::Scenario>> points;  // sorted by point
  bool of(const SweepSpec& spec) const {
    return spec.scenario_text == text && spec.source == source && spec.sets == sets && spec.seeds == seeds &&
           spec.limits.max_steps == max_steps && spec.limits.max_log_bytes == max_log_bytes &&
           spec.keep_runs_dir == keep_runs_dir && spec.grid.canonical() == grid;
  }
};
ValidatedPoints& validated_points() {
  static ValidatedPoints v;
  return v;
}

/// Run i's scenario from the text parsed once per thread (io::ParsedScenario), for a point that
/// validate() has checked (an error from here has no line and column: scenario_of's has).
/// A seed ensemble's members differ in their seed only, and nothing a load derives reads
/// noise.seed: the member of a point whose sibling this thread loaded last is that scenario with
/// its own seed, without a load of its own (tested equal to a load).
sim::Scenario validated_scenario_of(const SweepSpec& spec, std::size_t i) {
  if (const ValidatedPoints& v = validated_points(); !v.points.empty() && v.of(spec)) {
    const std::size_t p = point_of(spec, i);
    const auto it = std::lower_bound(v.points.begin(), v.points.end(), p,
                                     [](const auto& e, std::size_t q) { return e.first < q; });
    if (it != v.points.end() && it->first == p) {
      sim::Scenario s = it->second;
      if (const auto o = options_of(spec, i); o.seed) s.noise.seed = *o.seed;  // a member's own
      return s;
    }
  }
  thread_local std::unique_ptr<io::ParsedScenario> parsed;
  if (!parsed || parsed->text() != spec.scenario_text || parsed->source() != spec.source)
    parsed = std::make_unique<io::ParsedScenario>(spec.scenario_text, spec.source);
  io::LoadOptions o = options_of(spec, i);
  if (!spec.seeds || !o.seed) return parsed->load(o);
  struct Last {
    std::string text, source;
    std::vector<std::string> sets;
    double max_steps = 0, max_log_bytes = 0;
    sim::Scenario s;
  };
  thread_local std::unique_ptr<Last> last;
  const std::uint64_t seed = *o.seed;
  if (!last || last->text != spec.scenario_text || last->source != spec.source || last->sets != o.sets ||
      last->max_steps != o.limits->max_steps || last->max_log_bytes != o.limits->max_log_bytes) {
    auto fresh = std::make_unique<Last>();
    fresh->s = parsed->load(o);
    fresh->text = spec.scenario_text, fresh->source = spec.source, fresh->sets = o.sets;
    fresh->max_steps = o.limits->max_steps, fresh->max_log_bytes = o.limits->max_log_bytes;
    last = std::move(fresh);
  }
  sim::Scenario s = last->s;
  s.noise.seed = seed;
  return s;
}
}  // namespace

sim::Scenario scenario_of(const SweepSpec& spec, std::size_t i) {
  return io::load_scenario_text(spec.scenario_text, spec.source, options_of(spec, i));
}

std::string validate(const SweepSpec& spec, const RunList& all, int threads) {
  // An ensemble's members differ in their seed only: one member per point is loaded (without
  // one, every run is its own point). The runs to load come a block at a time from `all` (no
  // list of them: memory flat in the points).
  std::size_t cursor = 0;  // in all
  auto next_block = [&](std::vector<std::size_t>& out, std::size_t most) {
    out.clear();
    for (; cursor < all.size() && out.size() < most; ++cursor)
      if (!spec.seeds || cursor == 0 || point_of(spec, all[cursor]) != point_of(spec, all[cursor - 1])) out.push_back(all[cursor]);
  };
  // Loading every point is most of a sweep's serial time (about 0.3 ms a point): the points are
  // loaded by `threads` threads at once, in stripes, then judged in order as one loop would.
  struct Check {
    bool done = false;
    std::string warning;
    int joints = -1;
    std::exception_ptr error;
  };
  // The first kKeptPoints points' scenarios, kept for the runs, with their runs.
  std::vector<std::pair<std::size_t, std::optional<sim::Scenario>>> loaded;
  ValidatedPoints& kept = validated_points();
  kept = ValidatedPoints{};
  std::size_t warned = 0, points = 0;
  std::string first;
  int joints = -1;
  // A block of points at a time (its checks held, then judged): memory flat in the points.
  constexpr std::size_t kBlock = 4096;
  std::vector<std::size_t> block;
  for (std::size_t b0 = 0;; b0 += block.size()) {
    next_block(block, kBlock);
    if (block.empty()) break;
    const std::size_t b1 = b0 + block.size();
    points = b1;
    if (b0 < kKeptPoints) {
      loaded.resize(std::min(b1, kKeptPoints));
      for (std::size_t k = b0; k < loaded.size(); ++k) loaded[k].first = block[k - b0];
    }
    const std::size_t n = std::clamp<std::size_t>(threads < 1 ? 1 : static_cast<std::size_t>(threads), 1, block.size());
    std::vector<Check> checks(b1 - b0);
    // The first position known to fail: every stripe checks all the points before it, none after.
    std::atomic<std::size_t> first_failure{b1};
    auto stripe = [&](std::size_t offset) {
      for (std::size_t k = b0 + offset; k < first_failure.load(); k += n) {
        Check& c = checks[k - b0];
        try {
          // The text parsed once per thread; a point that fails is loaded again from the text
          // itself, whose error (file, line, column, key path) is the one reported.
          sim::Scenario s;
          try {
            s = validated_scenario_of(spec, block[k - b0]);
          } catch (const InputError&) {
            s = scenario_of(spec, block[k - b0]);
          }
          c.warning = sim::stiffness_warning(s);
          c.joints = sim::joints(s);
          if (k < loaded.size()) loaded[k].second = std::move(s);
        } catch (...) {
          c.error = std::current_exception();
          std::size_t seen = first_failure.load();
          while (k < seen && !first_failure.compare_exchange_weak(seen, k)) {
          }
        }
        c.done = true;
      }
    };
    std::vector<std::thread> helpers;
    for (std::size_t t = 1; t < n; ++t) helpers.emplace_back(stripe, t);
    stripe(0);
    for (auto& h : helpers) h.join();

    for (std::size_t k = b0; k < b1; ++k) {
      const Check& c = checks[k - b0];
      if (!c.done) continue;  // only after the first failure, which stops the loop first
      const std::size_t i = block[k - b0];
      try {
        if (c.error) std::rethrow_exception(c.error);
        if (joints >= 0 && c.joints != joints)
          throw InputError("its plant has " + std::to_string(c.joints) + " joints, the sweep's first run " +
                           std::to_string(joints) + ": one sweep keeps the number of joints");
        joints = c.joints;
      } catch (const InputError& e) {
        throw InputError("run " + std::to_string(i) + " (" + join(spec.grid.assignments(point_of(spec, i)), " ") + "): " +
                         e.what());
      }
      if (c.warning.empty()) continue;
      if (warned++ == 0) first = "run " + std::to_string(i) + ": " + c.warning;
    }
  }

  // Every point valid: the first ones' scenarios kept for their runs (run_point).
  kept.text = spec.scenario_text, kept.source = spec.source, kept.grid = spec.grid.canonical(), kept.sets = spec.sets;
  kept.seeds = spec.seeds, kept.max_steps = spec.limits.max_steps, kept.max_log_bytes = spec.limits.max_log_bytes;
  kept.keep_runs_dir = spec.keep_runs_dir;
  for (auto& [i, scenario] : loaded)
    if (scenario) kept.points.emplace_back(point_of(spec, i), std::move(*scenario));
  std::sort(kept.points.begin(), kept.points.end(), [](const auto& a, const auto& b) { return a.first < b.first; });

  if (warned == 0) return {};
  return std::to_string(warned) + " of " + std::to_string(points) + " runs have a step too coarse for the plant (" +
         first + ")";
}

namespace {
RunOutcome outcome_of(const sim::RunResult& r, std::chrono::steady_clock::time_point t0) {
  RunOutcome o;
  o.status = r.status == sim::Status::completed ? RunStatus::completed : RunStatus::diverged;
  o.diverged_time = r.diverged_time;
  o.reason = r.reason;
  o.metrics = r.metrics;
  o.seed = r.seed;
  o.wall_time = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return o;
}
}  // namespace

RunOutcome run_scenario(const sim::Scenario& s) {
  const auto t0 = std::chrono::steady_clock::now();
  return outcome_of(sim::simulate(s, nullptr), t0);
}

RunOutcome run_point(const SweepSpec& spec, std::size_t i) {
  const auto t0 = std::chrono::steady_clock::now();
  const sim::Scenario s = validated_scenario_of(spec, i);
  sim::RunResult r;
  if (spec.keep_runs_dir.empty()) {
    r = sim::simulate(s, nullptr);
  } else {
    const std::string out = (std::filesystem::path(spec.keep_runs_dir) / ("run_" + std::to_string(i) + ".h5")).string();
    io::RunMetadata meta = io::run_metadata(s, spec.source);
    for (const auto& set : spec.sets) meta.overrides.push_back("--set " + set);
    for (const auto& a : spec.grid.assignments(point_of(spec, i))) meta.overrides.push_back("--grid " + a);
    if (spec.seeds) meta.overrides.push_back("--seed " + std::to_string(s.noise.seed));  // re-runs it alone
    io::Hdf5Writer w(out, meta);
    r = sim::simulate(s, &w);
  }
  RunOutcome o = outcome_of(r, t0);
  if (spec.margin) {  // the run stands without it: an analysis that cannot be made leaves NaN
    try {
      const analysis::Analysis a = analysis::analyze(s, analysis::AnalyzeOptions{});
      o.lambda_star = a.largest_non_neutral;
      o.resolution = a.resolution;
      o.rho_max = a.frozen.empty() ? NAN : a.rho_max;
    } catch (const std::exception&) {
    }
  }
  return o;
}

std::string sweep_id(const SweepSpec& spec) {
  // FNV-1a, 64 bit: stable across compilers and runs.
  std::uint64_t h = 1469598103934665603ULL;
  auto mix = [&h](const std::string& s) {
    for (unsigned char c : s) {
      h ^= c;
      h *= 1099511628211ULL;
    }
    h ^= 0xff;
    h *= 1099511628211ULL;
  };
  mix(spec.scenario_text);
  for (const auto& s : spec.sets) mix(s);
  mix(spec.grid.canonical());
  mix(std::to_string(spec.base_seed));
  if (spec.seeds) mix("seeds " + std::to_string(spec.seeds));  // without an ensemble, the id of before
  if (spec.margin) mix("margin");
  char buf[17];
  std::snprintf(buf, sizeof buf, "%016llx", static_cast<unsigned long long>(h));
  return buf;
}

}  // namespace racsim::sweep

#include <fcntl.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cstring>
#include <fstream>
#include <map>
#include <stdexcept>

#include "racsim/io/output_file.h"

#include "racsim/sim/scenario.h"

namespace racsim::sweep {

std::string journal_path(const std::string& out) { return out + ".journal.csv"; }

JournalAppender::JournalAppender(std::string path, const std::string& head,
                                 std::function<void(const std::string&)> on_warning)
    : JournalAppender(std::move(path), head, 0, {}, std::move(on_warning)) {}

JournalAppender::JournalAppender(std::string path, const std::string& head, std::size_t n,
                                 const std::function<std::string(std::size_t)>& line,
                                 std::function<void(const std::string&)> on_warning)
    : path_(std::move(path)), on_warning_(std::move(on_warning)) {
  write_lines_atomically(path_, head, n, line);  // a failure keeps the old journal
  fd_ = ::open(path_.c_str(), O_WRONLY | O_APPEND | O_CLOEXEC);
  if (fd_ < 0) io::throw_output_error("cannot append to " + path_, errno);
}

JournalAppender::~JournalAppender() { ::close(fd_); }

void JournalAppender::append(const std::string& row) {
  const std::string line = row + "\n";
  std::size_t done_bytes = 0;
  while (errno_ == 0 && done_bytes < line.size()) {  // a short write goes on; an error stops
    const ssize_t n = ::write(fd_, line.data() + done_bytes, line.size() - done_bytes);
    if (n < 0 && errno == EINTR) continue;
    if (n > 0) {
      done_bytes += static_cast<std::size_t>(n);
      continue;
    }
    errno_ = n < 0 ? errno : ENOSPC;
    if (on_warning_)
      on_warning_("cannot append to " + path_ + ": " + std::strerror(errno_) +
                  "; the work goes on, but an interruption now loses what comes after this");
  }
}

SweepTable execute(const SweepSpec& spec, const ExecuteOptions& opt, RowSink& sink) {
  SweepTable t;
  t.id = sweep_id(spec);
  t.version = version();
  t.source = spec.source;
  t.grid_text = spec.grid.canonical();
  t.total = run_count(spec);
  t.seeds = spec.seeds;
  t.margin = spec.margin;
  t.shard = std::to_string(opt.shard_i) + "/" + std::to_string(opt.shard_n);
  for (const auto& a : spec.grid.axes()) t.paths.push_back(a.path);
  {
    io::LoadOptions o;
    o.sets = spec.sets;
    o.seed = spec.base_seed;
    const sim::Scenario base = io::load_scenario_text(spec.scenario_text, spec.source, o);
    t.scenario_yaml = io::to_yaml(base);
    t.joints = sim::joints(base);
    t.contact = base.environment.has_value();
    if (sim::plant_kind(base.plant.type).siso) t.e_unit = "m", t.u_unit = "N";  // the mass-spring-damper's y, u
  }
  const auto mine = shard_indices(t.total, opt.shard_i, opt.shard_n);
  auto is_mine = [&](std::size_t i) {
    return i % static_cast<std::size_t>(opt.shard_n) == static_cast<std::size_t>(opt.shard_i - 1);
  };

  // Rows already done (resume): from the finished summary, then from the journal (a run's later
  // row wins), read in index order from the files as they are needed, not held (KeptRows).
  const std::string journal = journal_path(opt.out);
  std::optional<KeptRows> kept;
  if (opt.resume) kept.emplace(t, opt.out, journal);
  RunList todo = mine;  // with rows kept: the runs of mine without one (a list)
  if (kept && kept->size()) {
    std::vector<std::size_t> not_kept;
    for (std::size_t k = 0; k < mine.size(); ++k)
      if (!kept->kept(mine[k])) not_kept.push_back(mine[k]);
    todo = RunList(std::move(not_kept));
  }
  // The runs to do, checked before the first of them; a resume's finished runs were checked by
  // the sweep that ran them (of the same sweep id: text, sets, grid and seed).
  if (const std::string w = validate(spec, todo, opt.pool.jobs); !w.empty() && opt.on_warning) opt.on_warning(w);

  // The journal: the rows kept (one pass, called in order), then every finished row appended as it comes.
  std::optional<KeptRows::Pass> rewrite;
  if (kept) rewrite.emplace(kept->pass());
  JournalAppender appender(
      journal, csv_header(t.paths, t.shape(), t.margin) + "\n", kept ? kept->size() : 0,
      [&](std::size_t) { return csv_line(rewrite->take(), t.shape(), t.margin); }, opt.on_warning);
  rewrite.reset();
  // This shard's rows, in index order: the kept ones of its runs (a second pass), and the fresh
  // ones as soon as every run before them is done (held until then: a window of the runs
  // finished while the oldest ran, not the sweep).
  std::optional<KeptRows::Pass> own;
  if (kept) own.emplace(kept->pass());
  auto next_own = [&] {  // the kept rows of other shards' runs passed over
    while (own && own->index() != SIZE_MAX && !is_mine(own->index())) own->take();
  };
  next_own();
  sink.begin(t, mine.size(), numeric_values(spec, mine));
  std::size_t next = 0;  // in mine
  std::map<std::size_t, SweepRow> waiting;
  auto drain = [&] {
    while (next < mine.size()) {
      const std::size_t i = mine[next];
      if (own && own->index() == i) {
        sink.add(own->take());
        next_own();
      } else {
        const auto it = waiting.find(i);
        if (it == waiting.end()) return;
        sink.add(it->second);
        waiting.erase(it);
      }
      ++next;
    }
  };
  drain();
  PoolOptions pool = opt.pool;
  pool.keep = false;
  auto user_done = pool.on_done;
  pool.on_done = [&](std::size_t i, const RunOutcome& o) {
    SweepRow r{i, spec.grid.values(point_of(spec, i)), o};
    appender.append(csv_line(r, t.shape(), t.margin));
    waiting.emplace(i, std::move(r));
    drain();
    if (user_done) user_done(i, o);
  };
  const JobFn job = opt.job ? opt.job : JobFn([&spec](std::size_t i) { return run_point(spec, i); });
  run_pool(todo, job, pool);
  if (next < mine.size()) throw std::runtime_error("sweep: run " + std::to_string(mine[next]) + " gave no result");
  return t;
}

namespace {
/// The rows as columns (execute's RowColumns form).
class ColumnSink final : public RowSink {
 public:
  explicit ColumnSink(RowColumns* c) : c_(c) {}
  void begin(const SweepTable& head, std::size_t, const std::vector<bool>&) override {
    shape_ = head.shape();
    *c_ = RowColumns{};
    c_->values.resize(head.paths.size());
    const sim::Metrics m(shape_);  // no rows: still one column per metric
    sim::for_each_metric(m, [&](const char*, int, bool, const char*, const double*) { c_->metrics.emplace_back(); });
  }
  void add(const SweepRow& r) override { append_row(*c_, r, shape_); }

 private:
  RowColumns* c_;
  sim::MetricShape shape_;
};
}  // namespace

SweepTable execute(const SweepSpec& spec, const ExecuteOptions& opt, RowColumns* rows) {
  ColumnSink sink(rows);
  return execute(spec, opt, sink);
}

SweepTable execute(const SweepSpec& spec, const ExecuteOptions& opt) {
  RowColumns c;
  SweepTable t = execute(spec, opt, &c);
  t.rows.reserve(c.size());
  for (std::size_t k = 0; k < c.size(); ++k) t.rows.push_back(row_of(c, k, t.shape()));
  return t;
}

void Merger::add(const SweepTable& s, RowColumns rows) {
  if (!any_) {
    head_ = s;
    head_.rows.clear();
    head_.shard = "1/1";
    any_ = true;
  }
  const SweepTable& m = head_;
  if (s.id != m.id)
    throw InputError("merge: shard " + s.shard + " belongs to another sweep (id " + s.id + ", the first is " + m.id + ")");
  if (s.total != m.total || s.joints != m.joints || s.contact != m.contact || s.paths != m.paths || s.seeds != m.seeds || s.margin != m.margin)
    throw InputError("merge: shard " + s.shard + " has the sweep's id but not its total_runs, joints, paths or seeds "
                     "(a file that racsim did not write so)");
  append_rows(rows_, std::move(rows));
}

SweepTable Merger::finish(RowColumns* rows, std::vector<std::size_t>* missing) {
  if (!any_) throw InputError("merge: no shards given");
  RowColumns& c = rows_;
  const SweepTable& m = head_;
  // In index order (a run in two shards: in the order of the shards), each run once.
  std::vector<std::size_t> order(c.size());
  for (std::size_t k = 0; k < order.size(); ++k) order[k] = k;
  std::stable_sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) { return c.index[a] < c.index[b]; });
  std::vector<std::size_t> keep;
  keep.reserve(order.size());
  for (const auto k : order) {
    if (!keep.empty() && c.index[keep.back()] == c.index[k]) {
      if (csv_line(row_of(c, keep.back(), m.shape()), m.shape(), m.margin) != csv_line(row_of(c, k, m.shape()), m.shape(), m.margin))
        throw InputError("merge: run " + std::to_string(c.index[k]) + " appears in two shards with different results");
      continue;
    }
    keep.push_back(k);
  }
  order.clear();
  order.shrink_to_fit();
  select_rows(c, keep);
  if (missing) {
    missing->clear();
    std::size_t k = 0;
    for (std::size_t i = 0; i < m.total; ++i) {
      if (k < c.size() && c.index[k] == i) ++k;
      else missing->push_back(i);
    }
  }
  *rows = std::move(c);
  c = RowColumns{};
  return m;
}

SweepTable merge_tables(const std::vector<SweepTable>& shards, std::vector<std::size_t>* missing) {
  Merger merger;
  for (const auto& s : shards) merger.add(s, columns_of(s));
  RowColumns c;
  SweepTable m = merger.finish(&c, missing);
  m.rows.reserve(c.size());
  for (std::size_t k = 0; k < c.size(); ++k) m.rows.push_back(row_of(c, k, m.shape()));
  return m;
}

}  // namespace racsim::sweep
