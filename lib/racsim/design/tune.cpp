#include "racsim/design/tune.h"

#include <hdf5.h>
#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <map>
#include <numeric>
#include <sstream>

#include "racsim/core/error.h"
#include "racsim/core/strings.h"
#include "racsim/core/version.h"
#include "racsim/design/cmaes.h"
#include "racsim/io/hdf5_util.h"
#include "racsim/io/output_file.h"
#include "racsim/io/scenario_yaml.h"
#include "racsim/sim/simulation.h"

namespace racsim::design {

// ---- parameters ------------------------------------------------------------------------

double Param::value(double u) const {
  u = std::clamp(u, 0.0, 1.0);
  const double v = log ? std::pow(10.0, std::log10(lo) + u * (std::log10(hi) - std::log10(lo))) : lo + u * (hi - lo);
  // 12 significant digits, as a grid's values: the --set text and the journal stay short.
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.12g", v);
  return std::clamp(std::strtod(buf, nullptr), lo, hi);
}

double Param::unit(double v) const {
  const double u = log ? (std::log10(v) - std::log10(lo)) / (std::log10(hi) - std::log10(lo)) : (v - lo) / (hi - lo);
  return std::isfinite(u) ? std::clamp(u, 0.0, 1.0) : 0.5;
}

std::string Param::text() const {
  return path + "=" + (log ? "log(" : "lin(") + format_number(lo) + "," + format_number(hi) + ")";
}

Param parse_param(const std::string& arg) {
  const std::string flag = "--param " + arg;
  const auto eq = arg.find('=');
  if (eq == std::string::npos || eq == 0)
    throw InputError(flag + ": expected PATH=lin(a,b) or PATH=log(a,b), e.g. controller.lambda=log(1,100)");
  Param p;
  p.path = arg.substr(0, eq);
  std::string spec = arg.substr(eq + 1);
  spec.erase(std::remove(spec.begin(), spec.end(), ' '), spec.end());
  const bool lin = spec.rfind("lin(", 0) == 0, lg = spec.rfind("log(", 0) == 0;
  if (!(lin || lg) || spec.back() != ')')
    throw InputError(flag + ": expected lin(a,b) or log(a,b) after the '=' (the bounds of the key)");
  const std::string inner = spec.substr(4, spec.size() - 5);
  const auto comma = inner.find(',');
  char* e1 = nullptr;
  char* e2 = nullptr;
  const std::string a = inner.substr(0, comma), b = comma == std::string::npos ? "" : inner.substr(comma + 1);
  p.lo = std::strtod(a.c_str(), &e1);
  p.hi = std::strtod(b.c_str(), &e2);
  if (comma == std::string::npos || a.empty() || b.empty() || *e1 || *e2 || !std::isfinite(p.lo) || !std::isfinite(p.hi))
    throw InputError(flag + ": expected two numbers, lin(a,b) or log(a,b)");
  if (!(p.hi > p.lo)) throw InputError(flag + ": expected a < b");
  p.log = lg;
  if (p.log && !(p.lo > 0)) throw InputError(flag + ": log(a,b) needs a > 0");
  return p;
}

// ---- points and their runs ---------------------------------------------------------------

std::vector<std::string> assignments(const TuneSpec& spec, const std::vector<double>& values) {
  std::vector<std::string> out;
  for (std::size_t i = 0; i < spec.params.size(); ++i) out.push_back(spec.params[i].path + "=" + format_number(values[i]));
  return out;
}

namespace {

/// The one-run sweep of member k: --set overrides then the point's values, base seed b + k, so
/// its run 0 has seed splitmix64(b + k) = derived_seed(b, k).
sweep::SweepSpec member_spec(const TuneSpec& spec, const std::vector<double>& values, int k) {
  sweep::SweepSpec s = spec.base;
  for (const auto& a : assignments(spec, values)) s.sets.push_back(a);
  s.grid = sweep::Grid({});
  s.base_seed = spec.base.base_seed + static_cast<std::uint64_t>(k);
  s.keep_runs_dir.clear();
  return s;
}

std::vector<double> values_at(const TuneSpec& spec, const Eigen::VectorXd& u) {
  std::vector<double> v;
  for (std::size_t i = 0; i < spec.params.size(); ++i) v.push_back(spec.params[i].value(u(static_cast<Eigen::Index>(i))));
  return v;
}

std::vector<std::string> value_texts(const std::vector<double>& v) {
  std::vector<std::string> out;
  for (double x : v) out.push_back(format_number(x));
  return out;
}

std::uint64_t fnv(const std::vector<std::string>& parts) {
  std::uint64_t h = 1469598103934665603ULL;
  for (const auto& s : parts) {
    for (unsigned char c : s) {
      h ^= c;
      h *= 1099511628211ULL;
    }
    h ^= 0xff;
    h *= 1099511628211ULL;
  }
  return h;
}

}  // namespace

sim::Scenario member_scenario(const TuneSpec& spec, const std::vector<double>& values, int k) {
  return sweep::scenario_of(member_spec(spec, values, k), 0);
}

void validate(const TuneSpec& spec) {
  const std::size_t d = spec.params.size();
  for (std::size_t i = 0; i < d; ++i)
    for (std::size_t j = 0; j < i; ++j)
      if (spec.params[i].path == spec.params[j].path) throw InputError("tune: " + spec.params[i].path + " is tuned twice");
  // The centre, then each key at its two ends (the others at the centre).
  std::vector<Eigen::VectorXd> probes{Eigen::VectorXd::Constant(static_cast<Eigen::Index>(d), 0.5)};
  for (std::size_t i = 0; i < d; ++i)
    for (double end : {0.0, 1.0}) {
      probes.push_back(probes.front());
      probes.back()(static_cast<Eigen::Index>(i)) = end;
    }
  for (const auto& u : probes) {
    const auto v = values_at(spec, u);
    try {
      const sim::Scenario s = member_scenario(spec, v, 0);
      spec.objective.value(sim::Metrics(sim::joints(s), s.environment.has_value()));  // --Q, --R, contact terms fit
    } catch (const InputError& e) {
      throw InputError("tune at " + join(assignments(spec, v), " ") + ": " + e.what());
    }
  }
}

std::string tune_id(const TuneSpec& spec) {
  std::vector<std::string> parts{spec.base.scenario_text};
  for (const auto& s : spec.base.sets) parts.push_back(s);
  for (const auto& p : spec.params) parts.push_back(p.text());
  parts.push_back(spec.objective.text());
  parts.push_back(spec.constraints.text());
  parts.push_back(aggregate_name(spec.aggregate));
  for (auto n : {static_cast<double>(spec.base.base_seed), static_cast<double>(spec.seeds),
                 static_cast<double>(spec.max_evals), static_cast<double>(spec.popsize), spec.sigma0, spec.xtol,
                 static_cast<double>(spec.opt_seed)})
    parts.push_back(format_number(n));
  for (double s : spec.start) parts.push_back(format_number(s));
  char buf[17];
  std::snprintf(buf, sizeof buf, "%016llx", static_cast<unsigned long long>(fnv(parts)));
  return buf;
}

// ---- the search ------------------------------------------------------------------------------

TuneResult tune(const TuneSpec& spec, const TuneOptions& opt) {
  if (spec.params.empty()) throw InputError("tune: no --param given");
  if (spec.seeds < 1) throw InputError("tune: --seeds must be >= 1");
  const auto t0 = std::chrono::steady_clock::now();
  const std::size_t d = spec.params.size();
  const auto K = static_cast<std::size_t>(spec.seeds);
  validate(spec);

  TuneResult res;
  res.id = tune_id(spec);
  res.version = version();
  {
    io::LoadOptions o;
    o.sets = spec.base.sets;
    o.seed = spec.base.base_seed;
    const sim::Scenario base = io::load_scenario_text(spec.base.scenario_text, spec.base.source, o);
    res.scenario_yaml = io::to_yaml(base);
    res.joints = sim::joints(base);
    res.contact = base.environment.has_value();
  }
  const sim::MetricShape shape(res.joints, res.contact);  // the journal's metrics
  std::vector<std::string> paths;
  for (const auto& p : spec.params) paths.push_back(p.path);

  // Journaled runs (resume): index -> row.
  const std::string journal = sweep::journal_path(opt.out);
  std::map<std::size_t, sweep::SweepRow> journaled;
  // Its first line names the tune (the CSV reader skips it with the header line after it).
  const std::string id_line = "# racsim tune " + res.id;
  if (opt.resume && std::ifstream(journal).good()) {
    std::ifstream in(journal);
    std::string first;
    std::getline(in, first);
    if (first != id_line)
      throw InputError("--resume: " + journal + " belongs to another tune (\"" + first.substr(0, 40) + "\", this one \"" +
                       id_line + "\"); remove it or choose another -o");
    for (auto& r : sweep::read_csv_rows(journal, d, shape))
      if (r.outcome.status == sweep::RunStatus::completed || r.outcome.status == sweep::RunStatus::diverged)
        journaled[r.index] = std::move(r);
  }
  std::string head = id_line + "\n" + sweep::csv_header(paths, shape) + "\n";
  for (const auto& [i, r] : journaled) head += sweep::csv_line(r, shape) + "\n";
  sweep::JournalAppender appender(journal, head, opt.on_warning);

  Eigen::VectorXd start = Eigen::VectorXd::Constant(static_cast<Eigen::Index>(d), 0.5);
  for (std::size_t i = 0; i < d && i < spec.start.size(); ++i) start(static_cast<Eigen::Index>(i)) = spec.start[i];
  Cmaes es(start, spec.sigma0, spec.popsize, spec.opt_seed);
  const std::size_t max_points = static_cast<std::size_t>(std::max(spec.max_evals, 1));

  auto elapsed = [&t0] { return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count(); };
  bool have_best = false;
  while (true) {
    if (res.evals.size() >= max_points) {
      res.stop_reason = "evaluation budget of " + std::to_string(max_points) + " points reached";
      break;
    }
    if (es.generation() > 0 && es.max_std() < spec.xtol) {
      res.stop_reason = "converged: every standard deviation below --xtol " + format_number(spec.xtol);
      break;
    }
    const auto& pts = es.ask();
    const std::size_t lam = pts.size();
    const std::size_t first = res.evals.size();
    for (std::size_t p = 0; p < lam; ++p) {
      Evaluation ev;
      ev.point = first + p;
      ev.generation = es.generation();
      ev.unit.assign(pts[p].data(), pts[p].data() + d);
      ev.values = values_at(spec, pts[p]);
      ev.members.resize(K);
      res.evals.push_back(std::move(ev));
    }
    // The generation's runs: replayed from the journal, or run on the pool.
    std::vector<std::size_t> todo;
    for (std::size_t p = first; p < first + lam; ++p)
      for (std::size_t k = 0; k < K; ++k) {
        const std::size_t j = p * K + k;
        auto it = journaled.find(j);
        if (it == journaled.end()) {
          todo.push_back(j);
          continue;
        }
        if (it->second.values != value_texts(res.evals[p].values))
          throw InputError("--resume: " + journal + " belongs to another tune (its run " + std::to_string(j) + " has " +
                           join(it->second.values, ", ") + ", this tune's " + join(value_texts(res.evals[p].values), ", ") +
                           "); remove it or choose another -o");
        res.evals[p].members[k] = it->second.outcome;
        ++res.runs_replayed;
      }
    sweep::PoolOptions pool = opt.pool;
    pool.on_done = [&](std::size_t j, const sweep::RunOutcome& o) {
      const std::size_t p = j / K, k = j % K;
      res.evals[p].members[k] = o;
      appender.append(sweep::csv_line(sweep::SweepRow{j, value_texts(res.evals[p].values), o}, shape));
    };
    const int generation = es.generation();
    const double best_so_far = have_best ? res.evals[res.best].score.objective : NAN;
    if (opt.on_progress)
      pool.on_progress = [&](const sweep::Progress& b) {
        opt.on_progress(TuneProgress{generation, first, max_points, b, best_so_far, elapsed()});
      };
    if (!todo.empty()) {
      const sweep::JobFn job = [&](std::size_t j) {
        return sweep::run_point(member_spec(spec, res.evals[j / K].values, static_cast<int>(j % K)), 0);
      };
      sweep::run_pool(todo, job, pool);
      res.runs_run += todo.size();
    }
    // Score and rank; ties keep the order asked (stable).
    for (std::size_t p = first; p < first + lam; ++p)
      res.evals[p].score = score(res.evals[p].members, spec.objective, spec.constraints, spec.aggregate);
    std::vector<int> ranking(lam);
    std::iota(ranking.begin(), ranking.end(), 0);
    std::stable_sort(ranking.begin(), ranking.end(), [&](int a, int b) {
      return better(res.evals[first + static_cast<std::size_t>(a)].score, res.evals[first + static_cast<std::size_t>(b)].score);
    });
    const std::size_t gen_best = first + static_cast<std::size_t>(ranking.front());
    if (!have_best || better(res.evals[gen_best].score, res.evals[res.best].score)) res.best = gen_best;
    have_best = true;
    es.tell(ranking);
    if (opt.on_progress) {
      sweep::Progress b;  // the generation's, replayed members too
      b.total = b.done = lam * K;
      for (std::size_t p = first; p < first + lam; ++p)
        for (const auto& m : res.evals[p].members) {
          b.diverged += m.status == sweep::RunStatus::diverged;
          b.failed += m.status == sweep::RunStatus::failed || m.status == sweep::RunStatus::timed_out;
        }
      opt.on_progress(TuneProgress{generation, res.evals.size(), max_points, b,
                                   res.evals[res.best].score.feasible ? res.evals[res.best].score.objective : NAN,
                                   elapsed()});
    }
  }
  res.generations = es.generation();
  return res;
}

// ---- output ------------------------------------------------------------------------------

void write_tune_h5(const std::string& path, const TuneSpec& spec, const TuneResult& r) {
  io::h5_init();
  io::AtomicFile out(path);
  const hid_t f = io::h5_create_private(out.temp_path());
  using io::h5_attr;
  h5_attr(f, "kind", std::string("racsim tune"));
  h5_attr(f, "Conventions", std::string(io::kCfConventions));
  h5_attr(f, "racsim_version", r.version);
  h5_attr(f, "tune_id", r.id);
  h5_attr(f, "scenario", r.scenario_yaml);
  h5_attr(f, "scenario_source", spec.base.source);
  std::vector<std::string> overrides;
  for (const auto& s : spec.base.sets) overrides.push_back("--set " + s);
  h5_attr(f, "overrides", join(overrides, "\n"));
  h5_attr(f, "seed", spec.base.base_seed);
  h5_attr(f, "seeds", static_cast<std::uint64_t>(spec.seeds));
  std::vector<std::string> ptexts;
  for (const auto& p : spec.params) ptexts.push_back(p.text());
  h5_attr(f, "params", join(ptexts, "\n"));
  h5_attr(f, "objective", spec.objective.text());
  h5_attr(f, "constraints", spec.constraints.text());
  h5_attr(f, "aggregate", std::string(aggregate_name(spec.aggregate)));
  h5_attr(f, "optimizer", std::string("cma-es"));
  h5_attr(f, "optimizer_seed", spec.opt_seed);
  h5_attr(f, "popsize", static_cast<std::uint64_t>(r.evals.empty() ? 0 : r.evals.size() / std::max(r.generations, 1)));
  h5_attr(f, "sigma0", &spec.sigma0, 1);
  h5_attr(f, "xtol", &spec.xtol, 1);
  h5_attr(f, "max_evals", static_cast<std::uint64_t>(spec.max_evals));
  h5_attr(f, "stop_reason", r.stop_reason);
  h5_attr(f, "generations", static_cast<std::uint64_t>(r.generations));
  h5_attr(f, "points", static_cast<std::uint64_t>(r.evals.size()));
  h5_attr(f, "best_point", static_cast<std::uint64_t>(r.best));

  // /points: one row per evaluated point.
  const std::size_t n = r.evals.size(), d = spec.params.size();
  std::vector<std::uint64_t> point(n), gen(n), feasible(n);
  std::vector<double> obj(n), viol(n), unit;
  std::vector<std::string> reason(n);
  for (std::size_t i = 0; i < n; ++i) {
    const auto& e = r.evals[i];
    point[i] = e.point;
    gen[i] = static_cast<std::uint64_t>(e.generation);
    feasible[i] = e.score.feasible ? 1 : 0;
    obj[i] = e.score.objective;
    viol[i] = e.score.violation;
    reason[i] = e.score.reason;
    unit.insert(unit.end(), e.unit.begin(), e.unit.end());
  }
  const hid_t g = io::h5_check(H5Gcreate2(f, "points", H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT), "group points");
  // On the netCDF dimensions `point` (/points/point) and, for the unit-cube coordinates, `param`
  // (the tuned keys), as the sweep's /runs is on `run` (docs/output.md, "Dimensions").
  std::vector<std::string> keys;
  for (const auto& p : spec.params) keys.push_back(p.path);
  io::H5Dims dims;
  dims.rows = io::h5_put_open(g, "point", H5T_STD_U64LE, H5T_NATIVE_UINT64, point.data(), n, 0,
                              {nullptr, "the point's index, in evaluation order"});
  io::h5_make_dimension(dims.rows, "point");
  dims.cols = io::h5_string_dimension(g, "param", keys, "tuned key");
  io::h5_put(g, "generation", H5T_STD_U64LE, H5T_NATIVE_UINT64, gen.data(), n, 0,
             {nullptr, "CMA-ES generation of the point"}, dims);
  io::h5_put(g, "feasible", H5T_STD_U64LE, H5T_NATIVE_UINT64, feasible.data(), n, 0,
             {nullptr, "1 when every member met the constraints (docs/design.md)"}, dims);
  io::h5_put_doubles(g, "objective", obj, 0,
                     {nullptr, "the objective index over the members, in the units of its terms (docs/design.md); NaN "
                               "when a member did not complete"},
                     dims);
  io::h5_put_doubles(g, "violation", viol, 0, {"1", "how far the point is from feasible (0: feasible; docs/design.md)"},
                     dims);
  io::h5_put_strings(g, "reason", reason, {nullptr, "why the point is infeasible (empty when feasible)"}, dims);
  io::h5_put_doubles(g, "unit", unit, static_cast<hsize_t>(d), {"1", "the point in the search's unit cube, per tuned key"},
                     dims);
  const hid_t vg = io::h5_check(H5Gcreate2(g, "values", H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT), "group values");
  for (std::size_t p = 0; p < d; ++p) {
    std::vector<double> v(n);
    for (std::size_t i = 0; i < n; ++i) v[i] = r.evals[i].values[p];
    const std::string unit_text = io::key_unit(keys[p]);
    const bool parsable = !unit_text.empty() && unit_text.find_first_of(", ") == std::string::npos;  // not prose
    io::h5_put_doubles(vg, keys[p], v, 0,
                       {parsable ? unit_text.c_str() : nullptr,
                        "the value of " + keys[p] + (parsable || unit_text.empty() ? "" : " (" + unit_text + ")")},
                       dims);
  }
  H5Dclose(dims.rows), H5Dclose(dims.cols);
  H5Gclose(vg), H5Gclose(g);

  // /runs: every member run, as a sweep's rows (index = point * seeds + member).
  sweep::SweepTable t;
  t.joints = r.joints;
  t.contact = r.contact;
  for (const auto& p : spec.params) t.paths.push_back(p.path);
  for (const auto& e : r.evals)
    for (std::size_t k = 0; k < e.members.size(); ++k)
      t.rows.push_back(sweep::SweepRow{e.point * e.members.size() + k, value_texts(e.values), e.members[k]});
  sweep::write_rows_h5(f, "runs", t);

  // /best: the best point.
  if (!r.evals.empty()) {
    const auto& b = r.evals[r.best];
    const hid_t bg = io::h5_check(H5Gcreate2(f, "best", H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT), "group best");
    h5_attr(bg, "point", static_cast<std::uint64_t>(b.point));
    h5_attr(bg, "feasible", static_cast<std::uint64_t>(b.score.feasible ? 1 : 0));
    h5_attr(bg, "objective", &b.score.objective, 1);
    h5_attr(bg, "assignments", join(assignments(spec, b.values), "\n"));
    h5_attr(bg, "scenario", tuned_scenario_yaml(spec, r));
    for (std::size_t p = 0; p < d; ++p) h5_attr(bg, spec.params[p].path.c_str(), &b.values[p], 1);
    H5Gclose(bg);
  }
  if (H5Fclose(f) < 0) io::h5_fail("close " + path);
  out.commit();
}

std::string tuned_scenario_yaml(const TuneSpec& spec, const TuneResult& r) {
  const auto& b = r.evals.at(r.best);
  io::LoadOptions o;
  o.sets = spec.base.sets;
  for (const auto& a : assignments(spec, b.values)) o.sets.push_back(a);
  o.seed = spec.base.base_seed;
  const sim::Scenario s = io::load_scenario_text(spec.base.scenario_text, spec.base.source, o);
  std::ostringstream h;
  h << "# Tuned by racsim " << r.version << " (tune " << r.id << ") from " << spec.base.source << "\n";
  for (const auto& set : spec.base.sets) h << "#   --set " << set << "\n";
  h << "# objective " << spec.objective.text() << " (" << aggregate_name(spec.aggregate) << " over " << spec.seeds
    << " seed(s)); constraints: " << spec.constraints.text() << "\n";
  h << "# best of " << r.evals.size() << " points (" << r.runs_run + r.runs_replayed << " runs): "
    << (b.score.feasible ? "objective " + format_number(b.score.objective) : "infeasible: " + b.score.reason) << "\n";
  for (const auto& a : assignments(spec, b.values)) h << "#   " << a << "\n";
  return h.str() + io::to_yaml(s);
}

std::vector<double> scenario_start(const TuneSpec& spec) {
  io::LoadOptions o;
  o.sets = spec.base.sets;
  const YAML::Node root = YAML::Load(io::to_yaml(io::load_scenario_text(spec.base.scenario_text, spec.base.source, o)));
  std::vector<double> start;
  for (const auto& p : spec.params) {
    YAML::Node cur = root;
    std::stringstream ss(p.path);
    for (std::string part; std::getline(ss, part, '.') && cur;) {
      YAML::Node next;
      const bool index = !part.empty() && part.find_first_not_of("0123456789") == std::string::npos;
      if (cur.IsMap()) next = cur[part];
      else if (cur.IsSequence() && index && std::stoul(part) < cur.size()) next = cur[std::stoul(part)];
      else if (cur.IsScalar() && index) next = cur;  // a scalar gain stands for every joint
      cur.reset(next);
    }
    double v = NAN;
    if (cur && cur.IsScalar()) {
      char* end = nullptr;
      v = std::strtod(cur.Scalar().c_str(), &end);
      if (*end) v = NAN;
    }
    start.push_back(std::isfinite(v) ? p.unit(v) : 0.5);
  }
  return start;
}

}  // namespace racsim::design
