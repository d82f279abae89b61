// racsim run [SCENARIO]: one run written to HDF5, or with --seeds N an ensemble of noise seeds
// on the worker pool (its summary as a sweep's, its statistics printed).
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <iostream>

#include "commands.h"
#include "common.h"
#include "json.h"
#include "racsim/core/error.h"
#include "racsim/core/strings.h"
#include "racsim/io/hdf5_writer.h"
#include "racsim/io/output_file.h"
#include "racsim/io/scenario_yaml.h"
#include "racsim/sim/expect.h"
#include "racsim/sim/plants.h"
#include "racsim/sim/simulation.h"
#include "racsim/sweep/sweep.h"

namespace racsim::app {

namespace {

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

/// What `run --seeds N` takes besides the run's own options.
struct EnsembleArgs {
  std::string seeds, keep;
  int jobs = 0;
  double timeout = 0;
  bool resume = false;
};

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
    std::cout << json::ensemble(s, spec, t, st, fails, out, csv_path_of(out)) << "\n";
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

}  // namespace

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
    std::cout << json::run(s, r, fails, source, out) << "\n";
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
              << (m.contact ? "  contact: peak " + format_short(m.impact_peak, 4) + " N, force error RMS " +
                                  format_short(m.force_error_rms, 3) + " N, " + format_number(m.contact_losses) + " losses"
                            : std::string())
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

}  // namespace racsim::app
