// racsim sweep SCENARIO --grid ...: a grid of variations on the worker pool; its summary (HDF5 + CSV).
#include <cmath>
#include <iostream>

#include "commands.h"
#include "common.h"
#include "racsim/core/error.h"
#include "racsim/core/strings.h"
#include "racsim/io/output_file.h"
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

Quote lin(...) and log(...): the shell reads parentheses. Every run is a full
racsim run (summary only; --keep-runs DIR keeps each run's
HDF5) with its own seed splitmix64(seed + index). The summary is SWEEP.h5 and
SWEEP.csv: swept values, status (completed, diverged, failed, timed_out),
divergence time and reason, metrics, seed, wall time.

--seeds N runs every point with N seeds (run i: point i / N, member i mod N,
seed splitmix64(seed + member), the same at every point); SWEEP.h5 then has
/points: per point P(diverged), its Wilson 95 % interval, metric quantiles.
)";

}  // namespace

int cmd_sweep(const std::vector<std::string>& args) {
  SweepArgs a;
  std::string out, shard = "1/1", keep, max_checks;
  bool resume = false, dry_run = false, margin = false;
  po::options_description desc("sweep options");
  desc.add_options()("output,o", po::value(&out), "summary HDF5 file (and .csv beside it); required")(
      "shard", po::value(&shard), "run shard i of N (i/N): the runs with index mod N = i - 1")(
      "resume", po::bool_switch(&resume), "keep the finished runs of -o (or its journal) and run the rest")(
      "keep-runs", po::value(&keep), "write every run's HDF5 file into this folder")(
      "dry-run", po::bool_switch(&dry_run), "check every point and the outputs, run nothing")(
      "max-checks", po::value(&max_checks), "with --dry-run: refuse to check more points (default 100000)")(
      "margin", po::bool_switch(&margin),
      "also analyse every run (racsim analyze's defaults, noise-free): its lambda_star (1/s; the margin is "
      "-lambda_star), resolution (1/s) and frozen rho_max become columns (about 26 times a run's cost)");
  add_sweep_options(desc, a, true);
  if (!parse(args, desc, "sweep SCENARIO --grid PATH=VALUES... -o SWEEP.h5 [options]", kSweepExamples, true, a.c))
    return kOk;
  if (out.empty()) throw InputError("sweep: -o SWEEP.h5 is required (see racsim sweep --help)");
  if (a.grids.empty() && a.zips.empty()) throw InputError("sweep: give at least one --grid or --zip");
  refuse_stdout(out, "the sweep's summary (HDF5 and CSV)");
  sweep::SweepSpec spec = make_spec(a);
  spec.keep_runs_dir = keep;
  spec.limits = a.limits.limits(!keep.empty());
  spec.margin = margin;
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
    if (!a.quiet) std::cout << mine.size() << " of " << sweep::run_count(spec) << " runs checked: valid -> would write " << out << "\n";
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
  const sweep::SweepTable t = sweep::execute(spec, eo);
  if (!keep.empty()) io::remove_stale_temps(keep);  // of runs killed for their timeout
  write_summary(target, csv, t);
  if (!a.quiet) print_counts(t, out);
  return runs_failed(t, out);
}

}  // namespace racsim::app
