// racsim sweep SCENARIO --grid ...: a grid of variations on the worker pool; its summary (HDF5 + CSV).
#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <iostream>

#include "commands.h"
#include "common.h"
#include "json.h"
#include "racsim/core/error.h"
#include "racsim/core/strings.h"
#include "racsim/io/output_file.h"
#include "racsim/io/scenario_yaml.h"
#include "racsim/sweep/sample.h"
#include "racsim/sweep/sweep.h"

namespace racsim::app {

namespace {

const char* kSweepExamples = R"(
examples:
  racsim sweep S.yaml --grid 'controller.adaptation.P=lin(5,40,8)' -o P.h5
  racsim sweep S.yaml --grid controller.tasks.feedforward.period=0.002,0.004,0.01 \
      --grid 'controller.adaptation.P=log(1,100,9)' -j 2 -o map.h5
  racsim sweep S.yaml --zip controller.feedback.K1=400,600 --zip controller.lambda=20,30 -o pairs.h5
  racsim sweep S.yaml --grid 'noise.q=log(1e-5,1e-2,7)' --shard 2/8 -o shard2.h5   # then: racsim merge
  racsim sweep S.yaml --grid ... -o big.h5 --resume        # finish an interrupted or partly failed sweep
  racsim sweep S.yaml --sample lhs 200 --range 'controller.feedback.K1=log(10,1000)' \
      --range 'controller.lambda=lin(1,20)' -o lhs.h5          # sampled, with a sensitivity ranking

Quote lin(...) and log(...): the shell reads parentheses. Every run is a full
racsim run (summary only; --keep-runs DIR keeps each run's
HDF5) with its own seed splitmix64(seed + index). The summary is SWEEP.h5 and
SWEEP.csv: swept values, status (completed, diverged, failed, timed_out),
divergence time and reason, metrics, seed, wall time.

--seeds N runs every point with N seeds (run i: point i / N, member i mod N,
seed splitmix64(seed + member), the same at every point); SWEEP.h5 then has
/points: per point P(diverged), its Wilson 95 % interval, metric quantiles.

--sample lhs|sobol|random N draws N points of the --range keys' box (seeded by
--seed, else the scenario's noise.seed: the same points every time) as one
zipped group, crossed with any --grid; after the runs it ranks the sampled keys
by the share of --sensitivity METRIC's variance each explains alone (the
correlation ratio, a first-order index: 0 nothing, 1 all).
)";

// The sampled keys and their sample, as the zipped group's --zip arguments ("PATH=v1,v2,...").
std::vector<std::string> sample_zips(const std::vector<sweep::SampleRange>& keys, sweep::SampleMethod m,
                                     std::size_t n, std::uint64_t seed, std::vector<std::vector<double>>* unit) {
  std::vector<std::string> zips;
  for (const auto& a : sweep::sample_axes(keys, m, n, seed, unit)) zips.push_back(a.path + "=" + join(a.values, ","));
  return zips;
}

// The first-order ranking of the sampled keys on one metric (its largest joint), one line.
std::string sensitivity_line(const sweep::SweepTable& t, const std::vector<sweep::SampleRange>& keys,
                             const std::vector<std::vector<double>>& unit, const std::string& metric) {
  std::vector<std::vector<double>> u;
  std::vector<double> y;
  for (const auto& r : t.rows) {
    double v = std::nan("");
    sim::for_each_metric(r.outcome.metrics, [&](const char* name, int width, bool, const char*, const double* x) {
      if (metric != name) return;
      v = x[0];
      for (int j = 1; j < width; ++j) v = std::max(v, x[j]);
    });
    u.push_back(unit[sweep::point_of(t, r) % unit.size()]);
    y.push_back(v);
  }
  const int bins = static_cast<int>(std::clamp<std::size_t>(unit.size() / 10, 2, 20));
  const auto eta = sweep::correlation_ratios(u, y, bins);
  std::vector<std::size_t> order(keys.size());
  for (std::size_t j = 0; j < order.size(); ++j) order[j] = j;
  std::stable_sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) {
    return (std::isnan(eta[b]) ? -1.0 : eta[b]) < (std::isnan(eta[a]) ? -1.0 : eta[a]);
  });
  std::string line = "sensitivity of " + metric + " (largest joint), first order (correlation ratio, " +
                     std::to_string(bins) + " cells):";
  for (std::size_t j : order) line += " " + keys[j].path + " " + (std::isnan(eta[j]) ? "n/a" : format_short(eta[j], 3));
  return line;
}

/// --shard slurm: this task's shard of a Slurm job array, from what Slurm sets in each task:
/// shard (SLURM_ARRAY_TASK_ID - SLURM_ARRAY_TASK_MIN) / step + 1 of SLURM_ARRAY_TASK_COUNT, with
/// the step SLURM_ARRAY_TASK_STEP (1 when unset). An array that is no evenly spaced range
/// (--array 1,3,8: SLURM_ARRAY_TASK_MAX tells) has no such numbering, and is refused.
std::string slurm_shard() {
  auto get = [](const char* name, bool required) -> long {
    const char* v = std::getenv(name);
    if (!v || !*v) {
      if (!required) return -1;
      throw InputError(std::string("--shard slurm: ") + name + " is not set (SLURM_ARRAY_TASK_ID, SLURM_ARRAY_TASK_MIN "
                       "and SLURM_ARRAY_TASK_COUNT are, in a task of a job array: sbatch --array; elsewhere give "
                       "--shard i/N)");
    }
    const std::string s = v;
    if (s.size() > 9 || s.find_first_not_of("0123456789") != std::string::npos)
      throw InputError(std::string("--shard slurm: ") + name + "=" + s + ": expected a whole number");
    return std::stol(s);
  };
  const long id = get("SLURM_ARRAY_TASK_ID", true), min = get("SLURM_ARRAY_TASK_MIN", true),
             count = get("SLURM_ARRAY_TASK_COUNT", true), max = get("SLURM_ARRAY_TASK_MAX", false);
  long step = get("SLURM_ARRAY_TASK_STEP", false);
  if (step < 1) step = 1;
  const std::string task = "SLURM_ARRAY_TASK_ID=" + std::to_string(id) + ", _MIN=" + std::to_string(min) +
                           ", _COUNT=" + std::to_string(count) +
                           (max >= 0 ? ", _MAX=" + std::to_string(max) : std::string()) + ", step " + std::to_string(step);
  if (count < 1 || id < min || (id - min) % step != 0 || (id - min) / step >= count ||
      (max >= 0 && min + (count - 1) * step != max))
    throw InputError("--shard slurm: " + task + ": not a task of an evenly spaced array (--array A-B or A-B:S); "
                     "give --shard i/N (scripts/slurm_sweep.sh numbers the tasks of any array)");
  return std::to_string((id - min) / step + 1) + "/" + std::to_string(count);
}

}  // namespace

int cmd_sweep(const std::vector<std::string>& args) {
  SweepArgs a;
  std::string out, shard = "1/1", keep, max_checks;
  bool resume = false, dry_run = false, margin = false, json = false;
  std::vector<std::string> sample, ranges;
  std::string sensitivity = "max_abs_e";
  po::options_description desc("sweep options");
  desc.add_options()("output,o", po::value(&out), "summary HDF5 file (and .csv beside it); required")(
      "shard", po::value(&shard), "run shard i of N (i/N): the runs with index mod N = i - 1; slurm: the shard of "
                                  "this task of a Slurm job array (SLURM_ARRAY_TASK_ID, _MIN, _COUNT)")(
      "resume", po::bool_switch(&resume), "keep the finished runs of -o (or its journal) and run the rest")(
      "keep-runs", po::value(&keep), "write every run's HDF5 file into this folder")(
      "dry-run", po::bool_switch(&dry_run), "check every point and the outputs, run nothing")(
      "max-checks", po::value(&max_checks), "with --dry-run: refuse to check more points (default 100000)")(
      "margin", po::bool_switch(&margin),
      "also analyse every run (racsim analyze's defaults, noise-free): its lambda_star (1/s; the margin is "
      "-lambda_star), resolution (1/s) and frozen rho_max become columns (about 26 times a run's cost)")(
      "json", po::bool_switch(&json), "print the counts and the outputs as one line of JSON")(
      "sample", po::value(&sample)->multitoken(), "METHOD N: N points of the --range keys' box, METHOD lhs, sobol or "
                                                  "random (seeded: --seed, else the scenario's)")(
      "range", po::value(&ranges)->composing(), "PATH=lin(a,b) or PATH=log(a,b): a key --sample draws (repeatable)")(
      "sensitivity", po::value(&sensitivity), "with --sample: the metric the keys are ranked on (default max_abs_e)");
  add_sweep_options(desc, a, true);
  if (!parse(args, desc, "sweep SCENARIO --grid PATH=VALUES... -o SWEEP.h5 [options]", kSweepExamples, true, a.c))
    return kOk;
  if (out.empty()) throw InputError("sweep: -o SWEEP.h5 is required (see racsim sweep --help)");
  std::vector<sweep::SampleRange> keys;
  sweep::SampleMethod method = sweep::SampleMethod::lhs;
  std::size_t samples = 0;
  if (!sample.empty() || !ranges.empty()) {
    if (sample.size() != 2) throw InputError("sweep: --sample: expected METHOD N, e.g. --sample lhs 200");
    if (ranges.empty()) throw InputError("sweep: --sample: give the keys it draws with --range PATH=lin(a,b) or PATH=log(a,b)");
    if (!a.zips.empty()) throw InputError("sweep: --sample with --zip: the sample is the zipped group (give other keys as --grid)");
    method = sweep::parse_sample_method(sample[0]);
    const double n = parse_amount("--sample " + sample[0], sample[1], false);
    if (n > max_runs_of(a.max_runs))
      throw InputError("sweep: --sample " + sample[1] + ": more than the " + format_number(max_runs_of(a.max_runs)) +
                       " runs of --max-runs");
    samples = static_cast<std::size_t>(n);
    std::vector<std::string> metrics;
    const sim::Metrics shape(1, true);  // the contact's too (checked against the scenario below)
    sim::for_each_metric(shape, [&](const char* name, int, bool, const char*, const double*) { metrics.push_back(name); });
    if (std::find(metrics.begin(), metrics.end(), sensitivity) == metrics.end()) {
      std::string msg = "sweep: --sensitivity " + sensitivity + ": not a run metric (" + join(metrics, ", ") + ")";
      if (const std::string close = closest_match(sensitivity, metrics); !close.empty()) msg += "; did you mean \"" + close + "\"?";
      throw InputError(msg);
    }
    for (const auto& r : ranges) {
      keys.push_back(sweep::parse_range(r));
      for (std::size_t j = 0; j + 1 < keys.size(); ++j)
        if (keys[j].path == keys.back().path) throw InputError("sweep: --range " + keys.back().path + ": given twice");
    }
  }
  if (a.grids.empty() && a.zips.empty() && keys.empty())
    throw InputError("sweep: give at least one --grid, --zip or --sample");
  refuse_stdout(out, "the sweep's summary (HDF5 and CSV)");
  std::vector<std::vector<double>> unit;  // the sample's points in [0, 1)^d
  if (!keys.empty()) {
    std::string source;
    io::LoadOptions o;
    o.sets = a.c.sets;
    const std::uint64_t seed = !a.c.seed.empty() ? parse_seed(a.c.seed)
                                                 : io::load_scenario_text(scenario_text(a.c, &source), source, o).noise.seed;
    a.zips = sample_zips(keys, method, samples, seed, &unit);
  }
  sweep::SweepSpec spec = make_spec(a);
  if (samples > 0 &&
      std::find(std::begin(sim::kContactMetrics), std::end(sim::kContactMetrics), sensitivity) !=
          std::end(sim::kContactMetrics) &&
      !sweep::scenario_of(spec, 0).environment)
    throw InputError("sweep: --sensitivity " + sensitivity + ": a contact metric, and the scenario has no environment");
  spec.keep_runs_dir = keep;
  spec.limits = a.limits.limits(!keep.empty());
  spec.margin = margin;
  if (shard == "slurm") {
    shard = slurm_shard();
    if (!a.quiet) std::cerr << "racsim: --shard slurm: shard " << shard << "\n";
  }
  const auto [shard_i, shard_n] = sweep::parse_shard(shard);
  const int jobs = jobs_or_cores(a);
  const std::vector<std::string> inputs = inputs_of(spec);
  const std::string target = output_for("-o", out, inputs), csv = output_for("-o", csv_path_of(out), inputs);
  io::check_distinct({{"-o " + out, target}, {"its CSV " + csv_path_of(out), csv}});
  if (!keep.empty()) check_keep_runs(keep, target, csv);
  if (dry_run) {  // what execute() checks before its first run, on every core
    // A check loads the point's scenario (about 0.3 ms): a limit answers at once where a 10^6-point
    // dry run would take minutes.
    const double limit = max_checks.empty() ? 1e5 : parse_amount("--max-checks", max_checks, false);
    const double points = std::ceil(static_cast<double>(sweep::run_count(spec)) / shard_n);
    if (points > limit)
      throw InputError("--dry-run: " + format_short(points, 3) + " points to check, more than the limit of " +
                       format_number(limit) + " (raise it with --max-checks N; a check takes about 0.3 ms per point)");
    const auto mine = sweep::shard_indices(sweep::run_count(spec), shard_i, shard_n);
    if (const std::string w = sweep::validate(spec, mine, jobs); !w.empty()) std::cerr << "racsim: warning: " << w << "\n";
    if (json) std::cout << json::dry_run(mine.size(), sweep::run_count(spec), shard, out) << "\n";
    else if (!a.quiet) std::cout << mine.size() << " of " << sweep::run_count(spec) << " runs checked: valid -> would write " << out << "\n";
    return kOk;
  }
  if (!keep.empty()) prepare_keep_runs(keep);  // every check done: now the folder
  sweep::ExecuteOptions eo;
  eo.out = target;
  eo.shard_i = shard_i;
  eo.shard_n = shard_n;
  eo.resume = resume;
  eo.pool.jobs = jobs;
  eo.pool.timeout = a.timeout;
  eo.pool.on_progress = progress_printer(a.quiet, "sweep");
  eo.on_warning = [](const std::string& w) { std::cerr << "racsim: warning: " << w << "\n"; };
  // The summary written as the rows come, a block at a time: memory flat in the runs (docs/scale.md).
  sweep::SummaryWriter summary(target, csv);
  sweep::SweepTable t = sweep::execute(spec, eo, summary);
  if (!keep.empty()) io::remove_stale_temps(keep);  // of runs killed for their timeout
  finish_summary(summary, target, csv, t);
  const sweep::Tally y = summary.tally();
  if (json) std::cout << json::sweep(t, y, out, csv_path_of(out)) << "\n";
  else if (!a.quiet) print_counts(t, y, out);
  if (!keys.empty() && !json && !a.quiet && y.rows == t.total) {
    t = sweep::read_table_h5(target, t.total);  // its rows, read back
    std::cout << sensitivity_line(t, keys, unit, sensitivity) << "\n";
  }
  return runs_failed(y, out);
}

}  // namespace racsim::app
