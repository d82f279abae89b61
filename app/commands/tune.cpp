// racsim tune SCENARIO --param PATH=log(a,b)... -o TUNE.h5: CMA-ES over a performance index,
// each generation on the worker pool (docs/design.md).
#include <unistd.h>

#include <cmath>
#include <cstdio>
#include <functional>
#include <iostream>
#include <memory>

#include "commands.h"
#include "common.h"
#include "json.h"
#include "racsim/core/error.h"
#include "racsim/core/strings.h"
#include "racsim/design/tune.h"
#include "racsim/io/output_file.h"
#include "racsim/sweep/sweep.h"

namespace racsim::app {

namespace {

const char* kTuneExamples = R"(
examples:
  racsim tune S.yaml --param 'controller.lambda=log(1,100)' --param 'controller.feedback.K1=log(10,1000)' \
      --objective rms_e -o tuned.h5 --write-scenario tuned.yaml
  racsim tune S.yaml --param ... --objective quadratic --Q 1 --R 1e-6 --saturated-max 0.01 \
      --seeds 20 --aggregate worst -o tuned.h5
  racsim tune S.yaml --param ... -o tuned.h5 --resume     # after an interruption: the same result

Each point is evaluated by --seeds K runs, member k with seed splitmix64(seed + k)
(the seeds of a sweep's runs 0..K-1); a point is feasible when its runs complete
and meet --saturated-max and --drift-max (worst case or mean over the seeds,
--aggregate). CMA-ES on the unit cube of the keys (log-scaled for log(a,b));
each generation's points x seeds run in parallel. Objective terms: max_abs_e,
rms_e, max_abs_u, rms_u, quadratic (sum of Q_i int e_i^2 dt + R_i int u_i^2 dt),
weighted: '0.5*max_abs_e + rms_e'. docs/design.md.
)";

/// The tune's progress line: runs of the generation, points, best so far, ETA.
std::function<void(const design::TuneProgress&)> tune_progress_printer(bool quiet) {
  if (quiet || !::isatty(2)) return {};
  auto last = std::make_shared<double>(-1);
  return [last](const design::TuneProgress& p) {
    const bool batch_done = p.batch.done == p.batch.total;
    if (p.elapsed - *last < 0.2 && !batch_done) return;
    *last = p.elapsed;
    char eta[64] = "";  // none before the first point is scored (it would say 0 s), nor at the end
    if (p.evals_done && p.evals_done < p.max_evals)
      std::snprintf(eta, sizeof eta, ", ETA <= %.0f s",
                    p.elapsed / static_cast<double>(p.evals_done) *
                        static_cast<double>(p.max_evals - p.evals_done));
    std::fprintf(stderr, "\rtune generation %d: %zu/%zu runs done, %zu running, %zu diverged, %zu failed; %zu/%zu points, best %s, %.1f s%s   ",
                 p.generation, p.batch.done, p.batch.total, p.batch.running, p.batch.diverged, p.batch.failed,
                 p.evals_done, p.max_evals, std::isnan(p.best) ? "none yet" : format_short(p.best, 5).c_str(), p.elapsed,
                 eta);
  };
}

}  // namespace

int cmd_tune(const std::vector<std::string>& args) {
  SweepArgs a;
  design::TuneSpec t;
  std::vector<std::string> params;
  std::string out, write_scenario, objective = "rms_e", q, r, aggregate = "worst", start = "scenario", opt_seed;
  double drift_max = HUGE_VAL, saturated_max = HUGE_VAL;  // infinite: no constraint
  bool resume = false, json = false;
  po::options_description desc("tune options");
  desc.add_options()("param", po::value(&params)->composing(),
                     "a tuned key and its range: PATH=lin(a,b) or PATH=log(a,b) (repeatable; required)")(
      "objective", po::value(&objective), "the index minimized (default rms_e; see below)")(
      "Q", po::value(&q), "quadratic: Q, diagonal (one value or one per joint; default 1)")(
      "R", po::value(&r), "quadratic: R, diagonal (one value or one per joint; default 0)")(
      "saturated-max", po::value(&saturated_max), "constraint: input clipped at most this fraction of the time")(
      "drift-max", po::value(&drift_max), "constraint: drift metric at most this (|x_bar| per s)")(
      "seeds", po::value(&t.seeds), "runs per point, seeds splitmix64(seed + k) (default 1)")(
      "aggregate", po::value(&aggregate), "over the seeds: worst or mean (default worst)")(
      "max-evals", po::value(&t.max_evals), "points evaluated, rounded up to whole generations (default 200)")(
      "popsize", po::value(&t.popsize), "CMA-ES population per generation (default 4 + 3 ln d)")(
      "sigma0", po::value(&t.sigma0), "CMA-ES initial step in the unit cube (default 0.3)")(
      "xtol", po::value(&t.xtol), "stop when the search's standard deviations are below this (unit cube; 1e-3)")(
      "opt-seed", po::value(&opt_seed), "CMA-ES's sampling seed (default 1)")(
      "start", po::value(&start), "the first mean: scenario (its values of the keys) or centre (default scenario)")(
      "output,o", po::value(&out), "HDF5 file of every evaluation and the best point (required)")(
      "write-scenario", po::value(&write_scenario), "write the scenario with the best point's values as YAML")(
      "resume", po::bool_switch(&resume), "replay the journal of an interrupted tune of -o, then go on")(
      "json", po::bool_switch(&json), "print the search's result and the best point as one line of JSON")(
      "max-runs", po::value(&a.max_runs), "refuse a search of more runs, generations x population x seeds (default 1000000)");
  add_limit_options(desc, a.limits, nullptr);
  add_pool_options(desc, a);
  if (!parse(args, desc, "tune SCENARIO --param PATH=log(a,b)... -o TUNE.h5 [options]", kTuneExamples, true, a.c))
    return kOk;
  if (out.empty()) throw InputError("tune: -o TUNE.h5 is required (see racsim tune --help)");
  if (params.empty()) throw InputError("tune: give at least one --param PATH=lin(a,b) or PATH=log(a,b)");
  refuse_stdout(out, "the tune's file");
  if (t.seeds < 1 || t.seeds > 100000) throw InputError("tune: --seeds must be 1 to 100000");
  if (t.max_evals < 1) throw InputError("tune: --max-evals must be >= 1");
  if (t.popsize < 0 || t.popsize == 1) throw InputError("tune: --popsize must be >= 2 (or 0: the default)");
  refuse_twice("--param", params);
  {  // the runs it may take, before anything is allocated: generations x population x seeds
    const double lambda = t.popsize ? t.popsize : 4 + std::floor(3 * std::log(static_cast<double>(params.size())));
    const double runs = std::ceil(t.max_evals / lambda) * lambda * t.seeds;
    const double cap = max_runs_of(a.max_runs);
    if (runs > cap)
      throw InputError("tune: --max-evals " + std::to_string(t.max_evals) + " in generations of " + format_number(lambda) +
                       " points x --seeds " + std::to_string(t.seeds) + " = " + format_short(runs, 3) +
                       " runs, more than the limit of " + format_number(cap) + " (raise it with --max-runs N)");
  }
  if (!(t.sigma0 > 0 && t.sigma0 <= 1)) throw InputError("tune: --sigma0 must be in (0, 1]");
  if (!(t.xtol > 0)) throw InputError("tune: --xtol must be positive");
  if (start != "scenario" && start != "centre" && start != "center")
    throw InputError("tune: --start " + start + ": expected scenario or centre");
  if (!(drift_max >= 0)) throw InputError("tune: --drift-max must be >= 0, found " + format_number(drift_max));
  if (!(saturated_max >= 0 && (saturated_max <= 1 || std::isinf(saturated_max))))
    throw InputError("tune: --saturated-max is a fraction in [0, 1], found " + format_number(saturated_max));
  if (std::isfinite(drift_max)) t.constraints.drift_max = drift_max;
  if (std::isfinite(saturated_max)) t.constraints.saturated_max = saturated_max;
  if (!opt_seed.empty()) t.opt_seed = parse_seed(opt_seed, "--opt-seed");
  t.objective = objective_of(objective, q, r);
  t.aggregate = design::parse_aggregate(aggregate);
  for (const auto& p : params) t.params.push_back(design::parse_param(p));
  t.base = make_spec(a);
  t.base.limits = a.limits.limits(false);
  if (start == "scenario") t.start = design::scenario_start(t);
  const std::vector<std::string> inputs = inputs_of(t.base);
  const std::string target = output_for("-o", out, inputs);
  std::string yaml_target;
  const bool yaml_to_stdout = write_scenario == "-";  // the YAML on standard output, the summary on standard error
  refuse_json_with_stdout(json, "--write-scenario", write_scenario);
  if (!write_scenario.empty() && !yaml_to_stdout) {
    yaml_target = output_for("--write-scenario", write_scenario, inputs);
    io::check_distinct({{"-o " + out, target}, {"--write-scenario " + write_scenario, yaml_target}});
  }
  design::TuneOptions o;
  o.out = target;
  o.resume = resume;
  o.pool.jobs = jobs_or_cores(a);
  o.pool.timeout = a.timeout;
  o.on_progress = tune_progress_printer(a.quiet);
  o.on_warning = [](const std::string& w) { std::cerr << "racsim: warning: " << w << "\n"; };
  const design::TuneResult res = design::tune(t, o);
  if (o.on_progress) std::fprintf(stderr, "\n");
  try {
    design::write_tune_h5(target, t, res);
    if (!yaml_target.empty()) io::write_file_atomically(yaml_target, design::tuned_scenario_yaml(t, res));
    if (yaml_to_stdout) std::cout << design::tuned_scenario_yaml(t, res) << std::flush;
  } catch (const OutputError& e) {
    throw OutputError(std::string(e.what()) + " (the finished runs are kept in " + sweep::journal_path(target) +
                      ": make room, then rerun with --resume)");
  }
  std::remove(sweep::journal_path(target).c_str());
  const auto& best = res.evals.at(res.best);
  std::size_t failed = 0;
  for (const auto& e : res.evals)
    for (const auto& m : e.members)
      failed += m.status == sweep::RunStatus::failed || m.status == sweep::RunStatus::timed_out;
  if (json) std::cout << json::tune(t, res, failed, out, write_scenario) << "\n";
  else if (!a.quiet) {
    std::ostream& os = yaml_to_stdout ? std::cerr : std::cout;
    os << res.evals.size() << " points, " << res.runs_run + res.runs_replayed << " runs ("
              << res.runs_replayed << " replayed from the journal), " << res.generations << " generations: "
              << res.stop_reason << "\n";
    os << "best (point " << best.point << "): "
              << (best.score.feasible ? "objective " + format_short(best.score.objective, 6)
                                      : "infeasible (" + best.score.reason + ")")
              << "  " << join(design::assignments(t, best.values), " ") << "  -> wrote " << out
              << (yaml_target.empty() ? std::string() : " and " + write_scenario) << "\n";
  }
  if (!best.score.feasible) std::cerr << "racsim: warning: no evaluated point is feasible\n";
  if (failed > 0) {
    std::cerr << "racsim: " << failed << " run(s) failed or timed out (counted infeasible): exit status 5\n";
    return kRunsFailed;
  }
  return kOk;
}

}  // namespace racsim::app
