// racsim ablate SCENARIO: remove each compensator block in turn, then eliminate greedily
// (docs/design.md); the table printed, and as CSV with -o.
#include <cmath>
#include <iostream>

#include "commands.h"
#include "common.h"
#include "json.h"
#include "racsim/core/error.h"
#include "racsim/core/strings.h"
#include "racsim/design/ablate.h"
#include "racsim/io/output_file.h"

namespace racsim::app {

namespace {

const char* kAblateExamples = R"(
examples:
  racsim ablate scenarios/thesis/ch4_present_P50.yaml -o ablate.csv
  racsim ablate scenarios/serial/puma560_robust.yaml --objective max_abs_e --factor 1.5 -o six.csv

Removes each block of the controller alone, then eliminates greedily: the removal
that hurts least while the run completes and the objective stays within --factor
of the full law's. Then each variant's cost: --repeats repeats, each timing whole
runs of the full law, every variant and the full law again in this process; the
time a variant saves per control step against the full law (median [its 90 % bootstrap interval]), or
"< R" when it is within the resolution R (the full law against itself). docs/design.md.
)";

/// The timing of a variant for the table: the full law's time per step and the resolution; a
/// variant's time saved per step, or "< resolution" when unresolved. Never a number below it.
std::string time_text(const design::Variant& v, bool full) {
  const design::ControllerTime& t = v.time;
  if (std::isnan(t.run_median)) return "";
  auto us = [](double s) { return format_short(s * 1e6, 3); };
  if (full) return "  run " + us(t.run_median) + " µs/step (resolution " + us(t.resolution) + " µs)";
  if (!t.resolved) return "  saves < " + us(t.resolution) + " µs/step (unresolved)";
  return "  saves " + us(t.saved_median) + " µs/step [" + us(t.saved_lo) + ", " + us(t.saved_hi) + "]";
}

}  // namespace

int cmd_ablate(const std::vector<std::string>& args) {
  SweepArgs a;
  design::AblateSpec spec;
  std::string out, objective = "rms_e", q, r;
  bool json = false;
  po::options_description desc("ablate options");
  desc.add_options()("objective", po::value(&objective), "the index compared (default rms_e; terms as racsim tune's)")(
      "Q", po::value(&q), "quadratic: Q, diagonal (default 1)")("R", po::value(&r), "quadratic: R, diagonal (default 0)")(
      "factor", po::value(&spec.factor),
      "the elimination removes a block while the index stays within this factor of the full law's (default 2)")(
      "repeats", po::value(&spec.repeats), "timing repeats: whole runs of each variant against the full law's (default 5; 0: none)")(
      "output,o", po::value(&out), "write the table as CSV (- for standard output)")(
      "json", po::bool_switch(&json), "print the table as one line of JSON");
  add_limit_options(desc, a.limits, nullptr);
  add_pool_options(desc, a);
  if (!parse(args, desc, "ablate SCENARIO [options]", kAblateExamples, true, a.c)) return kOk;
  if (a.c.scenario.empty()) throw InputError("ablate: expected a SCENARIO file (see racsim ablate --help)");
  if (!(spec.factor >= 1)) throw InputError("ablate: --factor must be >= 1");
  if (spec.repeats < 0 || spec.repeats > 1000) throw InputError("ablate: --repeats must be 0 to 1000");
  spec.objective = objective_of(objective, q, r);
  spec.base = make_spec(a);
  spec.base.limits = a.limits.limits(false);
  std::string target;
  const bool to_stdout = out == "-";  // the CSV on standard output, the table on standard error (as bound's)
  refuse_json_with_stdout(json, "-o", out);
  if (!out.empty() && !to_stdout) target = output_for("-o", out, inputs_of(spec.base));
  sweep::PoolOptions pool;
  pool.jobs = jobs_or_cores(a);
  pool.timeout = a.timeout;
  pool.on_progress = progress_printer(a.quiet, "ablate");
  spec.on_timing_progress = progress_printer(a.quiet, "ablate timing");
  const design::AblateResult res = design::ablate(spec, pool);
  const std::string csv = design::ablate_csv(res);
  if (!target.empty()) io::write_file_atomically(target, csv);
  if (to_stdout) std::cout << csv << std::flush;
  if (json) std::cout << json::ablate(spec, res, out) << "\n";
  if (a.quiet || json) return kOk;
  std::ostream& os = to_stdout ? std::cerr : std::cout;
  os << "objective " << spec.objective.text() << "; full law " << format_short(res.full.objective, 5) << "\n";
  auto row = [&](const design::Variant& v) {
    std::string status = v.refused.empty() ? sweep::run_status_name(v.outcome.status) : "refused";
    os << "  " << v.label() << ": " << status;
    if (!v.refused.empty()) os << " (" << v.refused << ")";
    else if (v.outcome.status == sweep::RunStatus::completed)
      os << "  objective " << format_short(v.objective, 5) << " (x" << format_short(v.objective / res.full.objective, 3)
                << ")  max|e| " << format_vector(v.outcome.metrics.max_abs_e.data(), res.joints, 3) << "  RMS u "
                << format_vector(v.outcome.metrics.rms_u.data(), res.joints, 3);
    else os << " at t = " << format_short(v.outcome.diverged_time, 4) << " s (" << v.outcome.reason << ")";
    os << time_text(v, &v == &res.full);
    os << "\n";
  };
  os << "full law:\n";
  row(res.full);
  os << "each block removed alone:\n";
  for (const auto& v : res.single) row(v);
  os << "greedy elimination (factor " << format_number(spec.factor) << "):\n";
  for (const auto& v : res.elimination) row(v);
  os << "  stop: " << res.stop_reason << "\n";
  if (!target.empty()) os << "-> wrote " << out << "\n";
  return kOk;
}

}  // namespace racsim::app
