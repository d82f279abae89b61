#include "json.h"

#include <cmath>
#include <cstdlib>
#include <nlohmann/json.hpp>

#include "racsim/analysis/analyze.h"
#include "racsim/core/version.h"
#include "racsim/design/ablate.h"
#include "racsim/design/tune.h"
#include "racsim/io/scenario_yaml.h"
#include "racsim/sim/ensemble.h"
#include "racsim/sim/simulation.h"
#include "racsim/sweep/bound.h"
#include "racsim/sweep/predict.h"
#include "racsim/sweep/sweep.h"

namespace racsim::app::json {

namespace {

using Json = nlohmann::ordered_json;  // the keys in the order written

/// A number; NaN and infinities (no JSON number) as null.
Json number(double x) { return std::isfinite(x) ? Json(x) : Json(nullptr); }
Json numbers(const double* v, int n) {
  Json a = Json::array();
  for (int i = 0; i < n; ++i) a.push_back(number(v[i]));
  return a;
}
Json text_or_null(const std::string& s) { return s.empty() ? Json(nullptr) : Json(s); }

/// A grid value as the user gave it: a number when it is one, else the text (integrator.method=rk45).
Json value(const std::string& s) {
  char* end = nullptr;
  const double x = std::strtod(s.c_str(), &end);
  if (!s.empty() && end == s.c_str() + s.size() && std::isfinite(x)) return x;
  return s;
}

/// Every metric of m, as racsim run --json names them: a per-joint metric as an array.
template <class M>
void put_metrics(Json& o, const M& m) {
  sim::for_each_metric(m, [&](const char* name, int width, bool per_joint, const char*, const double* v) {
    o[name] = per_joint ? numbers(v, width) : number(*v);
  });
}

/// The "expect" value: null without an expect: section.
Json expect(bool has_expect, const std::vector<std::string>& fails) {
  if (!has_expect) return nullptr;
  Json o;
  o["passed"] = fails.empty();
  o["failed"] = fails;
  return o;
}

/// The document on one line; text that is not UTF-8 (a file name's bytes) replaced, not thrown on.
std::string finish(Json& o) {
  o["racsim_version"] = version();
  return o.dump(-1, ' ', false, Json::error_handler_t::replace);
}

Json outcome(const sweep::RunOutcome& r, int joints) {
  Json o;
  o["status"] = sweep::run_status_name(r.status);
  o["diverged_time"] = r.status == sweep::RunStatus::diverged ? number(r.diverged_time) : Json(nullptr);
  o["reason"] = text_or_null(r.reason);
  if (r.status == sweep::RunStatus::completed || r.status == sweep::RunStatus::diverged) {
    sim::Metrics m = r.metrics;
    m.dof = joints;
    put_metrics(o, m);
  }
  o["seed"] = r.seed;
  return o;
}

}  // namespace

std::string run(const sim::Scenario& s, const sim::RunResult& r, const std::vector<std::string>& fails,
                const std::string& source, const std::string& output) {
  Json o;
  o["status"] = sim::status_name(r.status);
  o["diverged_time"] = r.status == sim::Status::diverged ? number(r.diverged_time) : Json(nullptr);
  o["reason"] = text_or_null(r.reason);
  put_metrics(o, r.metrics);
  o["steps"] = r.steps;
  o["substeps"] = r.substeps;
  o["seed"] = r.seed;
  o["scenario"] = s.name;
  o["output"] = output;
  o["expect"] = expect(s.expect.has_value(), fails);
  o["source"] = source;
  return finish(o);
}

std::string ensemble(const sim::Scenario& s, const sweep::SweepSpec& spec, const sweep::SweepTable& t,
                     const sim::EnsembleStats& st, const std::vector<std::string>& fails, const std::string& output,
                     const std::string& csv) {
  Json o;
  o["seeds"] = spec.seeds;
  o["base_seed"] = spec.base_seed;
  o["completed"] = st.completed;
  o["diverged"] = st.diverged;
  o["failed"] = st.failed;
  o["p_diverged"] = number(st.p_diverged);
  o["p_diverged_interval"] = {number(st.p_interval.lo), number(st.p_interval.hi)};
  for (std::size_t q = 0; q < sim::kQuantileLevels.size(); ++q) {
    Json m;
    put_metrics(m, st.quantile[q]);
    m["diverged_time"] = number(st.diverged_time[q]);
    o[sim::kQuantileNames[q]] = std::move(m);
  }
  o["scenario"] = s.name;
  o["output"] = output;
  o["expect"] = expect(s.expect.has_value(), fails);
  Json diverged = Json::array();  // the first five, as the text prints them
  for (const auto& r : t.rows)
    if (r.outcome.status == sweep::RunStatus::diverged && diverged.size() < 5) diverged.push_back(r.outcome.seed);
  o["diverged_seeds"] = std::move(diverged);
  o["csv"] = csv;
  o["source"] = spec.source;
  return finish(o);
}

std::string check(const sim::Scenario& s, const std::string& source, const std::vector<std::string>& report,
                  bool resolved) {
  Json o;
  o["valid"] = true;
  o["scenario"] = s.name;
  o["source"] = source;
  o["report"] = report;
  Json warnings = Json::array();
  for (const auto& line : report)
    if (const auto at = line.find("warning: "); at != std::string::npos)  // the scenario's own are among them
      warnings.push_back(line.substr(at + 9));
  o["warnings"] = std::move(warnings);
  o["resolved"] = resolved ? Json(io::to_yaml(s)) : Json(nullptr);
  return finish(o);
}

std::string analysis(const analysis::Analysis& a, const std::string& output) {
  Json o;
  o["stable"] = a.stable();
  o["verdict"] = a.verdict();
  o["margin"] = number(-a.largest_non_neutral);
  o["lambda_star"] = number(a.largest_non_neutral);
  o["lambda_max"] = number(a.largest);
  o["lambda_loop"] = number(a.largest_loop);
  o["resolution"] = number(a.resolution);
  o["convergence"] = number(a.convergence);
  o["lambda_neutral"] = number(a.largest_neutral);
  o["undecided"] = a.undecided();
  o["neutral"] = a.neutral;
  o["diverged"] = a.diverged;
  o["rho_max"] = number(a.rho_max);
  o["rho_max_t"] = number(a.rho_max_t);
  o["rho_first_unstable"] = a.rho_first_unstable ? number(*a.rho_first_unstable) : Json(nullptr);
  o["noise_removed"] = a.noise_removed;
  o["states"] = a.states;
  o["from"] = number(a.from);
  o["to"] = number(a.to);
  o["hyperperiod"] = number(a.hyperperiod);
  Json ex = Json::array(), fl = Json::array();
  for (const auto& e : a.exponents) ex.push_back(number(e.value));
  for (const auto& f : a.floquet) fl.push_back(number(std::abs(f.value)));
  o["exponents"] = std::move(ex);
  o["floquet_abs"] = std::move(fl);
  o["maps"] = a.maps;
  o["kinked_maps"] = a.kinked_maps;
  o["unresolved_maps"] = a.unresolved_maps;
  o["plant_steps"] = a.plant_steps;
  o["scenario"] = a.scenario.name;
  o["output"] = text_or_null(output);
  return finish(o);
}

std::string sweep(const sweep::SweepTable& t, const sweep::Tally& y, const std::string& output, const std::string& csv) {
  const std::size_t* n = y.status;
  Json o;
  o["runs"] = y.rows;
  o["completed"] = n[0];
  o["diverged"] = n[1];
  o["failed"] = n[2];
  o["timed_out"] = n[3];
  o["total_runs"] = t.total;
  o["shard"] = t.shard;
  o["paths"] = t.paths;
  o["seeds"] = t.seeds;
  if (t.seeds) {  // P(diverged) per point: its range, as the text line gives it
    const double lo = y.p_diverged_min, hi = y.p_diverged_max;
    o["points"] = y.points;
    o["p_diverged_min"] = lo <= hi ? number(lo) : Json(nullptr);
    o["p_diverged_max"] = lo <= hi ? number(hi) : Json(nullptr);
  }
  o["id"] = t.id;
  o["output"] = output;
  o["csv"] = csv;
  return finish(o);
}

std::string csv_metadata(const sweep::SweepTable& t, const std::string& csv_name) {
  Json o;
  o["@context"] = "http://www.w3.org/ns/csvw";
  o["url"] = csv_name;
  o["dc:title"] = "racsim sweep summary, one row per run";
  o["dc:source"] = t.source;
  o["dc:identifier"] = t.id;  // the sweep id, as the HDF5 summary's sweep_id
  o["dialect"] = {{"header", true}};
  Json cols = Json::array();
  for (const auto& c : sweep::csv_columns(t.paths, t.shape(), t.margin, t.e_unit, t.u_unit)) {
    Json col;
    col["titles"] = c.name;
    col["dc:description"] = c.description;
    if (!c.datatype.empty()) col["datatype"] = c.datatype;
    if (!c.units.empty()) col["schema:unitText"] = c.units;  // a UDUNITS-2 string, as the HDF5 units
    cols.push_back(std::move(col));
  }
  o["tableSchema"] = {{"columns", std::move(cols)}};
  o["racsim_version"] = t.version.empty() ? version() : t.version;
  return o.dump(1, ' ', false, Json::error_handler_t::replace) + "\n";
}

std::string dry_run(std::size_t checked, std::size_t total, const std::string& shard, const std::string& output) {
  Json o;
  o["valid"] = true;
  o["checked"] = checked;
  o["total_runs"] = total;
  o["shard"] = shard;
  o["output"] = output;
  return finish(o);
}

std::string bound(const sweep::BoundSpec& b, const std::vector<sweep::BoundRow>& rows,
                  const std::vector<sweep::PredictRow>& predicted, const char* criterion, bool measured,
                  const std::string& output) {
  Json o;
  o["param"] = b.params;
  Json units = Json::array();
  for (const auto& k : b.params) units.push_back(io::key_unit(k));
  o["param_units"] = std::move(units);
  o["lo"] = number(b.lo);
  o["hi"] = number(b.hi);
  o["log"] = b.log;
  Json grid = Json::array();
  for (const auto& ax : b.sweep.grid.axes()) grid.push_back({{"path", ax.path}, {"units", io::key_unit(ax.path)}});
  o["grid"] = std::move(grid);
  o["probability"] = b.probability ? number(*b.probability) : Json(nullptr);
  o["seeds"] = b.sweep.seeds;
  o["predict_criterion"] = criterion ? Json(criterion) : Json(nullptr);
  Json points = Json::array();
  int failed = 0;
  for (const auto& r : rows) {
    Json p;
    p["index"] = r.index;
    Json values;
    const auto& axes = b.sweep.grid.axes();
    for (std::size_t k = 0; k < r.values.size() && k < axes.size(); ++k) values[axes[k].path] = value(r.values[k]);
    p["values"] = values.is_null() ? Json::object() : std::move(values);
    if (measured) {
      p["critical"] = number(r.critical);
      p["bounded"] = number(r.bounded);
      p["unbounded"] = number(r.unbounded);
      p["rising"] = r.rising;
      if (b.probability) {
        p["critical_lo"] = number(r.critical_lo);
        p["critical_hi"] = number(r.critical_hi);
      }
    }
    p["runs"] = r.runs;
    p["failed"] = r.failed;
    p["note"] = r.note;
    if (criterion && r.index < predicted.size()) {
      const auto& pr = predicted[r.index];
      p["predicted"] = {{"critical", number(pr.critical)},     {"stable", number(pr.stable)},
                        {"unstable", number(pr.unstable)},     {"margin_lo", number(pr.margin_lo)},
                        {"margin_hi", number(pr.margin_hi)},   {"analyses", pr.analyses},
                        {"plant_steps", pr.plant_steps},       {"note", text_or_null(pr.note)}};
    }
    failed += r.failed;
    points.push_back(std::move(p));
  }
  o["points"] = std::move(points);
  o["failed"] = failed;
  o["output"] = text_or_null(output);
  return finish(o);
}

std::string tune(const design::TuneSpec& t, const design::TuneResult& res, std::size_t failed_runs,
                 const std::string& output, const std::string& scenario_output) {
  Json o;
  o["objective"] = t.objective.text();
  o["aggregate"] = design::aggregate_name(t.aggregate);
  o["seeds"] = t.seeds;
  o["points"] = res.evals.size();
  o["runs"] = res.runs_run + res.runs_replayed;
  o["replayed"] = res.runs_replayed;
  o["generations"] = res.generations;
  o["stop_reason"] = res.stop_reason;
  const auto& best = res.evals.at(res.best);
  Json values;
  for (std::size_t k = 0; k < t.params.size() && k < best.values.size(); ++k) values[t.params[k].path] = number(best.values[k]);
  o["best"] = {{"point", best.point},
               {"generation", best.generation},
               {"feasible", best.score.feasible},
               {"objective", number(best.score.objective)},
               {"reason", text_or_null(best.score.reason)},
               {"values", values.is_null() ? Json::object() : std::move(values)}};
  o["failed_runs"] = failed_runs;
  o["output"] = output;
  o["scenario_output"] = text_or_null(scenario_output);
  return finish(o);
}

std::string ablate(const design::AblateSpec& spec, const design::AblateResult& res, const std::string& output) {
  auto variant = [&](const design::Variant& v) {
    Json o;
    o["variant"] = v.label();
    o["removed"] = v.removed;
    o["status"] = v.refused.empty() ? sweep::run_status_name(v.outcome.status) : "refused";
    o["refused"] = text_or_null(v.refused);
    o["objective"] = number(v.objective);
    o["ratio"] = number(v.objective / res.full.objective);  // to the full law's
    if (v.refused.empty()) {
      Json r = outcome(v.outcome, res.joints);
      r.erase("status");
      o.update(r);
    }
    // The timing (design/ablate.h): an unresolved difference is null (NaN), never a number below
    // the resolution; "resolved" says which.
    const auto& t = v.time;
    o["timing"] = std::isnan(t.run_median)
                      ? Json(nullptr)
                      : Json{{"run_per_step", number(t.run_median)},
                             {"saved_per_step", {{"median", number(t.saved_median)},
                                                 {"lo", number(t.saved_lo)},
                                                 {"hi", number(t.saved_hi)}}},
                             {"resolved", t.resolved},
                             {"resolution", number(t.resolution)},
                             {"repeats", t.repeats},
                             {"units", "s of CPU time per control step"}};
    return o;
  };
  Json o;
  o["objective"] = spec.objective.text();
  o["factor"] = number(spec.factor);
  Json blocks = Json::array();
  for (const auto& b : res.blocks) blocks.push_back({{"name", b.name}, {"what", b.what}});
  o["blocks"] = std::move(blocks);
  o["full"] = variant(res.full);
  Json single = Json::array(), elim = Json::array();
  for (const auto& v : res.single) single.push_back(variant(v));
  for (const auto& v : res.elimination) elim.push_back(variant(v));
  o["single"] = std::move(single);
  o["elimination"] = std::move(elim);
  o["stop_reason"] = res.stop_reason;
  o["output"] = text_or_null(output);
  return finish(o);
}

}  // namespace racsim::app::json
