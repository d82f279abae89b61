// racsim bound SCENARIO --param PATH --lo A --hi B: the critical value of a key by bisection
// (measured), and with --predict by the loop's stability analysis; its table as CSV.
#include <malloc.h>

#include <cmath>
#include <iostream>
#include <optional>
#include <sstream>
#include <tuple>

#include "commands.h"
#include "common.h"
#include "json.h"
#include "racsim/analysis/analyze.h"
#include "racsim/core/error.h"
#include "racsim/core/strings.h"
#include "racsim/io/output_file.h"
#include "racsim/io/scenario_yaml.h"
#include "racsim/sweep/bound.h"
#include "racsim/sweep/predict.h"
#include "racsim/sweep/sweep.h"

namespace racsim::app {

namespace {

const char* kBoundExamples = R"(
examples:
  racsim bound S.yaml --param controller.adaptation.P --lo 1 --hi 100 --log
  racsim bound S.yaml --param controller.adaptation.P --lo 1 --hi 1000 --log \
      --grid controller.tasks.feedforward.period=0.002,0.004,0.01,0.02 -o crit.csv
  racsim bound S.yaml --param noise.q --param noise.qd --lo 1e-5 --hi 1e-1 --log --drift-max 0.05
  racsim bound S.yaml --param noise.q --param noise.qd --lo 1e-5 --hi 1e-2 --log --seeds 100 --probability 0.1

Bounded: the run completes (and its drift stays below --drift-max). The
critical value is bracketed to --rtol (relative) by bisection. With --seeds N
--probability p, every value runs the same N seeds and the search is for where
the fraction unbounded crosses p, beside two more bisections on the ends of its
Wilson 95 % interval: the critical value's interval (docs/bounds.md).
)";


}  // namespace

int cmd_bound(const std::vector<std::string>& args) {
  SweepArgs a;
  sweep::BoundSpec b;
  std::string out;
  bool json = false;
  double drift_max = NAN, saturated_max = NAN, probability = NAN;  // NaN: not given
  po::options_description desc("bound options");
  desc.add_options()("param", po::value(&b.params)->composing(),
                     "the scenario key searched (required; repeat it to set several keys to the value)")(
      "lo", po::value(&b.lo), "lower end of the search")("hi", po::value(&b.hi), "upper end of the search")(
      "log", po::bool_switch(&b.log), "bisect in log (lo, hi > 0)")("rtol", po::value(&b.rtol),
                                                                   "relative width of the final bracket (0.01)")(
      "drift-max", po::value(&drift_max), "a run whose drift metric exceeds this counts as unbounded")(
      "saturated-max", po::value(&saturated_max),
      "a run whose input is clipped more than this fraction of the time counts as unbounded")(
      "probability", po::value(&probability),
      "with --seeds N: search where P(unbounded) over the N seeds crosses this, with its 95 % interval")(
      "output,o", po::value(&out), "write the result as CSV (- for standard output)")(
      "max-bisections", po::value(&b.max_bisections), "rounds of bisection at most (default 200)")(
      "json", po::bool_switch(&json), "print the result of every point as one line of JSON");
  std::string predict;
  bool predict_only = false;
  analysis::AnalyzeOptions predict_opt;
  double u_max = NAN, u_ratio = NAN, du_max = NAN, hf_max = NAN, hf_ratio = NAN, losses_max = NAN;
  po::options_description onset("onset of instability (docs/analysis.md)");
  onset.add_options()("u-max", po::value(&u_max), "a run whose max |u_i| exceeds this (N*m) counts as unbounded")(
      "du-max", po::value(&du_max),
      "a run whose applied u_i changes by more than this (N*m) from one instant to the next counts as unbounded "
      "(limits.du_max: the input's high-frequency content)")(
      "u-ratio", po::value(&u_ratio),
      "a run whose max |u_i| exceeds this many times that of the point's run at --lo (the stable end) counts as "
      "unbounded: the onset of bursts, not the runaway")(
      "hf-max", po::value(&hf_max),
      "a run whose input's high-frequency power (the metric hf_u: the power of u's change between instants, "
      "(N*m)^2/s, its largest joint) exceeds this counts as unbounded")(
      "hf-ratio", po::value(&hf_ratio),
      "a run whose hf_u exceeds this many times that of the point's run at --lo (the stable end) counts as unbounded")(
      "losses-max", po::value(&losses_max),
      "a run whose tool loses contact more than this many times (the metric contact_losses; a plant with an "
      "environment) counts as unbounded: a force loop's onset of bouncing");
  desc.add(onset);
  po::options_description pred("predicted critical values (docs/analysis.md)");
  pred.add_options()("predict", po::value(&predict)->implicit_value("lyapunov"),
                     "also search the value by the loop's stability analysis: lyapunov (the largest non-neutral "
                     "exponent crosses 0; the default) or frozen (the frozen-time spectral radius first reaches 1)")(
      "predict-only", po::bool_switch(&predict_only), "the predicted value only (no nonlinear bisection)")(
      "neutral-tol", po::value(&predict_opt.neutral_tol),
      "with --predict: |exponent| (1/s) under which an estimate direction is neutral (default 0.2)");
  desc.add(pred);
  add_sweep_options(desc, a, false);
  if (!parse(args, desc, "bound SCENARIO --param PATH --lo A --hi B [options]", kBoundExamples, true, a.c)) return kOk;
  if (predict_only && predict.empty()) predict = "lyapunov";
  std::optional<sweep::PredictCriterion> criterion;
  if (!predict.empty()) {
    try {
      criterion = sweep::predict_criterion(predict);
    } catch (const std::invalid_argument& e) {
      throw InputError(std::string("bound: --predict: ") + e.what());
    }
  }
  if (!(predict_opt.neutral_tol >= 0) || !std::isfinite(predict_opt.neutral_tol))
    throw InputError("bound: --neutral-tol: expected a finite number >= 0 (1/s)");
  if (b.params.empty()) throw InputError("bound: --param PATH is required");
  if (!(b.hi > b.lo)) throw InputError("bound: expected --hi > --lo");
  if (b.log && !(b.lo > 0)) throw InputError("bound: --log needs --lo > 0");
  refuse_twice("--param", b.params);
  if (!(b.rtol > 0)) throw InputError("bound: --rtol must be positive");
  if (b.rtol < 1e-12) throw InputError("--rtol " + format_number(b.rtol) + ": expected at least 1e-12 (relative)");
  if (b.max_bisections < 1 || b.max_bisections > 10000)
    throw InputError("--max-bisections " + std::to_string(b.max_bisections) + ": expected 1 to 10000");
  std::string target;
  const bool to_stdout = out == "-";  // the CSV on standard output, the per-point lines on standard error
  refuse_json_with_stdout(json, "-o", out);
  const bool text = !a.quiet && !json;  // the per-point lines
  b.sweep = make_spec(a);
  if (!out.empty() && !to_stdout) target = output_for("-o", out, inputs_of(b.sweep));
  if (drift_max < 0) throw InputError("bound: --drift-max must be >= 0, found " + format_number(drift_max));
  if (saturated_max < 0 || saturated_max > 1)
    throw InputError("bound: --saturated-max is a fraction in [0, 1], found " + format_number(saturated_max));
  if (!std::isnan(probability) || b.sweep.seeds) {
    if (!b.sweep.seeds) throw InputError("bound: --probability goes with --seeds N (the members it is measured over)");
    if (std::isnan(probability))
      throw InputError("bound: --seeds needs --probability p: the divergence probability whose crossing is searched");
    if (!(probability > 0 && probability < 1))
      throw InputError("bound: --probability is in (0, 1), found " + format_number(probability));
    b.probability = probability;
  }
  if (!std::isnan(drift_max)) b.drift_max = drift_max;
  if (!std::isnan(saturated_max)) b.saturated_max = saturated_max;
  for (const auto& [flag, value, floor, target] :
       {std::tuple{"--u-max", u_max, 0.0, &b.u_max}, std::tuple{"--u-ratio", u_ratio, 1.0, &b.u_ratio},
        std::tuple{"--hf-max", hf_max, 0.0, &b.hf_max}, std::tuple{"--hf-ratio", hf_ratio, 1.0, &b.hf_ratio}}) {
    if (std::isnan(value)) continue;
    if (!(value > floor && std::isfinite(value)))
      throw InputError(std::string("bound: ") + flag + " must be a finite number > " + format_number(floor) + ", found " +
                       format_number(value));
    if (b.probability) throw InputError(std::string("bound: ") + flag + " does not go with --seeds (yet)");
    *target = value;
  }
  if (!std::isnan(losses_max)) {
    if (!(losses_max >= 0 && std::isfinite(losses_max)))
      throw InputError("bound: --losses-max must be a finite number >= 0, found " + format_number(losses_max));
    if (!sweep::scenario_of(b.sweep, 0).environment)
      throw InputError("bound: --losses-max counts contact losses: the scenario has no environment to touch");
    b.losses_max = losses_max;
  }
  // --du-max acts on the measured runs only (a limit would stop the analysis's nominal run).
  sweep::BoundSpec measured = b;
  if (!std::isnan(du_max)) {
    if (!(du_max > 0 && std::isfinite(du_max)))
      throw InputError("bound: --du-max must be a finite number > 0 (N*m), found " + format_number(du_max));
    measured.sweep.sets.push_back("limits.du_max=" + format_number(du_max));
  }
  b.sweep.limits = a.limits.limits(false);
  if (const std::string w = sweep::validate(b.sweep, sweep::shard_indices(sweep::run_count(b.sweep), 1, 1)); !w.empty())
    std::cerr << "racsim: warning: " << w << "\n";
  for (const double end : {b.lo, b.hi}) {  // the searched key must be valid at both ends
    sweep::SweepSpec ends = b.sweep;
    for (const auto& p : b.params) ends.sets.push_back(p + "=" + format_number(end));
    sweep::validate(ends, {0});
  }
  sweep::PoolOptions pool;
  pool.jobs = jobs_or_cores(a);
  pool.timeout = a.timeout;
  if (criterion && b.probability) throw InputError("bound: --predict analyses the noise-free loop: it does not go with --seeds");
  std::vector<sweep::BoundRow> rows;
  if (!predict_only) rows = sweep::find_bounds(measured, pool);
  else
    for (std::size_t i = 0; i < b.sweep.grid.size(); ++i) {
      sweep::BoundRow r;
      r.index = i;
      r.values = b.sweep.grid.values(i);
      r.note = "not measured (--predict-only)";
      rows.push_back(r);
    }
  std::vector<sweep::PredictRow> predicted;
  if (criterion) {
    mallopt(M_MMAP_THRESHOLD, 64 << 20);  // as analyze: the analyses' n x n matrices on the heap
    predicted = sweep::predict_bounds(b, *criterion, predict_opt, pool.jobs);
  }
  std::ostringstream csv;
  csv << "index";
  for (const auto& ax : b.sweep.grid.axes()) csv << "," << ax.path;
  csv << ",grid_units,param,param_units,critical,bounded,unbounded,rising,runs,failed,note";
  if (b.probability) csv << ",probability,seeds,critical_lo,critical_hi";
  if (criterion) csv << ",predict_criterion,predicted,predicted_stable,predicted_unstable,predicted_margin_lo,predicted_margin_hi,predicted_analyses,predicted_plant_steps";
  csv << "\n";
  std::vector<std::string> param_units;  // one per searched key (noise.q rad, noise.qd rad/s)
  for (const auto& k : b.params) param_units.push_back(io::key_unit(k));
  const std::string searched = join(b.params, ";"), searched_units = join(param_units, ";");
  std::vector<std::string> axis_units;  // the grid keys' units, as the schema has them ("" for a gain)
  for (const auto& ax : b.sweep.grid.axes()) axis_units.push_back(io::key_unit(ax.path));
  std::string grid_units = join(axis_units, ";");
  for (char& ch : grid_units)
    if (ch == ',') ch = ';';
  for (const auto& r : rows) {
    csv << r.index;
    for (const auto& v : r.values) csv << "," << v;
    auto n = [](double x) { return std::isnan(x) ? std::string() : format_number(x); };
    std::string note = r.note;
    for (char& ch : note)
      if (ch == ',' || ch == '"') ch = ';';
    csv << "," << grid_units << "," << searched << "," << searched_units << "," << n(r.critical) << "," << n(r.bounded) << "," << n(r.unbounded) << "," << (r.rising ? 1 : 0) << ","
        << r.runs << "," << r.failed << "," << note;
    if (b.probability)
      csv << "," << format_number(*b.probability) << "," << b.sweep.seeds << "," << n(r.critical_lo) << "," << n(r.critical_hi);
    const sweep::PredictRow* pr = criterion ? &predicted[r.index] : nullptr;
    auto m = [&](double x) { return std::isinf(x) ? std::string(x > 0 ? "inf" : "-inf") : n(x); };
    if (pr)
      csv << "," << sweep::predict_criterion_name(*criterion) << "," << n(pr->critical) << "," << n(pr->stable) << ","
          << n(pr->unstable) << "," << m(pr->margin_lo) << "," << m(pr->margin_hi) << "," << pr->analyses << ","
          << pr->plant_steps;
    csv << "\n";
    if (text && pr)
      (to_stdout ? std::cerr : std::cout) << (r.values.empty() ? std::string() : join(r.values, " ") + ": ")
                                           << join(b.params, ", ") << " predicted ("
                                           << sweep::predict_criterion_name(*criterion) << ") "
                                           << (std::isnan(pr->critical)
                                                   ? std::string("none (") + pr->note + ")"
                                                   : format_short(pr->critical, 6) + "  (stable at " +
                                                         format_short(pr->stable, 6) + ", unstable at " +
                                                         format_short(pr->unstable, 6) + ", " +
                                                         std::to_string(pr->analyses) + " analyses, " +
                                                         std::to_string(pr->plant_steps) + " plant steps)")
                                           << "\n";
    if (text && !predict_only) {
      const auto end = [](double x) { return std::isnan(x) ? std::string("beyond the range") : format_short(x, 6); };
      const std::string over =
          b.probability ? "P(unbounded) over " + std::to_string(b.sweep.seeds) + " seeds crosses " +
                              format_number(*b.probability) + " at "
                        : std::string();
      (to_stdout ? std::cerr : std::cout) << (r.values.empty() ? std::string() : join(r.values, " ") + ": ") << join(b.params, ", ") << " critical "
                << (std::isnan(r.critical) ? std::string("none (") + r.note + ")"
                    : b.probability ? over + format_short(r.critical, 6) + "  (95 % interval [" + end(r.critical_lo) +
                                          ", " + end(r.critical_hi) + "], " + std::to_string(r.runs) + " runs)"
                                           : format_short(r.critical, 6) + "  (bounded at " + format_short(r.bounded, 6) +
                                                 ", unbounded at " + format_short(r.unbounded, 6) + ", " +
                                                 std::to_string(r.runs) + " runs)")
                << "\n";
    }
  }
  if (!target.empty()) io::write_file_atomically(target, csv.str());
  if (to_stdout) std::cout << csv.str() << std::flush;
  if (json)
    std::cout << json::bound(b, rows, predicted, criterion ? sweep::predict_criterion_name(*criterion) : nullptr,
                             !predict_only, out)
              << "\n";
  int failed = 0;
  for (const auto& r : rows) failed += r.failed;
  if (failed > 0) {
    std::cerr << "racsim: " << failed << " run(s) failed or timed out and were counted unbounded: the critical "
                 "values next to them are suspect (column failed): exit status 5\n";
    return kRunsFailed;
  }
  return kOk;
}

}  // namespace racsim::app
