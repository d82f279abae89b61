// racsim analyze [SCENARIO]: the loop's stability along its run (docs/analysis.md), printed and
// written to HDF5.
#include <malloc.h>

#include <cmath>
#include <cstdlib>
#include <iostream>

#include "commands.h"
#include "common.h"
#include "json.h"
#include "racsim/analysis/analyze.h"
#include "racsim/analysis/report.h"
#include "racsim/core/error.h"
#include "racsim/io/output_file.h"

namespace racsim::app {

namespace {

const char* kAnalyzeExamples = R"(
examples:
  racsim analyze scenarios/thesis/ch5_pd.yaml --set controller.tasks.feedback.period=0.004
  racsim analyze S.yaml --from 2 --to 4 --json -o S_analysis.h5
  racsim analyze S.yaml --period 2 --from 0 --to 4      # Floquet multipliers of a 2-s periodic reference

The loop (plant, controller states, held outputs, delay lines) is linearized
along its nominal run, one base period (the gcd of the task periods) at a time,
by central differences of the simulated map. Reported: the Lyapunov spectrum
over the window, its largest non-neutral exponent (the verdict: stable with
margin -lambda* 1/s, or not), the frozen-time spectral radius of every
hyperperiod's map, the neutral directions of the adaptation, and with --period
the Floquet multipliers. Sensor noise is left out (docs/analysis.md).
)";


double parse_time_flag(const std::string& flag, const std::string& v) {
  char* end = nullptr;
  const double x = std::strtod(v.c_str(), &end);
  if (v.empty() || end != v.c_str() + v.size() || !std::isfinite(x))
    throw InputError(flag + " " + v + ": expected a finite number of seconds");
  return x;
}

}  // namespace

int cmd_analyze(const std::vector<std::string>& args) {
  Common c;
  std::string out, from, to, period, differences;
  bool quiet = false, json = false, no_frozen = false, whole = false;
  analysis::AnalyzeOptions opt;
  po::options_description desc("analyze options");
  desc.add_options()("output,o", po::value(&out), "write the analysis as HDF5 (default: <scenario>_analysis.h5 here)")(
      "from", po::value(&from), "window start, s (default 0; rounded up to a hyperperiod)")(
      "to", po::value(&to), "window end, s (default: the run's end)")(
      "period", po::value(&period), "the reference's period, s: Floquet multipliers over [from, from + period]")(
      "neutral-tol", po::value(&opt.neutral_tol), "|exponent| (1/s) under which an estimate direction is neutral (default 0.2)")(
      "no-frozen", po::bool_switch(&no_frozen), "skip the frozen-time eigenvalues (the Lyapunov spectrum only)")(
      "differences", po::value(&differences), "central (the default: with each column checked for a jump of the map) or forward (about half the runs, no check)")(
      "exponents", po::value(&opt.exponents), "the largest exponents computed (default: all up to 64 states, else 32)")(
      "whole-maps", po::bool_switch(&whole), "with fewer exponents than states: every hyperperiod's whole map, not its "
      "product with the exponents' directions (slower; the same exponents to the differences' accuracy)")(
      "quiet,q", po::bool_switch(&quiet), "print nothing but errors (and --json)")(
      "json", po::bool_switch(&json), "print the result as one line of JSON");
  add_common(desc, c);
  if (!parse(args, desc, "analyze [SCENARIO] [options]", kAnalyzeExamples, true, c)) return kOk;
  if (!from.empty()) opt.from = parse_time_flag("--from", from);
  if (!to.empty()) opt.to = parse_time_flag("--to", to);
  if (!period.empty()) opt.period = parse_time_flag("--period", period);
  if (!(opt.neutral_tol >= 0) || !std::isfinite(opt.neutral_tol))
    throw InputError("--neutral-tol: expected a finite number >= 0 (1/s)");
  if (opt.exponents < 0) throw InputError("--exponents: expected a count >= 1 (or 0: the default)");
  opt.frozen = !no_frozen;
  opt.directional = !whole;
  if (differences == "central") opt.differences = analysis::AnalyzeOptions::Differences::central;
  else if (differences == "forward") opt.differences = analysis::AnalyzeOptions::Differences::forward;
  else if (!differences.empty())
    throw InputError("--differences " + differences + ": expected central or forward");
  std::string source;
  const sim::Scenario s = load(c, &source);
  if (out.empty()) {
    out = default_output(s, source);
    out = out.substr(0, out.size() - 3) + "_analysis.h5";
  }
  refuse_stdout(out, "the analysis's HDF5 file");
  const std::string target = io::resolve_output("-o", out, inputs_of(s, source));
  io::probe_writable(target);
  // Its n x n matrices (185 KB at 152 states) would each be mmapped and unmapped: main()'s
  // M_TRIM_THRESHOLD turns glibc's adaptive mmap threshold off.
  mallopt(M_MMAP_THRESHOLD, 64 << 20);
  const analysis::Analysis a = analysis::analyze(s, opt);
  analysis::AnalysisSource src{source, {}};
  for (const auto& set : c.sets) src.overrides.push_back("--set " + set);
  if (!c.seed.empty()) src.overrides.push_back("--seed " + c.seed);
  analysis::write_analysis_h5(target, a, src);
  if (json) std::cout << json::analysis(a, out) << "\n";
  else if (!quiet) {
    for (const auto& line : analysis::report_lines(a)) std::cout << line << "\n";
    std::cout << "-> wrote " << out << "\n";
  }
  return kOk;
}

}  // namespace racsim::app
