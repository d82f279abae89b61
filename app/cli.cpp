#include "cli.h"

#include <malloc.h>
#include <unistd.h>

#include <boost/program_options.hpp>
#include <cctype>
#include <algorithm>
#include <cmath>
#include <optional>
#include <cstdio>
#include <filesystem>
#include <functional>
#include <memory>
#include <thread>
#include <tuple>
#include <iostream>
#include <sstream>

#include "racsim/analysis/analyze.h"
#include "racsim/analysis/report.h"
#include "racsim/core/error.h"
#include "racsim/core/strings.h"
#include "racsim/core/version.h"
#include "racsim/design/ablate.h"
#include "racsim/design/tune.h"
#include "racsim/io/embedded.h"
#include "racsim/io/hdf5_writer.h"
#include "racsim/io/input_file.h"
#include "racsim/io/output_file.h"
#include "racsim/io/scenario_yaml.h"
#include "racsim/sim/check_report.h"
#include "racsim/sim/expect.h"
#include "racsim/sim/plants.h"
#include "racsim/sim/simulation.h"
#include "racsim/sweep/bound.h"
#include "racsim/sweep/predict.h"
#include "racsim/sweep/sweep.h"

namespace racsim::app {

namespace po = boost::program_options;

namespace {

constexpr int kOk = 0, kFailure = 1, kBadInput = 2, kExpectation = 3, kOutputFailed = 4, kRunsFailed = 5;

const char* kTopHelp = R"(racsim — robust adaptive trajectory control of robot manipulators, simulated

usage: racsim <command> [options]

commands:
  run [SCENARIO]   simulate a scenario (default: the embedded thesis case; - reads standard input)
  check SCENARIO   validate a scenario and print what it derives, run nothing
  sweep SCENARIO   run a grid of variations in parallel; summary table (HDF5 + CSV)
  bound SCENARIO   find the critical value of one key (bounded -> diverged) by bisection
  merge SHARDS...  join the shards of a sweep
  tune SCENARIO    minimize a performance index over chosen gains (CMA-ES, parallel runs)
  ablate SCENARIO  remove each compensator block in turn, then eliminate greedily
  analyze [SCENARIO]  the loop's stability along its run: Lyapunov exponents, frozen-time
                   spectral radius, neutral directions, Floquet multipliers (docs/analysis.md)

  racsim <command> --help    options and examples of a command
  racsim --version           version

exit status: 0 ok, 1 failure (a bug: please report it), 2 bad input (file:line:column
or the flag), 3 an expectation of the scenario failed, 4 an output could not be written
(disk full, permission, read-only file system: the system's reason is printed),
5 some runs of a sweep or bound failed or timed out (the summary lists them);
nothing partial is left behind (docs/reliability.md)
)";

const char* kRunExamples = R"(
examples:
  racsim run                                       # the embedded default (ch. 3 Slotine–Li)
  racsim run scenarios/thesis/ch3_slotine_single_zero.yaml -o run.h5
  racsim run S.yaml --set controller.adaptation.P=40 --set duration=20 -o run.h5
  racsim run S.yaml --set 'controller.feedback.K1=[400, 150]' --json
  for P in 10 20 40; do racsim run S.yaml --set controller.adaptation.P=$P --json -o P$P.h5; done
  racsim run scenarios/thesis/ch5_present_noise.yaml --seeds 100 -o ens.h5   # over 100 noise seeds

The summary line gives status, max |e| per joint and max |u|. A scenario's
expect: section is checked after the run; a failed expectation exits 3
(--no-expect: reported, exit 0). --json gives "expect": {"passed": ..., "failed": [...]}.

--seeds N runs the scenario with N noise seeds in parallel (member k's seed is
splitmix64(seed + k): `racsim run S.yaml --seed <it>` re-runs it alone, bit for
bit). It writes the ensemble's summary (one row per member, as a sweep's, and
/points: P(diverged) with its Wilson 95 % interval, quantiles of every metric)
and prints the statistics; members' time series only with --keep-runs DIR.
The expect: statements then hold for every member, expect.ensemble for the
ensemble.
)";

const char* kCheckExamples = R"(
examples:
  racsim check scenarios/thesis/ch3_slotine_dual_true.yaml
  racsim check S.yaml --set integrator.step=0.001 --resolved
)";

std::string json_number(double x) { return std::isfinite(x) ? format_number(x) : "null"; }
std::string json_vec(const double* v, int n) {
  std::string s = "[";
  for (int i = 0; i < n; ++i) s += (i ? "," : "") + json_number(v[i]);
  return s + "]";
}
std::string json_string(const std::string& s) {
  std::string o = "\"";
  for (char c : s) {
    if (c == '"' || c == '\\') o += '\\';
    if (static_cast<unsigned char>(c) < 0x20) {
      char b[8];
      std::snprintf(b, sizeof b, "\\u%04x", c);
      o += b;
      continue;
    }
    o += c;
  }
  return o + "\"";
}

/// The "expect" value of a --json summary: null without an expect: section.
std::string json_expect(bool has_expect, const std::vector<std::string>& fails) {
  if (!has_expect) return "null";
  std::string o = std::string("{\"passed\":") + (fails.empty() ? "true" : "false") + ",\"failed\":[";
  for (std::size_t i = 0; i < fails.size(); ++i) o += (i ? "," : "") + json_string(fails[i]);
  return o + "]}";
}

std::uint64_t parse_seed(const std::string& s, const std::string& flag = "--seed") {
  if (s.empty() || s.size() > 20 || s.find_first_not_of("0123456789") != std::string::npos)
    throw InputError(flag + ": expected a non-negative integer, found \"" + s + "\"");
  try {
    return std::stoull(s);
  } catch (const std::exception&) {
    throw InputError(flag + ": out of range: " + s);
  }
}

/// A count or size: digits with an optional exponent or K/M/G/T suffix (powers of 1024 when
/// `bytes`), e.g. 1e9, 500M, 4G.
double parse_amount(const std::string& flag, const std::string& s, bool bytes) {
  char* end = nullptr;
  double v = std::strtod(s.c_str(), &end);
  std::string suffix = end ? std::string(end) : std::string();
  const double k = bytes ? 1024.0 : 1000.0;
  if (!suffix.empty()) {
    const char c = static_cast<char>(std::toupper(static_cast<unsigned char>(suffix[0])));
    const std::string tail = suffix.substr(1);
    const bool unit_ok = tail.empty() || (bytes && (tail == "B" || tail == "iB"));
    const double m = c == 'K' ? k : c == 'M' ? k * k : c == 'G' ? k * k * k : c == 'T' ? k * k * k * k : 0;
    if (m == 0 || !unit_ok) v = NAN;
    else v *= m;
  }
  if (s.empty() || !(v > 0) || !std::isfinite(v) || v != std::floor(v))
    throw InputError(flag + " " + s + ": expected a positive " +
                     (bytes ? "size in whole bytes (e.g. 4G, 500M)" : "whole count (e.g. 1e9)"));
  return v;
}

/// --max-steps and --max-log-bytes, given or not.
struct LimitArgs {
  std::string steps, log_bytes;
  sim::RunLimits limits(bool logs) const {
    sim::RunLimits l;
    if (!steps.empty()) l.max_steps = parse_amount("--max-steps", steps, false);
    if (!log_bytes.empty()) l.max_log_bytes = parse_amount("--max-log-bytes", log_bytes, true);
    if (!logs) l.max_log_bytes = HUGE_VAL;
    return l;
  }
};

/// `logs`: "run" (always logs), "sweep" (logs with --keep-runs), or nullptr (never logs).
void add_limit_options(po::options_description& d, LimitArgs& l, const char* logs) {
  d.add_options()("max-steps", po::value(&l.steps), "refuse a run of more integrator steps (default 1e8)");
  if (logs)
    d.add_options()("max-log-bytes", po::value(&l.log_bytes),
                    std::string(logs) == "sweep" ? "with --keep-runs: refuse a run that would log more "
                                                   "(uncompressed; default 2G)"
                                                 : "refuse a run that would log more (uncompressed; default 2G)");
}

struct Common {
  std::string scenario;
  bool scenario_given = false;  ///< a SCENARIO argument was given (perhaps "")
  std::vector<std::string> sets;
  std::string seed;
};

void add_common(po::options_description& d, Common& c) {
  d.add_options()("set", po::value(&c.sets)->composing(), "override a scenario key: PATH=VALUE (repeatable), "
                                                         "e.g. controller.adaptation.P=40")(
      "seed", po::value(&c.seed), "noise seed (replaces noise.seed)");
}

std::string scenario_text(const Common& c, std::string* source);

sim::Scenario load(const Common& c, std::string* source, std::optional<sim::RunLimits> limits = {}) {
  io::LoadOptions opts;
  opts.sets = c.sets;
  opts.limits = limits;
  if (!c.seed.empty()) opts.seed = parse_seed(c.seed);
  const std::string text = scenario_text(c, source);
  return io::load_scenario_text(text, *source, opts);
}

/// A number of a flag as the user spells it: nan, inf and -inf as themselves.
std::string flag_number(double x) { return std::isnan(x) ? "nan" : std::isinf(x) ? (x > 0 ? "inf" : "-inf") : format_number(x); }

/// Every value given on the command line, checked once for all commands: an empty value is an
/// error (never "not given": `-o ''` must not write the default file), and so is a number that
/// is not finite where the option takes a number (NaN and infinities in every spelling).
void check_given_values(const po::variables_map& vm, const po::options_description& options) {
  for (const auto& [name, v] : vm) {
    if (v.defaulted() || name == "scenario" || name == "shards") continue;  // positionals: their own messages
    // As the user may have typed it: -o for --output.
    std::string flag = options.find(name, false).canonical_display_name(po::command_line_style::allow_dash_for_short);
    if (flag.size() != 2 || flag[0] != '-') flag = "--" + name;
    if (const auto* text = boost::any_cast<std::string>(&v.value()); text && text->empty())
      throw InputError(flag + ": an empty value (give one, or leave the option out)");
    if (const auto* list = boost::any_cast<std::vector<std::string>>(&v.value()))
      for (const auto& item : *list)
        if (item.empty()) throw InputError(flag + ": an empty value (give one, or leave the option out)");
    // (--timeout says what it takes itself: seconds >= 0.)
    if (const auto* x = boost::any_cast<double>(&v.value()); x && !std::isfinite(*x) && name != "timeout")
      throw InputError(flag + " " + flag_number(*x) + ": expected a finite number");
  }
}

/// A key given twice to a flag that takes each key once (bound's --param, tune's --param PATH=...).
void refuse_twice(const char* flag, const std::vector<std::string>& args) {
  for (std::size_t i = 0; i < args.size(); ++i)
    for (std::size_t j = 0; j < i; ++j) {
      const std::string a = args[i].substr(0, args[i].find('=')), b = args[j].substr(0, args[j].find('='));
      if (a == b) throw InputError(std::string(flag) + " " + a + ": given twice (give each key once)");
    }
}

/// Parses a subcommand's options; returns false (after printing help) on --help.
bool parse(const std::vector<std::string>& args, po::options_description& desc, const char* usage,
           const char* examples, bool scenario_positional, Common& c) {
  bool help = false;
  desc.add_options()("help,h", po::bool_switch(&help), "this help");
  po::options_description all;
  all.add(desc);
  all.add_options()("scenario", po::value(&c.scenario));
  po::positional_options_description pos;
  if (scenario_positional) pos.add("scenario", 1);
  po::variables_map vm;
  try {
    po::store(po::command_line_parser(args).options(all).positional(pos).run(), vm);
    po::notify(vm);
  } catch (const po::error& e) {
    throw InputError(std::string(e.what()) + " (see racsim " + usage + " --help)");
  }
  check_given_values(vm, all);
  c.scenario_given = vm.count("scenario") > 0;
  if (help) {
    std::cout << "usage: racsim " << usage << "\n\n" << desc << examples;
    return false;
  }
  return true;
}

/// "-" means standard output for every output flag: the text outputs (bound's and ablate's CSV,
/// tune's --write-scenario YAML) go there; HDF5 is written with seeks, so it cannot go to a pipe.
void refuse_stdout(const std::string& out, const char* what) {
  if (out == "-")
    throw InputError(std::string("-o -: ") + what +
                     " cannot go to standard output (HDF5 is written with seeks); give a file name");
}

/// The files a run reads: no output may replace them.
std::vector<std::string> inputs_of(const sim::Scenario& s, const std::string& source) {
  std::vector<std::string> in;
  if (!source.empty() && source[0] != '<') in.push_back(source);
  if (!s.plant.urdf.empty()) in.push_back(s.plant.urdf);
  return in;
}

std::string default_output(const sim::Scenario& s, const std::string& source) {
  std::string stem = source.empty() || source[0] == '<' ? s.name : std::filesystem::path(source).stem().string();
  // A file name here, whatever the scenario's name holds ("../x", "/abs"): letters, digits, . _ -
  for (char& c : stem)
    if (!std::isalnum(static_cast<unsigned char>(c)) && c != '.' && c != '_' && c != '-') c = '_';
  while (!stem.empty() && stem.front() == '.') stem.erase(stem.begin());
  return (stem.empty() ? std::string("run") : stem) + ".h5";
}

/// What `run --seeds N` takes besides the run's own options.
struct EnsembleArgs {
  std::string seeds, keep;
  int jobs = 0;
  double timeout = 0;
  bool resume = false;
};
int run_ensemble(const Common& c, const EnsembleArgs& e, std::string out, const LimitArgs& lim, bool quiet, bool json,
                 bool no_expect);

int cmd_run(const std::vector<std::string>& args) {
  Common c;
  std::string out;
  bool quiet = false, json = false, no_expect = false;
  EnsembleArgs ens;
  po::options_description desc("run options");
  desc.add_options()("output,o", po::value(&out), "output HDF5 file (default: <scenario>.h5 here)")(
      "quiet,q", po::bool_switch(&quiet), "print nothing but errors (and --json)")(
      "json", po::bool_switch(&json), "print the summary as one line of JSON")(
      "no-expect", po::bool_switch(&no_expect),
      "report the scenario's expect: results but exit 0 when one fails (shell loops under set -e)");
  LimitArgs lim;
  add_limit_options(desc, lim, "run");
  add_common(desc, c);
  po::options_description ensemble("seed ensembles (docs/sweeps.md)");
  ensemble.add_options()("seeds", po::value(&ens.seeds),
                         "run N noise seeds (member k: seed splitmix64(seed + k); N = expect: the scenario's expect.ensemble.seeds); -o gets the ensemble's summary "
                         "(default <scenario>_seeds.h5 and .csv), the terminal its statistics")(
      "keep-runs", po::value(&ens.keep), "with --seeds: write every member's HDF5 file into this folder")(
      "jobs,j", po::value(&ens.jobs), "with --seeds: parallel runs (default: all cores)")(
      "timeout", po::value(&ens.timeout), "with --seeds: seconds a member may take before it is killed")(
      "resume", po::bool_switch(&ens.resume), "with --seeds: keep the finished members of -o (or its journal)");
  desc.add(ensemble);
  if (!parse(args, desc, "run [SCENARIO] [options]", kRunExamples, true, c)) return kOk;
  if (!ens.seeds.empty()) return run_ensemble(c, ens, out, lim, quiet, json, no_expect);
  if (!ens.keep.empty() || ens.jobs != 0 || ens.timeout != 0 || ens.resume)
    throw InputError("--keep-runs, -j, --timeout and --resume go with --seeds N (one run is one process)");

  std::string source;
  sim::Scenario s = load(c, &source, lim.limits(true));
  if (out.empty()) out = default_output(s, source);
  refuse_stdout(out, "a run's HDF5 file");
  const std::string target = io::resolve_output("-o", out, inputs_of(s, source));

  if (const std::string w = sim::stiffness_warning(s); !w.empty() && !quiet)
    std::cerr << "racsim: warning: " << w << "\n";
  if (!quiet)
    for (const auto& w : s.warnings) std::cerr << "racsim: warning: " << w << "\n";
  io::RunMetadata meta = io::run_metadata(s, source);
  for (const auto& set : c.sets) meta.overrides.push_back("--set " + set);
  if (!c.seed.empty()) meta.overrides.push_back("--seed " + c.seed);
  sim::RunResult r;
  {
    io::Hdf5Writer writer(target, meta);
    r = sim::simulate(s, &writer);
  }
  const auto& m = r.metrics;
  const std::vector<std::string> fails = s.expect ? sim::check_expectations(*s.expect, r) : std::vector<std::string>{};
  if (s.expect && s.expect->ensemble && !quiet)
    std::cerr << "racsim: note: expect.ensemble is about seeds: not checked on one run (racsim run --seeds "
              << (s.expect->ensemble->seeds ? std::to_string(*s.expect->ensemble->seeds) : std::string("N")) << ")\n";
  if (json) {
    std::cout << "{\"status\":" << json_string(sim::status_name(r.status))
              << ",\"diverged_time\":" << (r.status == sim::Status::diverged ? json_number(r.diverged_time) : "null")
              << ",\"reason\":" << (r.reason.empty() ? "null" : json_string(r.reason));
    sim::for_each_metric(m, [&](const char* name, int width, bool per_joint, const char*, const double* v) {
      std::cout << ",\"" << name << "\":" << (per_joint ? json_vec(v, width) : json_number(*v));
    });
    std::cout << ",\"steps\":" << r.steps << ",\"substeps\":" << r.substeps << ",\"seed\":" << r.seed
              << ",\"scenario\":" << json_string(s.name) << ",\"output\":" << json_string(out) << ",\"expect\":";
    std::cout << json_expect(s.expect.has_value(), fails);
    std::cout << "}\n";
  } else if (!quiet) {
    std::string status = sim::status_name(r.status);
    if (r.status == sim::Status::diverged)
      status += " at t = " + format_short(r.diverged_time, 6) + " s (" + r.reason + ")";
    const bool siso = sim::plant_kind(s.plant.type).siso;  // a one-joint serial arm is in rad and N*m
    std::cout << status << "  max|e| = " << format_vector(m.max_abs_e.data(), r.dof) << (siso ? " m" : " rad")
              << "  max|u| = " << format_vector(m.max_abs_u.data(), r.dof) << (siso ? " N" : " N*m") << "  step error "
              << (s.integrator.method == "rk4" ? std::string("n/a (rk4)") : "<= " + format_short(m.max_integrator_error, 2))
              << (r.substeps > r.steps ? " (" + std::to_string(r.substeps) + " sub-steps)" : std::string())
              << (m.saturated > 0 ? "  input clipped " + format_short(100 * m.saturated, 2) + " % of the time" : std::string())
              << "  -> wrote " << out << "\n";
    // The step is too coarse when its local error is not small against the
    // errors under study (1e-3 of the smallest max |e|, and at least 1e-8).
    const double err_floor = std::max(1e-8, 1e-3 * m.max_abs_e.head(r.dof).minCoeff());
    if (r.status == sim::Status::completed && m.max_integrator_error > err_floor)
      std::cerr << "racsim: warning: the largest local error estimate of a step is "
                << format_short(m.max_integrator_error, 3) << " (rad, rad/s), more than " << format_short(err_floor, 2)
                << "; consider a smaller integrator.step\n";
  }
  for (const auto& f : fails) std::cerr << "racsim: expectation failed: " << f << (no_expect ? " (--no-expect)" : "") << "\n";
  return fails.empty() || no_expect ? kOk : kExpectation;
}

int cmd_check(const std::vector<std::string>& args) {
  Common c;
  bool resolved = false;
  po::options_description desc("check options");
  desc.add_options()("resolved", po::bool_switch(&resolved), "also print the resolved scenario as YAML");
  add_common(desc, c);
  if (!parse(args, desc, "check SCENARIO [options]", kCheckExamples, true, c)) return kOk;
  if (c.scenario.empty()) throw InputError("check: expected a SCENARIO file (see racsim check --help)");
  std::string source;
  const sim::Scenario s = load(c, &source);

  for (const auto& line : sim::check_report(s, source)) std::cout << line << "\n";
  if (resolved) std::cout << "\n# resolved scenario\n" << io::to_yaml(s);
  return kOk;
}


// ---- analysis ----------------------------------------------------------------------------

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
      "differences", po::value(&differences), "central or forward (default: central up to 64 states, forward above)")(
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
  if (json) std::cout << analysis::report_json(a, out) << "\n";
  else if (!quiet) {
    for (const auto& line : analysis::report_lines(a)) std::cout << line << "\n";
    std::cout << "-> wrote " << out << "\n";
  }
  return kOk;
}

// ---- sweeps ------------------------------------------------------------------------------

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

/// The scenario's text: the file named, standard input for "-", or the embedded default.
std::string scenario_text(const Common& c, std::string* source) {
  if (c.scenario_given && c.scenario.empty())
    throw InputError("the SCENARIO argument is empty (give a file, or no argument for the embedded default)");
  if (c.scenario.empty()) {
    *source = "<embedded default>";
    return io::embedded_default_scenario();
  }
  if (c.scenario == "-") {
    *source = "<stdin>";
    return io::read_standard_input(io::kMaxScenarioBytes, "scenario");
  }
  *source = c.scenario;
  return io::read_text_file(c.scenario, io::kMaxScenarioBytes, "scenario file");
}

struct SweepArgs {
  Common c;
  std::vector<std::string> grids, zips;
  int jobs = 0;
  double timeout = 0;
  bool quiet = false;
  LimitArgs limits;
  std::string max_runs;
  std::string seeds;  ///< --seeds N: an ensemble at every point ("" = none)
};

/// --seeds N: a whole count of at least 1.
std::size_t parse_seeds(const std::string& s) {
  const double n = parse_amount("--seeds", s, false);
  if (n > 1e7) throw InputError("--seeds " + s + ": expected at most 1e7 members");
  return static_cast<std::size_t>(n);
}

/// -j, --timeout, -q, --set, --seed: the options of every command that runs on the pool.
void add_pool_options(po::options_description& d, SweepArgs& a) {
  d.add_options()("jobs,j", po::value(&a.jobs), "parallel runs (default: all cores)")(
      "timeout", po::value(&a.timeout), "seconds a run may take before it is killed (default: none)")(
      "quiet,q", po::bool_switch(&a.quiet), "no progress line");
  add_common(d, a.c);
}

void add_sweep_options(po::options_description& d, SweepArgs& a, bool logs) {
  add_limit_options(d, a.limits, logs ? "sweep" : nullptr);
  d.add_options()("max-runs", po::value(&a.max_runs), "refuse a grid of more runs (default 1000000)")("grid", po::value(&a.grids)->composing(), "PATH=v1,v2,... | lin(a,b,n) | log(a,b,n) (repeatable)")(
      "zip", po::value(&a.zips)->composing(), "PATH=values, paired with the other --zip axes")(
      "seeds", po::value(&a.seeds), "run every point with N noise seeds (member k: splitmix64(seed + k)); "
                                   "statistics over them");
  add_pool_options(d, a);
}

/// --max-runs (its text), or its default.
double max_runs_of(const std::string& text) {
  return text.empty() ? static_cast<double>(sweep::kDefaultMaxRuns) : parse_amount("--max-runs", text, false);
}

sweep::SweepSpec make_spec(const SweepArgs& a) {
  sweep::SweepSpec spec;
  spec.scenario_text = scenario_text(a.c, &spec.source);
  spec.sets = a.c.sets;
  const double max_runs = max_runs_of(a.max_runs);
  const auto runs_cap = static_cast<std::size_t>(std::min(max_runs, 1e15));
  spec.grid = sweep::parse_grid(a.grids, a.zips, runs_cap);
  // The base scenario (with the --sets), loaded once: its seed, its ensemble's size, its noise.
  io::LoadOptions o;
  o.sets = spec.sets;
  const sim::Scenario base = io::load_scenario_text(spec.scenario_text, spec.source, o);
  if (!a.seeds.empty()) {
    std::string n = a.seeds;
    if (n == "expect") {  // the count the scenario's expect.ensemble states (CI runs every noisy claim so)
      if (!base.expect || !base.expect->ensemble || !base.expect->ensemble->seeds)
        throw InputError("--seeds expect: " + spec.source + " states no expect.ensemble.seeds");
      n = std::to_string(*base.expect->ensemble->seeds);
    }
    spec.seeds = parse_seeds(n);
    for (const auto& ax : spec.grid.axes())
      if (ax.path == "noise.seed")
        throw InputError("--seeds with --grid noise.seed: the ensemble sets every run's seed; give one of them");
    if (static_cast<double>(spec.grid.size()) * static_cast<double>(spec.seeds) > max_runs)
      throw InputError("--seeds " + a.seeds + ": " + std::to_string(spec.grid.size()) + " points of " + a.seeds +
                       " members are more than the " + format_number(max_runs) + " runs of --max-runs");
  }
  // The base seed: --seed, else the scenario's own.
  spec.base_seed = !a.c.seed.empty() ? parse_seed(a.c.seed) : base.noise.seed;
  if (spec.seeds) {  // an ensemble of a noiseless scenario is N copies of one run, not N trials
    bool varied = false;
    for (const auto& ax : spec.grid.axes()) varied = varied || ax.path.rfind("noise.", 0) == 0;
    auto zero = [](const Diag& d) {
      return std::all_of(d.values.begin(), d.values.end(), [](double v) { return v == 0; });
    };
    if (!varied && zero(base.noise.q) && zero(base.noise.qd))
      std::cerr << "racsim: warning: --seeds " << spec.seeds << " on a scenario without noise (noise.q = noise.qd = 0): "
                << "every member is the same run, and the Wilson interval takes them for independent trials\n";
  }
  return spec;
}

/// A live progress line on a terminal: done / running / failed, ETA.
std::function<void(const sweep::Progress&)> progress_printer(bool quiet, const char* what) {
  if (quiet || !::isatty(2)) return {};
  auto last = std::make_shared<double>(-1);
  return [last, what](const sweep::Progress& p) {
    if (p.elapsed - *last < 0.2 && p.done < p.total) return;
    *last = p.elapsed;
    const double eta = p.done ? p.elapsed / static_cast<double>(p.done) * static_cast<double>(p.total - p.done) : 0;
    std::fprintf(stderr, "\r%s %zu/%zu done, %zu running, %zu failed, %.1f s, ETA %.0f s   ", what, p.done, p.total,
                 p.running, p.failed, p.elapsed, eta);
    if (p.done == p.total) std::fprintf(stderr, "\n");
  };
}

/// The worker count of -j (0: one per core), and the checks of the pool's options.
int jobs_or_cores(const SweepArgs& a) {
  constexpr int kMaxJobs = 1024;  // each is a process: more is a fork bomb, not parallelism
  if (a.jobs < 0 || a.jobs > kMaxJobs)
    throw InputError("-j " + std::to_string(a.jobs) + ": expected 1 to " + std::to_string(kMaxJobs) +
                     " parallel runs (or 0: one per core)");
  if (!(a.timeout >= 0) || !std::isfinite(a.timeout))
    throw InputError("--timeout " + flag_number(a.timeout) + ": expected seconds >= 0 (0: none)");
  return a.jobs > 0 ? a.jobs : static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
}

std::string csv_path_of(const std::string& h5) {
  const auto ext = std::filesystem::path(h5).extension();
  return ext == ".h5" ? std::filesystem::path(h5).replace_extension(".csv").string() : h5 + ".csv";
}

/// The files a sweep reads: its scenario file and the URDF the scenario names.
std::vector<std::string> inputs_of(const sweep::SweepSpec& spec) {
  io::LoadOptions o;
  o.sets = spec.sets;
  return inputs_of(io::load_scenario_text(spec.scenario_text, spec.source, o), spec.source);
}

/// --keep-runs must be a folder (or nothing yet), and its run_<i>.h5 files none of the outputs.
void check_keep_runs(const std::string& keep, const std::string& target, const std::string& csv) {
  std::error_code ec;
  const auto st = std::filesystem::status(keep, ec);
  if (std::filesystem::exists(st) && !std::filesystem::is_directory(st))
    throw InputError("--keep-runs " + keep + ": is a file, not a folder");
  const auto dir = std::filesystem::weakly_canonical(keep, ec);
  for (const std::string& f : {target, csv}) {
    const std::filesystem::path p(f);
    const std::string name = p.filename().string();
    const bool run_name = name.rfind("run_", 0) == 0 && name.size() > 7 && name.compare(name.size() - 3, 3, ".h5") == 0 &&
                          name.find_first_not_of("0123456789", 4) == name.size() - 3;
    if (run_name && p.parent_path() == dir)
      throw InputError("-o " + f + ": --keep-runs " + keep + " writes its runs' files under that name; choose another");
  }
}

/// The --keep-runs folder made, checked writable before the first run (exit 4 now, not a failed
/// run per point), and cleared of the temporary files of runs killed in an earlier sweep.
void prepare_keep_runs(const std::string& keep) {
  std::error_code ec;
  std::filesystem::create_directories(keep, ec);
  if (ec) throw OutputError("--keep-runs " + keep + ": cannot create the folder: " + ec.message());
  try {
    io::probe_writable((std::filesystem::path(keep) / "run_0.h5").string());
  } catch (const OutputError& e) {
    throw OutputError("--keep-runs " + keep + ": cannot write the runs' files there: " + e.what());
  }
  io::remove_stale_temps(keep);
}

/// The resolved -o file of a long job, checked writable now (it is written at the end).
std::string output_for(const std::string& flag, const std::string& out, const std::vector<std::string>& inputs) {
  const std::string target = io::resolve_output(flag, out, inputs);
  io::probe_writable(target);
  return target;
}

/// kRunsFailed (with a line on stderr) when a run failed or timed out, else kOk.
int runs_failed(const sweep::SweepTable& t, const std::string& out) {
  std::size_t failed = 0, timed_out = 0;
  for (const auto& r : t.rows) {
    failed += r.outcome.status == sweep::RunStatus::failed;
    timed_out += r.outcome.status == sweep::RunStatus::timed_out;
  }
  if (failed + timed_out == 0) return kOk;
  std::cerr << "racsim: " << failed << " run(s) failed and " << timed_out << " timed out (listed in "
            << csv_path_of(out) << "; --resume reruns them): exit status 5\n";
  return kRunsFailed;
}

/// Writes a sweep's (or an ensemble's) summary, then removes its journal; a failed write
/// keeps the journal and says how to finish.
void write_summary(const std::string& target, const std::string& csv, const sweep::SweepTable& t) {
  try {
    sweep::write_table_h5(target, t);
    sweep::write_table_csv(csv, t);
  } catch (const OutputError& e) {
    throw OutputError(std::string(e.what()) + " (the finished runs are kept in " + sweep::journal_path(target) +
                      ": make room, then rerun with --resume)");
  }
  std::remove(sweep::journal_path(target).c_str());
}

void print_counts(const sweep::SweepTable& t, const std::string& out) {
  std::size_t n[4] = {0, 0, 0, 0};
  for (const auto& r : t.rows) ++n[static_cast<int>(r.outcome.status)];
  if (t.seeds) {
    double lo = HUGE_VAL, hi = -HUGE_VAL;
    const auto st = sweep::point_stats(t);
    for (const auto& p : st)
      if (!std::isnan(p.p_diverged)) lo = std::min(lo, p.p_diverged), hi = std::max(hi, p.p_diverged);
    std::cout << st.size() << " points x " << t.seeds << " seeds: P(diverged) per point from "
              << (lo <= hi ? format_short(lo, 3) + " to " + format_short(hi, 3) : std::string("n/a")) << " (/points of "
              << out << ")\n";
  }
  std::cout << t.rows.size() << " runs: " << n[0] << " completed, " << n[1] << " diverged, " << n[2] << " failed, "
            << n[3] << " timed out -> wrote " << out << " and " << csv_path_of(out) << "\n";
}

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

int cmd_merge(const std::vector<std::string>& args) {
  std::vector<std::string> shards;
  std::string out, max_runs;
  bool help = false;
  po::options_description desc("merge options");
  desc.add_options()("output,o", po::value(&out), "merged summary HDF5 (and .csv)")("help,h", po::bool_switch(&help),
                                                                                     "this help")(
      "max-runs", po::value(&max_runs), "refuse a shard of a sweep of more runs (default 1000000)");
  po::options_description all;
  all.add(desc);
  all.add_options()("shards", po::value(&shards)->composing());
  po::positional_options_description pos;
  pos.add("shards", -1);
  po::variables_map vm;
  try {
    po::store(po::command_line_parser(args).options(all).positional(pos).run(), vm);
    po::notify(vm);
  } catch (const po::error& e) {
    throw InputError(std::string(e.what()) + " (see racsim merge --help)");
  }
  check_given_values(vm, all);
  if (help) {
    std::cout << "usage: racsim merge SHARD.h5... -o SWEEP.h5\n\n" << desc
              << "\nJoins the shards of one sweep (racsim sweep --shard i/N) into one summary;\n"
                 "refuses shards of different sweeps and reports runs that no shard has.\n";
    return kOk;
  }
  if (shards.empty() || out.empty()) throw InputError("merge: expected SHARD.h5... -o SWEEP.h5");
  refuse_stdout(out, "the merged summary (HDF5 and CSV)");
  const std::string target = output_for("-o", out, shards), csv = output_for("-o", csv_path_of(out), shards);
  io::check_distinct({{"-o " + out, target}, {"its CSV " + csv_path_of(out), csv}});
  std::vector<sweep::SweepTable> tables;
  const auto cap = static_cast<std::size_t>(std::min(max_runs_of(max_runs), 1e15));
  for (const auto& s : shards) tables.push_back(sweep::read_table_h5(s, cap));
  std::vector<std::size_t> missing;
  const auto m = sweep::merge_tables(tables, &missing);
  if (!missing.empty())
    throw InputError("merge: " + std::to_string(missing.size()) + " of " + std::to_string(m.total) +
                     " runs are in no shard (first: " + std::to_string(missing.front()) + ")");
  sweep::write_table_h5(target, m);
  sweep::write_table_csv(csv, m);
  print_counts(m, out);
  return runs_failed(m, out);
}

/// The statistics of one ensemble as a table: P(diverged), then a row per metric entry.
void print_ensemble(std::ostream& os, const sim::EnsembleStats& st, std::uint64_t base_seed, std::size_t seeds,
                    bool siso) {
  os << seeds << " seeds (member k: splitmix64(" << base_seed << " + k)): " << st.completed << " completed, "
     << st.diverged << " diverged" << (st.failed ? ", " + std::to_string(st.failed) + " failed or timed out" : "")
     << "\n";
  os << "P(diverged) = " << (std::isnan(st.p_diverged) ? std::string("n/a") : format_short(st.p_diverged, 4))
     << "   Wilson 95 % interval [" << format_short(st.p_interval.lo, 4) << ", " << format_short(st.p_interval.hi, 4)
     << "]\n";
  char line[256];
  std::snprintf(line, sizeof line, "%-26s", "completed members:");
  os << line;
  for (const char* q : sim::kQuantileNames) {
    std::snprintf(line, sizeof line, "%12s", q);
    os << line;
  }
  os << "\n";
  auto row = [&](const std::string& label, auto value) {
    std::snprintf(line, sizeof line, "%-26s", label.c_str());
    os << line;
    for (std::size_t q = 0; q < sim::kQuantileLevels.size(); ++q) {
      std::snprintf(line, sizeof line, "%12s", format_short(value(q), 5).c_str());
      os << line;
    }
    os << "\n";
  };
  std::size_t metric = 0;
  sim::for_each_metric(st.quantile[0], [&](const char* name, int width, bool per_joint, const char* arm_unit,
                                            const double*) {
    const std::string n = name;
    // The metric's unit for this plant, as the files state it (sim::metric_unit); none for a pure number.
    const std::string unit = sim::metric_unit(arm_unit, siso ? "m" : "rad", siso ? "N" : "N*m");
    for (int j = 0; j < width; ++j) {
      const std::string label = n + (per_joint && width > 1 ? "_" + std::to_string(j + 1) : "") +
                                (unit != "1" ? " (" + unit + ")" : "");
      row(label, [&](std::size_t q) {
        const double* v = nullptr;
        std::size_t c = 0;
        sim::for_each_metric(st.quantile[q], [&](const char*, int, bool, const char*, const double* x) {
          if (c++ == metric) v = x;
        });
        return v[j];
      });
    }
    ++metric;
  });
  if (st.diverged) row("diverged_time (s)", [&](std::size_t q) { return st.diverged_time[q]; });
}

int run_ensemble(const Common& c, const EnsembleArgs& e, std::string out, const LimitArgs& lim, bool quiet, bool json,
                 bool no_expect) {
  SweepArgs a;
  a.c = c;
  a.seeds = e.seeds;
  a.jobs = e.jobs;
  a.timeout = e.timeout;
  a.limits = lim;
  sweep::SweepSpec spec = make_spec(a);  // one point: the scenario (its text read once: it may be stdin)
  spec.keep_runs_dir = e.keep;
  spec.limits = lim.limits(!e.keep.empty());
  const std::string source = spec.source;
  io::LoadOptions lo;
  lo.sets = c.sets;
  lo.limits = lim.limits(true);
  if (!c.seed.empty()) lo.seed = parse_seed(c.seed);
  const sim::Scenario s = io::load_scenario_text(spec.scenario_text, source, lo);
  if (out.empty()) out = std::filesystem::path(default_output(s, source)).stem().string() + "_seeds.h5";
  refuse_stdout(out, "an ensemble's summary (HDF5 and CSV)");
  const std::vector<std::string> inputs = inputs_of(s, source);
  const std::string target = output_for("-o", out, inputs), csv = output_for("-o", csv_path_of(out), inputs);
  io::check_distinct({{"-o " + out, target}, {"its CSV " + csv_path_of(out), csv}});
  if (!e.keep.empty()) {
    check_keep_runs(e.keep, target, csv);
    prepare_keep_runs(e.keep);
  }
  if (!quiet)
    for (const auto& w : s.warnings) std::cerr << "racsim: warning: " << w << "\n";
  sweep::ExecuteOptions eo;
  eo.out = target;
  eo.resume = e.resume;
  eo.pool.jobs = jobs_or_cores(a);
  eo.pool.timeout = a.timeout;
  eo.pool.on_progress = progress_printer(quiet, "seeds");
  eo.on_warning = [quiet](const std::string& w) {
    if (!quiet) std::cerr << "racsim: warning: " << w << "\n";
  };
  const sweep::SweepTable t = sweep::execute(spec, eo);
  if (!e.keep.empty()) io::remove_stale_temps(e.keep);
  write_summary(target, csv, t);
  const sim::EnsembleStats st = sweep::point_stats(t).at(0);

  // expect: every member meets the per-run statements; expect.ensemble is checked on the statistics.
  std::vector<std::string> fails;
  if (s.expect) {
    std::size_t failing = 0;
    std::string first;
    for (const auto& r : t.rows) {
      if (r.outcome.status == sweep::RunStatus::failed || r.outcome.status == sweep::RunStatus::timed_out) continue;
      sim::RunResult rr;
      rr.status = r.outcome.status == sweep::RunStatus::completed ? sim::Status::completed : sim::Status::diverged;
      rr.diverged_time = r.outcome.diverged_time;
      rr.reason = r.outcome.reason;
      rr.metrics = r.outcome.metrics;
      rr.dof = t.joints;
      const auto f = sim::check_expectations(*s.expect, rr);
      if (f.empty()) continue;
      if (failing++ == 0) first = "seed " + std::to_string(r.outcome.seed) + ": " + join(f, "; ");
    }
    if (failing)
      fails.push_back(std::to_string(failing) + " of " + std::to_string(st.members()) +
                      " members fail the per-run statements (every member must meet them; first: " + first + ")");
    if (s.expect->ensemble)
      for (auto& f : sim::check_ensemble(*s.expect->ensemble, st)) fails.push_back(std::move(f));
  }
  if (json) {
    std::cout << "{\"seeds\":" << spec.seeds << ",\"base_seed\":" << spec.base_seed << ",\"completed\":" << st.completed
              << ",\"diverged\":" << st.diverged << ",\"failed\":" << st.failed
              << ",\"p_diverged\":" << json_number(st.p_diverged) << ",\"p_diverged_interval\":["
              << json_number(st.p_interval.lo) << "," << json_number(st.p_interval.hi) << "]";
    for (std::size_t q = 0; q < sim::kQuantileLevels.size(); ++q) {
      std::cout << ",\"" << sim::kQuantileNames[q] << "\":{";
      bool comma = false;
      sim::for_each_metric(st.quantile[q], [&](const char* name, int width, bool per_joint, const char*, const double* v) {
        std::cout << (comma ? "," : "") << "\"" << name << "\":" << (per_joint ? json_vec(v, width) : json_number(*v));
        comma = true;
      });
      std::cout << ",\"diverged_time\":" << json_number(st.diverged_time[q]) << "}";
    }
    std::cout << ",\"scenario\":" << json_string(s.name) << ",\"output\":" << json_string(out) << ",\"expect\":";
    std::cout << json_expect(s.expect.has_value(), fails);
    std::cout << "}\n";
  } else if (!quiet) {
    print_ensemble(std::cout, st, spec.base_seed, spec.seeds, t.joints == 1 && s.plant.type == "msd");
    std::vector<std::string> diverged;
    for (const auto& r : t.rows)
      if (r.outcome.status == sweep::RunStatus::diverged && diverged.size() < 5) diverged.push_back(std::to_string(r.outcome.seed));
    if (!diverged.empty())
      std::cout << "diverged seeds: " << join(diverged, ", ") << (st.diverged > diverged.size() ? ", ..." : "")
                << " (racsim run SCENARIO --seed S re-runs one)\n";
    std::cout << "-> wrote " << out << " and " << csv_path_of(out) << "\n";
  }
  for (const auto& f : fails) std::cerr << "racsim: expectation failed: " << f << (no_expect ? " (--no-expect)" : "") << "\n";
  if (const int rc = runs_failed(t, out); rc != kOk) return rc;
  return fails.empty() || no_expect ? kOk : kExpectation;
}

int cmd_bound(const std::vector<std::string>& args) {
  SweepArgs a;
  sweep::BoundSpec b;
  std::string out;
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
      "max-bisections", po::value(&b.max_bisections), "rounds of bisection at most (default 200)");
  std::string predict;
  bool predict_only = false;
  analysis::AnalyzeOptions predict_opt;
  double u_max = NAN, u_ratio = NAN, du_max = NAN, hf_max = NAN, hf_ratio = NAN;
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
      "a run whose hf_u exceeds this many times that of the point's run at --lo (the stable end) counts as unbounded");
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
    if (!a.quiet && pr)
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
    if (!a.quiet && !predict_only) {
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
  int failed = 0;
  for (const auto& r : rows) failed += r.failed;
  if (failed > 0) {
    std::cerr << "racsim: " << failed << " run(s) failed or timed out and were counted unbounded: the critical "
                 "values next to them are suspect (column failed): exit status 5\n";
    return kRunsFailed;
  }
  return kOk;
}

// ---- design: tune and ablate -------------------------------------------------------------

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

const char* kAblateExamples = R"(
examples:
  racsim ablate scenarios/thesis/ch4_present_P50.yaml -o ablate.csv
  racsim ablate scenarios/serial/puma560_robust.yaml --objective max_abs_e --factor 1.5 -o six.csv

Removes each block of the controller alone, then eliminates greedily: the removal
that hurts least while the run completes and the objective stays within --factor
of the full law's. The controller's time per control step is measured in this
process (--repeats runs of each variant, one after another). docs/design.md.
)";

design::Objective objective_of(const std::string& text, const std::string& q, const std::string& r) {
  design::Objective o = design::parse_objective(text);
  if ((!q.empty() || !r.empty()) && text.find("quadratic") == std::string::npos)
    throw InputError("--Q and --R weigh the quadratic index: the objective \"" + text + "\" has no quadratic term");
  if (!q.empty()) o.Q = design::parse_weights("--Q", q);
  if (!r.empty()) o.R = design::parse_weights("--R", r);
  return o;
}

/// The tune's progress line: runs of the generation, points, best so far, ETA.
std::function<void(const design::TuneProgress&)> tune_progress_printer(bool quiet) {
  if (quiet || !::isatty(2)) return {};
  auto last = std::make_shared<double>(-1);
  return [last](const design::TuneProgress& p) {
    const bool batch_done = p.batch.done == p.batch.total;
    if (p.elapsed - *last < 0.2 && !batch_done) return;
    *last = p.elapsed;
    const double per_point = p.evals_done ? p.elapsed / static_cast<double>(p.evals_done) : 0;
    std::fprintf(stderr, "\rtune generation %d: %zu/%zu runs done, %zu running; %zu/%zu points, best %s, %.1f s, ETA <= %.0f s   ",
                 p.generation, p.batch.done, p.batch.total, p.batch.running, p.evals_done, p.max_evals,
                 std::isnan(p.best) ? "none yet" : format_short(p.best, 5).c_str(), p.elapsed,
                 per_point * static_cast<double>(p.max_evals - std::min(p.max_evals, p.evals_done)));
  };
}

int cmd_tune(const std::vector<std::string>& args) {
  SweepArgs a;
  design::TuneSpec t;
  std::vector<std::string> params;
  std::string out, write_scenario, objective = "rms_e", q, r, aggregate = "worst", start = "scenario", opt_seed;
  double drift_max = HUGE_VAL, saturated_max = HUGE_VAL;  // infinite: no constraint
  bool resume = false;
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
  if (!a.quiet) {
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

int cmd_ablate(const std::vector<std::string>& args) {
  SweepArgs a;
  design::AblateSpec spec;
  std::string out, objective = "rms_e", q, r;
  po::options_description desc("ablate options");
  desc.add_options()("objective", po::value(&objective), "the index compared (default rms_e; terms as racsim tune's)")(
      "Q", po::value(&q), "quadratic: Q, diagonal (default 1)")("R", po::value(&r), "quadratic: R, diagonal (default 0)")(
      "factor", po::value(&spec.factor),
      "the elimination removes a block while the index stays within this factor of the full law's (default 2)")(
      "repeats", po::value(&spec.repeats), "timing runs per variant for the controller's time per step (default 5; 0: none)")(
      "output,o", po::value(&out), "write the table as CSV");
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
  if (!out.empty() && !to_stdout) target = output_for("-o", out, inputs_of(spec.base));
  sweep::PoolOptions pool;
  pool.jobs = jobs_or_cores(a);
  pool.timeout = a.timeout;
  pool.on_progress = progress_printer(a.quiet, "ablate");
  const design::AblateResult res = design::ablate(spec, pool);
  const std::string csv = design::ablate_csv(res);
  if (!target.empty()) io::write_file_atomically(target, csv);
  if (to_stdout) std::cout << csv << std::flush;
  if (a.quiet) return kOk;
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
    if (!std::isnan(v.time.median))
      os << "  controller " << format_short(v.time.median * 1e6, 3) << " us/step [" << format_short(v.time.min * 1e6, 3)
                << ", " << format_short(v.time.max * 1e6, 3) << "]";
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
}  // namespace

int main_cli(int argc, char** argv) {
  std::vector<std::string> args(argv + 1, argv + argc);
  io::remove_temp_files_on_signals();  // Ctrl-C and SIGTERM leave no temporary file (run, sweep workers)
  try {
    if (args.empty()) {  // bad input: the usage goes to standard error
      std::cerr << "racsim: error: expected a command\n\n" << kTopHelp;
      return kBadInput;
    }
    const bool help = args[0] == "--help" || args[0] == "-h" || args[0] == "help";
    if ((help || args[0] == "--version" || args[0] == "-V") && args.size() > 1)
      throw InputError(args[0] + " " + args[1] + ": " + args[0] + " takes no argument (racsim <command> --help: a command's help)");
    if (help) {
      std::cout << kTopHelp;
      return kOk;
    }
    if (args[0] == "--version" || args[0] == "-V") {
      std::cout << "racsim " << version() << "\n";
      return kOk;
    }
    const std::string cmd = args[0];
    args.erase(args.begin());
    if (cmd == "run") return cmd_run(args);
    if (cmd == "check") return cmd_check(args);
    if (cmd == "sweep") return cmd_sweep(args);
    if (cmd == "bound") return cmd_bound(args);
    if (cmd == "merge") return cmd_merge(args);
    if (cmd == "tune") return cmd_tune(args);
    if (cmd == "ablate") return cmd_ablate(args);
    if (cmd == "analyze") return cmd_analyze(args);
    std::string msg = "unknown command \"" + cmd + "\"";
    const std::string close = closest_match(cmd, {"run", "check", "sweep", "bound", "merge", "tune", "ablate", "analyze"});
    if (!close.empty()) msg += "; did you mean \"" + close + "\"?";
    throw InputError(msg + " (see racsim --help)");
  } catch (const InputError& e) {
    std::cerr << "racsim: error: " << e.what() << "\n";
    return kBadInput;
  } catch (const OutputError& e) {
    std::cerr << "racsim: error: " << e.what() << "\n";
    return kOutputFailed;
  } catch (const std::exception& e) {
    std::cerr << "racsim: failure: " << e.what() << "\n";
    return kFailure;
  }
}

}  // namespace racsim::app
