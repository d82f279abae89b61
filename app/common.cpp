#include "common.h"

#include <unistd.h>

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <memory>
#include <thread>

#include "json.h"
#include "racsim/core/error.h"
#include "racsim/core/strings.h"
#include "racsim/io/embedded.h"
#include "racsim/io/input_file.h"
#include "racsim/io/output_file.h"
#include "racsim/io/scenario_yaml.h"

namespace racsim::app {

std::uint64_t parse_seed(const std::string& s, const std::string& flag) {
  if (s.empty() || s.size() > 20 || s.find_first_not_of("0123456789") != std::string::npos)
    throw InputError(flag + ": expected a non-negative integer, found \"" + s + "\"");
  try {
    return std::stoull(s);
  } catch (const std::exception&) {
    throw InputError(flag + ": out of range: " + s);
  }
}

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

sim::RunLimits LimitArgs::limits(bool logs) const {
  sim::RunLimits l;
  if (!steps.empty()) l.max_steps = parse_amount("--max-steps", steps, false);
  if (!log_bytes.empty()) l.max_log_bytes = parse_amount("--max-log-bytes", log_bytes, true);
  if (!logs) l.max_log_bytes = HUGE_VAL;
  return l;
}

void add_limit_options(po::options_description& d, LimitArgs& l, const char* logs) {
  d.add_options()("max-steps", po::value(&l.steps), "refuse a run of more integrator steps (default 1e8)");
  if (logs)
    d.add_options()("max-log-bytes", po::value(&l.log_bytes),
                    std::string(logs) == "sweep" ? "with --keep-runs: refuse a run that would log more "
                                                   "(uncompressed; default 2G)"
                                                 : "refuse a run that would log more (uncompressed; default 2G)");
}

void add_common(po::options_description& d, Common& c) {
  d.add_options()("set", po::value(&c.sets)->composing(), "override a scenario key: PATH=VALUE (repeatable), "
                                                         "e.g. controller.adaptation.P=40")(
      "seed", po::value(&c.seed), "noise seed (replaces noise.seed)");
}

sim::Scenario load(const Common& c, std::string* source, std::optional<sim::RunLimits> limits) {
  io::LoadOptions opts;
  opts.sets = c.sets;
  opts.limits = limits;
  if (!c.seed.empty()) opts.seed = parse_seed(c.seed);
  const std::string text = scenario_text(c, source);
  return io::load_scenario_text(text, *source, opts);
}

std::string flag_number(double x) { return std::isnan(x) ? "nan" : std::isinf(x) ? (x > 0 ? "inf" : "-inf") : format_number(x); }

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

void refuse_twice(const char* flag, const std::vector<std::string>& args) {
  for (std::size_t i = 0; i < args.size(); ++i)
    for (std::size_t j = 0; j < i; ++j) {
      const std::string a = args[i].substr(0, args[i].find('=')), b = args[j].substr(0, args[j].find('='));
      if (a == b) throw InputError(std::string(flag) + " " + a + ": given twice (give each key once)");
    }
}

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

void refuse_stdout(const std::string& out, const char* what) {
  if (out == "-")
    throw InputError(std::string("-o -: ") + what +
                     " cannot go to standard output (HDF5 is written with seeks); give a file name");
}

void refuse_json_with_stdout(bool json, const char* flag, const std::string& out) {
  if (json && out == "-")
    throw InputError(std::string("--json and ") + flag + " -: both would write standard output; give " + flag +
                     " a file name, or leave --json out");
}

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

std::size_t parse_seeds(const std::string& s) {
  const double n = parse_amount("--seeds", s, false);
  if (n > 1e7) throw InputError("--seeds " + s + ": expected at most 1e7 members");
  return static_cast<std::size_t>(n);
}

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
    for (const auto& ax : spec.grid.axes())
      varied = varied || ax.path.rfind("noise.", 0) == 0 || ax.path.rfind("ft_sensor.noise.", 0) == 0;
    auto zero = [](const Diag& d) {
      return std::all_of(d.values.begin(), d.values.end(), [](double v) { return v == 0; });
    };
    const bool ft_noise = base.ft_sensor && (base.ft_sensor->noise.force > 0 || base.ft_sensor->noise.torque > 0);
    if (!varied && zero(base.noise.q) && zero(base.noise.qd) && !ft_noise)
      std::cerr << "racsim: warning: --seeds " << spec.seeds
                << " on a scenario without noise (noise.q = noise.qd = 0, no F/T sensor noise): every member is the same "
                   "run, and the Wilson interval takes them for independent trials\n";
  }
  return spec;
}

std::function<void(const sweep::Progress&)> progress_printer(bool quiet, const char* what) {
  if (quiet || !::isatty(2)) return {};
  auto last = std::make_shared<double>(-1);
  return [last, what](const sweep::Progress& p) {
    if (p.elapsed - *last < 0.2 && p.done < p.total) return;
    *last = p.elapsed;
    // No ETA before the first result (it would say 0 s), nor at the end.
    char eta[64] = "";
    if (p.done && p.done < p.total)
      std::snprintf(eta, sizeof eta, ", ETA %.0f s", p.elapsed / static_cast<double>(p.done) * static_cast<double>(p.total - p.done));
    std::fprintf(stderr, "\r%s %zu/%zu done, %zu running, %zu diverged, %zu failed, %.1f s%s   ", what, p.done, p.total,
                 p.running, p.diverged, p.failed, p.elapsed, eta);
    if (p.done == p.total) std::fprintf(stderr, "\n");
  };
}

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

std::vector<std::string> inputs_of(const sweep::SweepSpec& spec) {
  io::LoadOptions o;
  o.sets = spec.sets;
  return inputs_of(io::load_scenario_text(spec.scenario_text, spec.source, o), spec.source);
}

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

std::string output_for(const std::string& flag, const std::string& out, const std::vector<std::string>& inputs) {
  const std::string target = io::resolve_output(flag, out, inputs);
  io::probe_writable(target);
  return target;
}

int runs_failed(const sweep::SweepTable& t, const std::string& out) { return runs_failed(sweep::tally(t), out); }

int runs_failed(const sweep::Tally& y, const std::string& out) {
  const std::size_t failed = y.status[static_cast<int>(sweep::RunStatus::failed)],
                    timed_out = y.status[static_cast<int>(sweep::RunStatus::timed_out)];
  if (failed + timed_out == 0) return kOk;
  std::cerr << "racsim: " << failed << " run(s) failed and " << timed_out << " timed out (listed in "
            << csv_path_of(out) << "; --resume reruns them): exit status 5\n";
  return kRunsFailed;
}

std::string csv_metadata_path_of(const std::string& csv) { return csv + "-metadata.json"; }

void write_csv(const std::string& csv, const sweep::SweepTable& t, const sweep::RowColumns& rows) {
  sweep::write_table_csv(csv, t, rows);
  io::write_file_atomically(csv_metadata_path_of(csv), json::csv_metadata(t, std::filesystem::path(csv).filename().string()));
}

void write_summary(const std::string& target, const std::string& csv, const sweep::SweepTable& t) {
  write_summary(target, csv, t, sweep::columns_of(t));
}

void write_summary(const std::string& target, const std::string& csv, const sweep::SweepTable& t,
                   const sweep::RowColumns& rows) {
  try {
    sweep::write_table_h5(target, t, rows);
    write_csv(csv, t, rows);
  } catch (const OutputError& e) {
    throw OutputError(std::string(e.what()) + " (the finished runs are kept in " + sweep::journal_path(target) +
                      ": make room, then rerun with --resume)");
  }
  std::remove(sweep::journal_path(target).c_str());
}

void finish_summary(sweep::SummaryWriter& summary, const std::string& target, const std::string& csv,
                    const sweep::SweepTable& t) {
  try {
    summary.finish();
    io::write_file_atomically(csv_metadata_path_of(csv), json::csv_metadata(t, std::filesystem::path(csv).filename().string()));
  } catch (const OutputError& e) {
    throw OutputError(std::string(e.what()) + " (the finished runs are kept in " + sweep::journal_path(target) +
                      ": make room, then rerun with --resume)");
  }
  std::remove(sweep::journal_path(target).c_str());
}

void print_counts(const sweep::SweepTable& t, const sweep::Tally& y, const std::string& out) {
  const std::size_t* n = y.status;
  if (t.seeds) {
    const double lo = y.p_diverged_min, hi = y.p_diverged_max;
    std::cout << y.points << " points x " << t.seeds << " seeds: P(diverged) per point from "
              << (lo <= hi ? format_short(lo, 3) + " to " + format_short(hi, 3) : std::string("n/a")) << " (/points of "
              << out << ")\n";
  }
  std::cout << y.rows << " runs: " << n[0] << " completed, " << n[1] << " diverged, " << n[2] << " failed, "
            << n[3] << " timed out -> wrote " << out << " and " << csv_path_of(out) << "\n";
}

design::Objective objective_of(const std::string& text, const std::string& q, const std::string& r) {
  design::Objective o = design::parse_objective(text);
  if ((!q.empty() || !r.empty()) && text.find("quadratic") == std::string::npos)
    throw InputError("--Q and --R weigh the quadratic index: the objective \"" + text + "\" has no quadratic term");
  if (!q.empty()) o.Q = design::parse_weights("--Q", q);
  if (!r.empty()) o.R = design::parse_weights("--R", r);
  return o;
}

}  // namespace racsim::app
