#include "cli.h"

#include <unistd.h>

#include <boost/program_options.hpp>
#include <cmath>
#include <csignal>
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <sstream>

#include "racsim/core/error.h"
#include "racsim/core/strings.h"
#include "racsim/core/version.h"
#include "racsim/io/embedded.h"
#include "racsim/io/hdf5_writer.h"
#include "racsim/io/scenario_yaml.h"
#include "racsim/control/controller.h"
#include "racsim/model/regressor.h"
#include "racsim/sim/expect.h"
#include "racsim/sim/simulation.h"

namespace racsim::app {

namespace po = boost::program_options;

namespace {

// The temporary output file of the run in progress: an interrupted run
// (Ctrl-C, SIGTERM) removes it, so no half-written file is left behind.
const char* volatile g_temp_file = nullptr;

extern "C" void on_signal(int sig) {
  if (const char* p = g_temp_file) ::unlink(p);
  std::signal(sig, SIG_DFL);
  std::raise(sig);
}

constexpr int kOk = 0, kFailure = 1, kBadInput = 2, kExpectation = 3;

const char* kTopHelp = R"(racsim — robust adaptive trajectory control of robot manipulators, simulated

usage: racsim <command> [options]

commands:
  run [SCENARIO]   simulate a scenario (default: the embedded thesis case) and write HDF5
  check SCENARIO   validate a scenario and print what it derives, run nothing

  racsim <command> --help    options and examples of a command
  racsim --version           version

exit status: 0 ok, 1 failure, 2 bad input, 3 an expectation of the scenario failed
)";

const char* kRunExamples = R"(
examples:
  racsim run                                       # the embedded default (ch. 3 Slotine–Li)
  racsim run scenarios/thesis/ch3_slotine_single_zero.yaml -o run.h5
  racsim run S.yaml --set controller.adaptation.P=40 --set duration=20 -o run.h5
  racsim run S.yaml --set 'controller.feedback.K1=[400, 150]' --json
  for P in 10 20 40; do racsim run S.yaml --set controller.adaptation.P=$P --json -o P$P.h5; done

The summary line gives status, max |e| per joint and max |u|. A scenario's
expect: section is checked after the run; a failed expectation exits 3.
)";

const char* kCheckExamples = R"(
examples:
  racsim check scenarios/thesis/ch3_slotine_dual_true.yaml
  racsim check S.yaml --set integrator.step=0.001 --resolved
)";

std::string vec_text(const double* v, int n, int prec = 4) {
  std::ostringstream os;
  os.precision(prec);
  os << "[";
  for (int i = 0; i < n; ++i) os << (i ? ", " : "") << v[i];
  os << "]";
  return os.str();
}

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

std::uint64_t parse_seed(const std::string& s) {
  if (s.empty() || s.size() > 20 || s.find_first_not_of("0123456789") != std::string::npos)
    throw InputError("--seed: expected a non-negative integer, found \"" + s + "\"");
  try {
    return std::stoull(s);
  } catch (const std::exception&) {
    throw InputError("--seed: out of range: " + s);
  }
}

struct Common {
  std::string scenario;
  std::vector<std::string> sets;
  std::string seed;
};

void add_common(po::options_description& d, Common& c) {
  d.add_options()("set", po::value(&c.sets)->composing(), "override a scenario key: PATH=VALUE (repeatable), "
                                                         "e.g. controller.adaptation.P=40")(
      "seed", po::value(&c.seed), "noise seed (replaces noise.seed)");
}

sim::Scenario load(const Common& c, std::string* source) {
  io::LoadOptions opts;
  opts.sets = c.sets;
  if (!c.seed.empty()) opts.seed = parse_seed(c.seed);
  if (c.scenario.empty()) {
    *source = "<embedded default>";
    return io::load_scenario_text(io::embedded_default_scenario(), *source, opts);
  }
  *source = c.scenario;
  return io::load_scenario_file(c.scenario, opts);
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
  if (help) {
    std::cout << "usage: racsim " << usage << "\n\n" << desc << examples;
    return false;
  }
  return true;
}

std::string default_output(const sim::Scenario& s, const std::string& source) {
  if (source.empty() || source[0] == '<') return s.name + ".h5";
  return std::filesystem::path(source).stem().string() + ".h5";
}

int cmd_run(const std::vector<std::string>& args) {
  Common c;
  std::string out;
  bool quiet = false, json = false;
  po::options_description desc("run options");
  desc.add_options()("output,o", po::value(&out), "output HDF5 file (default: <scenario>.h5 here)")(
      "quiet,q", po::bool_switch(&quiet), "print nothing but errors (and --json)")(
      "json", po::bool_switch(&json), "print the summary as one line of JSON");
  add_common(desc, c);
  if (!parse(args, desc, "run [SCENARIO] [options]", kRunExamples, true, c)) return kOk;

  std::string source;
  sim::Scenario s = load(c, &source);
  if (out.empty()) out = default_output(s, source);
  const auto dir = std::filesystem::path(out).parent_path();
  if (!dir.empty() && !std::filesystem::is_directory(dir))
    throw InputError("-o " + out + ": the folder " + dir.string() + " does not exist");

  io::RunMetadata meta{version(), io::to_yaml(s), s.name, source, s.integrator.method, s.integrator.step,
                       s.noise.seed};
  sim::RunResult r;
  {
    io::Hdf5Writer writer(out, meta);
    g_temp_file = writer.temp_path().c_str();
    std::signal(SIGINT, on_signal);
    std::signal(SIGTERM, on_signal);
    r = sim::simulate(s, &writer);
    g_temp_file = nullptr;
  }
  const auto& m = r.metrics;
  if (json) {
    std::cout << "{\"status\":" << json_string(sim::status_name(r.status))
              << ",\"diverged_time\":" << (r.status == sim::Status::diverged ? json_number(r.diverged_time) : "null")
              << ",\"reason\":" << (r.reason.empty() ? "null" : json_string(r.reason))
              << ",\"max_abs_e\":" << json_vec(m.max_abs_e.data(), 2) << ",\"rms_e\":" << json_vec(m.rms_e.data(), 2)
              << ",\"max_abs_u\":" << json_vec(m.max_abs_u.data(), 2)
              << ",\"peak_xbar_norm\":" << json_number(m.peak_xbar_norm)
              << ",\"max_integrator_error\":" << json_number(m.max_integrator_error)
              << ",\"drift\":" << json_number(m.drift) << ",\"seed\":" << r.seed
              << ",\"scenario\":" << json_string(s.name) << ",\"output\":" << json_string(out) << "}\n";
  } else if (!quiet) {
    std::string status = sim::status_name(r.status);
    if (r.status == sim::Status::diverged)
      status += " at t = " + format_short(r.diverged_time, 6) + " s (" + r.reason + ")";
    std::cout << status << "  max|e| = " << vec_text(m.max_abs_e.data(), 2) << " rad  max|u| = "
              << vec_text(m.max_abs_u.data(), 2) << " N*m  step error "
              << (s.integrator.method == "rk4" ? std::string("n/a (rk4)") : "<= " + format_short(m.max_integrator_error, 2))
              << "  -> wrote " << out << "\n";
    // The step is too coarse when its local error is not small against the
    // errors under study (1e-3 of the smallest max |e|, and at least 1e-8).
    const double err_floor = std::max(1e-8, 1e-3 * m.max_abs_e.minCoeff());
    if (r.status == sim::Status::completed && m.max_integrator_error > err_floor)
      std::cerr << "racsim: warning: the largest local error estimate of a step is "
                << format_short(m.max_integrator_error, 3) << " (rad, rad/s), more than " << format_short(err_floor, 2)
                << "; consider a smaller integrator.step\n";
  }
  if (s.expect) {
    const auto fails = sim::check_expectations(*s.expect, r);
    for (const auto& f : fails) std::cerr << "racsim: expectation failed: " << f << "\n";
    if (!fails.empty()) return kExpectation;
  }
  return kOk;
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

  const double h = s.integrator.step;
  const model::RigidArm arm(s.plant, s.disturbance);
  std::cout << source << ": valid\n";
  std::cout << "scenario    " << s.name << (s.description.empty() ? "" : " — " + s.description) << "\n";
  std::cout << "plant       rigid two-link, x1..x7 = " << vec_text(arm.x().data(), 7) << "\n";
  const auto& ctl = s.controller;
  std::cout << "controller  scheme " << ctl.scheme << ", lambda = " << vec_text(ctl.lambda.expand<Vec2>(2).data(), 2)
            << " 1/s" << (ctl.prestart ? ", prestart" : "") << "\n";
  // The blocks as the controller is built, task by task (tasks without blocks are not run).
  const auto built = control::build_controller(ctl);
  for (const auto& [name, t] : ctl.tasks.items) {
    std::vector<std::string> blocks;
    for (const auto& bt : built->tasks)
      if (bt.name == name)
        for (const auto& b : bt.blocks) blocks.push_back(b->name());
    std::cout << "  task " << name << ": period " << format_number(t.period * 1e3) << " ms = "
              << std::lround(t.period / h) << " steps, delay " << t.delay_samples << " sample(s), blocks: "
              << (blocks.empty() ? "none (not run)" : join(blocks, ", ")) << "\n";
  }
  if (ctl.feedforward) {
    auto W = model::make_regressor(ctl.feedforward->regressor);
    const auto xt = W->true_parameters(arm.x());
    std::cout << "  regressor " << W->name() << ", rho = " << ctl.feedforward->rho << "\n";
    const auto& ad = *ctl.adaptation;
    std::cout << "  adaptation law " << ad.law << ", P = " << vec_text(ad.P.values.data(), static_cast<int>(ad.P.values.size()))
              << (ad.law == "sigma" ? ", P2 = " + vec_text(ad.P2.values.data(), static_cast<int>(ad.P2.values.size())) : "")
              << ", updated on task " << ad.task.value_or(ctl.feedforward->task)
              << (ctl.extra_adaptation.empty() ? "" : ", plus " + std::to_string(ctl.extra_adaptation.size()) + " extra estimate(s)")
              << "\n";
    std::cout << "  true parameters (t = 0) = " << vec_text(xt.data(), W->size()) << "\n";
    std::cout << "  x_bar(0)               = " << vec_text(ctl.feedforward->x0.values.data(), W->size()) << "\n";
  }
  const long steps = std::lround(s.duration / h);
  std::cout << "integrator  " << s.integrator.method << ", step " << format_number(h * 1e3) << " ms, " << steps
            << " steps over " << format_number(s.duration) << " s\n";
  std::cout << "logging     every " << format_number(*s.logging.period * 1e3) << " ms, "
            << steps / std::lround(*s.logging.period / h) + 1 << " rows\n";
  for (const auto& e : s.events) {
    const char* op = e.set ? "set to" : e.scale ? "scaled by" : "plus";
    const double v = e.set ? *e.set : e.scale ? *e.scale : *e.add;
    std::cout << "event       t = " << format_number(e.t) << " s: " << e.param << " " << op << " " << format_number(v)
              << "\n";
  }
  const auto nq = s.noise.q.expand<Vec2>(2), nqd = s.noise.qd.expand<Vec2>(2);
  if (nq.isZero() && nqd.isZero()) std::cout << "noise       none (seed " << s.noise.seed << ")\n";
  else
    std::cout << "noise       " << s.noise.type << ", q " << vec_text(nq.data(), 2) << " rad, qd "
              << vec_text(nqd.data(), 2) << " rad/s, seed " << s.noise.seed << "\n";
  const auto sat = s.saturation.expand<Vec2>(2);
  std::cout << "saturation  " << (std::isinf(sat(0)) && std::isinf(sat(1)) ? "none" : vec_text(sat.data(), 2) + " N*m")
            << "\n";
  std::cout << "limits      |e| <= " << format_number(s.limits.e_max) << " rad, |x_bar| <= "
            << format_number(s.limits.xbar_norm_max) << "\n";
  if (resolved) std::cout << "\n# resolved scenario\n" << io::to_yaml(s);
  return kOk;
}

}  // namespace

int main_cli(int argc, char** argv) {
  std::vector<std::string> args(argv + 1, argv + argc);
  try {
    if (args.empty() || args[0] == "--help" || args[0] == "-h" || args[0] == "help") {
      std::cout << kTopHelp;
      return args.empty() ? kBadInput : kOk;
    }
    if (args[0] == "--version" || args[0] == "-V") {
      std::cout << "racsim " << version() << "\n";
      return kOk;
    }
    const std::string cmd = args[0];
    args.erase(args.begin());
    if (cmd == "run") return cmd_run(args);
    if (cmd == "check") return cmd_check(args);
    std::string msg = "unknown command \"" + cmd + "\"";
    const std::string close = closest_match(cmd, {"run", "check"});
    if (!close.empty()) msg += "; did you mean \"" + close + "\"?";
    throw InputError(msg + " (see racsim --help)");
  } catch (const InputError& e) {
    std::cerr << "racsim: error: " << e.what() << "\n";
    return kBadInput;
  } catch (const std::exception& e) {
    std::cerr << "racsim: failure: " << e.what() << "\n";
    return kFailure;
  }
}

}  // namespace racsim::app
