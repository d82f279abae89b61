#include "racsim/design/ablate.h"

#include <yaml-cpp/yaml.h>

#include <time.h>

#include <algorithm>
#include <chrono>
#include <functional>
#include <map>
#include <random>
#include <set>
#include <sstream>

#include "racsim/core/cpu_time.h"
#include "racsim/core/error.h"
#include "racsim/core/strings.h"
#include "racsim/core/version.h"
#include "racsim/io/scenario_yaml.h"
#include "racsim/sim/scheduler.h"
#include "racsim/sim/simulation.h"

namespace racsim::design {

namespace {

const std::vector<std::string> kParts{"inertia", "coriolis", "gravity", "friction"};

bool is_part(const std::string& b) { return std::find(kParts.begin(), kParts.end(), b) != kParts.end(); }

// The numbered blocks' names are the run file's: input/adaptive_feedback_1 is the first adaptive
// feedback block (item 0 of controller.adaptive_feedback), controller/feedforward/x_bar_2 the
// estimate of the first extra adaptation filter (item 0 of controller.extra_adaptation).
constexpr int kFirstAdaptiveFeedback = 1, kFirstExtraAdaptation = 2;

/// "adaptive_feedback_3" -> ("adaptive_feedback", 2), the item of its list; ("feedback", -1) for a
/// block that is not numbered (or a number below the first).
std::pair<std::string, int> split_index(const std::string& b) {
  for (const auto& [list, first] : {std::pair<std::string, int>{"adaptive_feedback", kFirstAdaptiveFeedback},
                                    std::pair<std::string, int>{"extra_adaptation", kFirstExtraAdaptation}}) {
    const std::string prefix = list + "_";
    if (b.size() > prefix.size() && b.compare(0, prefix.size(), prefix) == 0 &&
        b.find_first_not_of("0123456789", prefix.size()) == std::string::npos && b.size() - prefix.size() < 6) {
      const int item = std::stoi(b.substr(prefix.size())) - first;
      return {list, item >= 0 ? item : -1};
    }
  }
  return {b, -1};
}

/// The list `key` of the controller without the items in `drop`.
void drop_items(YAML::Node ctl, const char* key, const std::set<int>& drop) {
  if (drop.empty() || !ctl[key]) return;
  YAML::Node kept(YAML::NodeType::Sequence);
  const YAML::Node list = ctl[key];
  for (std::size_t i = 0; i < list.size(); ++i)
    if (!drop.count(static_cast<int>(i))) kept.push_back(list[i]);
  if (kept.size() == 0) ctl.remove(key);
  else ctl[key] = kept;
}

}  // namespace

std::vector<AblateBlock> removable_blocks(const sim::Scenario& s) {
  const auto& c = s.controller;
  std::vector<AblateBlock> b;
  if (c.feedforward) {
    b.push_back({"feedforward", "the model W x_bar with its adaptation"});
    if (c.adaptation) b.push_back({"adaptation", "the adaptation (x_bar held at x_bar(0))"});
    if (c.feedforward->rho > 0) b.push_back({"rho", "the model feedback rho M y"});
    if (s.plant.type == "serial" || s.plant.type == "flexible_serial") {
      const std::vector<std::string> what{"the inertia compensation M a", "the Coriolis and centripetal compensation C v",
                                          "the gravity compensation g", "the friction compensation f"};
      const auto& comp = c.feedforward->compensate;
      for (std::size_t i = 0; i < kParts.size(); ++i)
        if (comp.empty() || std::find(comp.begin(), comp.end(), kParts[i]) != comp.end()) b.push_back({kParts[i], what[i]});
    }
    for (std::size_t j = 0; j < c.extra_adaptation.size(); ++j)
      b.push_back({"extra_adaptation_" + std::to_string(j + kFirstExtraAdaptation),
                   "adaptation filter " + std::to_string(j + kFirstExtraAdaptation) + " (x_bar_" +
                       std::to_string(j + kFirstExtraAdaptation) + ")"});
  }
  if (c.feedback) b.push_back({"feedback", "the feedback O(s) y"});
  if (c.integral) b.push_back({"integral", "the integral K2 f"});
  for (std::size_t j = 0; j < c.adaptive_feedback.size(); ++j)
    b.push_back({"adaptive_feedback_" + std::to_string(j + kFirstAdaptiveFeedback),
                 "adaptive feedback block " + std::to_string(j + kFirstAdaptiveFeedback)});
  if (c.flexibility) b.push_back({"flexibility", "the flexibility compensator"});
  if (c.task_motion) b.push_back({"task_motion", "the motion directions' PD S (Kp e_x + Kd e_v)"});
  if (c.force) b.push_back({"force", "the force loop (I - S)(F_d + Kf e_F + Ki int e_F - Kd v)"});
  if (c.force && c.force->stiffness)
    b.push_back({"stiffness_estimate", "the estimate of the environment's stiffness (gains at K_ref)"});
  if (c.impedance) b.push_back({"impedance", "the impedance K e_x + D e_v + F_d"});
  if (c.admittance) b.push_back({"admittance", "the admittance and its joint PD"});
  if (c.task_space && c.task_space->project)
    b.push_back({"projection", "the joint signals' projection onto the motion directions (task_space.project)"});
  return b;
}

std::string without_blocks(const std::string& resolved_yaml, const std::vector<std::string>& removed) {
  YAML::Node root = YAML::Load(resolved_yaml);
  YAML::Node ctl = root["controller"];
  ctl["scheme"] = "composite";
  std::set<int> extra, adaptive;
  std::vector<std::string> parts_removed;
  for (const auto& b : removed) {
    const auto [name, index] = split_index(b);
    auto need = [&](const char* key) {
      if (!ctl[key]) throw InputError("ablate: " + b + " is not a block of the controller (it has no " + key + ")");
    };
    if (name == "extra_adaptation" && index >= 0) {
      need("extra_adaptation");
      extra.insert(index);
    } else if (name == "adaptive_feedback" && index >= 0) {
      need("adaptive_feedback");
      adaptive.insert(index);
    } else if (b == "feedforward") {
      need("feedforward");
      for (const char* k : {"feedforward", "adaptation", "extra_adaptation"}) ctl.remove(k);
    } else if (b == "adaptation") {
      need("adaptation");
      ctl["adaptation"]["P"] = 0;
      ctl["adaptation"].remove("normalize");
      ctl.remove("extra_adaptation");
    } else if (b == "rho") {
      need("feedforward");
      ctl["feedforward"]["rho"] = 0;
      ctl["feedforward"].remove("rho_task");
    } else if (is_part(b)) {
      need("feedforward");
      parts_removed.push_back(b);
    } else if (b == "feedback" || b == "integral" || b == "flexibility" || b == "task_motion" || b == "force" ||
               b == "impedance" || b == "admittance") {
      need(b.c_str());
      ctl.remove(b);
    } else if (b == "stiffness_estimate") {
      if (!ctl["force"] || !ctl["force"]["stiffness"])
        throw InputError("ablate: stiffness_estimate is not a block of the controller (it has no force.stiffness)");
      ctl["force"].remove("stiffness");
    } else if (b == "projection") {
      need("task_space");
      ctl["task_space"]["project"] = false;
    } else {
      throw InputError("ablate: unknown block \"" + b + "\"");
    }
  }
  drop_items(ctl, "extra_adaptation", extra);
  drop_items(ctl, "adaptive_feedback", adaptive);
  if (!parts_removed.empty() && ctl["feedforward"]) {
    std::vector<std::string> have = ctl["feedforward"]["compensate"] ? ctl["feedforward"]["compensate"].as<std::vector<std::string>>()
                                                                     : kParts;
    if (have.empty()) have = kParts;
    std::vector<std::string> keep;
    for (const auto& p : have)
      if (std::find(parts_removed.begin(), parts_removed.end(), p) == parts_removed.end()) keep.push_back(p);
    if (keep.empty()) throw InputError("every part of W x_bar removed: that is the block feedforward");
    ctl["feedforward"]["compensate"] = keep;
  }
  // The tasks that no longer run a block go too (a task given in the file must run one).
  std::set<std::string> used;
  auto use = [&](const YAML::Node& block, const char* key, const char* default_task) {
    if (!block) return;
    used.insert(block[key] ? block[key].as<std::string>() : std::string(default_task));
  };
  use(ctl["feedforward"], "task", "feedforward");
  if (ctl["feedforward"] && ctl["feedforward"]["rho_task"]) use(ctl["feedforward"], "rho_task", "");
  if (ctl["adaptation"] && ctl["adaptation"]["task"]) use(ctl["adaptation"], "task", "");
  use(ctl["feedback"], "task", "feedback");
  use(ctl["integral"], "task", "feedback");
  use(ctl["flexibility"], "task", "flexibility");
  for (const char* k : {"task_motion", "force", "impedance", "admittance"}) use(ctl[k], "task", "feedback");
  if (ctl["adaptive_feedback"])
    for (const auto& af : ctl["adaptive_feedback"]) use(af, "task", "feedback");
  if (ctl["tasks"] && ctl["tasks"].IsMap()) {
    std::vector<std::string> unused;
    for (const auto& t : ctl["tasks"])
      if (!used.count(t.first.as<std::string>())) unused.push_back(t.first.as<std::string>());
    for (const auto& t : unused) ctl["tasks"].remove(t);
  }
  YAML::Emitter e;
  e << root;
  return std::string(e.c_str()) + "\n";
}

std::string Variant::label() const {
  if (removed.empty()) return "full";
  std::string s;
  for (const auto& b : removed) s += "-" + b;
  return s;
}

namespace {

/// Which blocks a removed one takes with it (they cannot be removed after it).
bool subsumed(const std::string& b, const std::vector<std::string>& removed) {
  for (const auto& r : removed) {
    if (r == b) return true;
    const bool extra = split_index(b).first == "extra_adaptation";
    if (r == "feedforward" && (b == "adaptation" || b == "rho" || is_part(b) || extra)) return true;
    if (r == "adaptation" && extra) return true;
    if (r == "force" && b == "stiffness_estimate") return true;
  }
  return false;
}

std::string key_of(std::vector<std::string> removed) {
  std::sort(removed.begin(), removed.end());
  return join(removed, ",");
}

/// One whole run of a scenario in this thread: its thread CPU time and its control steps.
struct TimedRun {
  double seconds = 0;
  long steps = 0;
  bool diverged = false;
};

TimedRun time_run(const sim::Scenario& s) {
  TimedRun r;
  const double t0 = thread_cpu_seconds();
  const sim::RunResult res = sim::simulate(s, nullptr);
  r.seconds = thread_cpu_seconds() - t0;
  r.steps = res.samples;  // the instants at which some task sampled: the control steps
  r.diverged = res.status != sim::Status::completed;
  return r;
}

double median_of(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  const std::size_t n = v.size();
  return n % 2 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}

/// The 90 % percentile-bootstrap interval of the median of v: 2000 resamples with replacement,
/// from a fixed seed (the same repeats give the same interval).
std::pair<double, double> bootstrap_median(const std::vector<double>& v) {
  constexpr int kResamples = 2000;
  std::mt19937_64 rng(0x5eed);
  std::uniform_int_distribution<std::size_t> pick(0, v.size() - 1);
  std::vector<double> medians(kResamples), r(v.size());
  for (double& m : medians) {
    for (double& x : r) x = v[pick(rng)];
    m = median_of(r);
  }
  std::sort(medians.begin(), medians.end());
  return {medians[kResamples / 20], medians[kResamples - 1 - kResamples / 20]};
}

/// The clock's resolution (CLOCK_THREAD_CPUTIME_ID), s.
double clock_resolution() {
  timespec ts{};
  clock_getres(CLOCK_THREAD_CPUTIME_ID, &ts);
  return static_cast<double>(ts.tv_sec) + 1e-9 * static_cast<double>(ts.tv_nsec);
}

/// The timing phase (ablate.h): every repeat runs the full law, each variant, and the full law
/// again, one after another in this thread; a variant's saving in a repeat is the mean of the two
/// full runs' time per step less its own; reported are the median over the repeats and its
/// bootstrap interval. The resolution is the typical difference of the full
/// law against itself: the median over the repeats of its two runs' |difference|, at least the
/// clock's resolution per step.
void time_variants(Variant& full, const std::vector<Variant*>& variants, const std::string& source, int repeats,
                   const std::function<void(const sweep::Progress&)>& on_progress) {
  if (repeats <= 0) return;
  const auto t_start = std::chrono::steady_clock::now();
  sweep::Progress progress;
  progress.total = static_cast<std::size_t>(repeats) * (variants.size() + 2);
  auto step = [&](bool diverged) {
    ++progress.done;
    if (diverged) ++progress.diverged;
    progress.elapsed = std::chrono::duration<double>(std::chrono::steady_clock::now() - t_start).count();
    progress.running = progress.done < progress.total ? 1 : 0;
    if (on_progress) on_progress(progress);
  };
  if (on_progress) {
    progress.running = 1;
    on_progress(progress);
  }
  const sim::Scenario full_s = io::load_scenario_text(full.yaml, source);
  std::vector<sim::Scenario> scen;
  for (const Variant* v : variants) scen.push_back(io::load_scenario_text(v->yaml, source));
  std::vector<double> full_per_step, self_diff;
  std::vector<std::vector<double>> per_step(variants.size()), diff(variants.size());
  long full_steps = 0;
  std::vector<long> steps(variants.size(), 0);
  time_run(full_s);  // a warm-up, not counted: the first run pays for the cold caches and pages
  for (int k = 0; k < repeats; ++k) {
    const TimedRun before = time_run(full_s);
    step(before.diverged);
    std::vector<TimedRun> runs;
    for (std::size_t i = 0; i < scen.size(); ++i) {
      runs.push_back(time_run(scen[i]));
      step(runs.back().diverged);
    }
    const TimedRun after = time_run(full_s);
    step(after.diverged);
    full_steps = before.steps;
    if (before.steps <= 0) continue;
    const double fb = before.seconds / static_cast<double>(before.steps);
    const double fa = after.seconds / static_cast<double>(after.steps);
    full_per_step.push_back(0.5 * (fb + fa));
    self_diff.push_back(std::abs(fa - fb));
    for (std::size_t i = 0; i < runs.size(); ++i) {
      steps[i] = runs[i].steps;
      if (runs[i].steps <= 0) continue;
      const double v = runs[i].seconds / static_cast<double>(runs[i].steps);
      per_step[i].push_back(v);
      diff[i].push_back(0.5 * (fb + fa) - v);  // the time saved by removing the blocks
    }
  }
  if (full_per_step.empty()) return;
  const double resolution =
      std::max(median_of(self_diff), clock_resolution() / static_cast<double>(std::max(full_steps, 1L)));
  full.time = ControllerTime{};
  full.time.run_median = median_of(full_per_step);
  full.time.resolution = resolution;
  full.time.samples = full_steps;
  full.time.repeats = static_cast<int>(full_per_step.size());
  for (std::size_t i = 0; i < variants.size(); ++i) {
    ControllerTime& t = variants[i]->time;
    t = ControllerTime{};
    t.samples = steps[i];
    t.resolution = resolution;
    if (diff[i].empty()) continue;
    t.repeats = static_cast<int>(diff[i].size());
    t.run_median = median_of(per_step[i]);
    const double med = median_of(diff[i]);
    const auto [lo, hi] = bootstrap_median(diff[i]);
    // Resolved: the median beyond the resolution and its interval on one side of 0.
    t.resolved = std::abs(med) > resolution && (lo > 0 || hi < 0);
    if (t.resolved) {
      t.saved_median = med;
      t.saved_lo = lo;
      t.saved_hi = hi;
    }
  }
}

}  // namespace

AblateResult ablate(const AblateSpec& spec, const sweep::PoolOptions& pool) {
  AblateResult res;
  res.version = version();
  io::LoadOptions o;
  o.sets = spec.base.sets;
  o.seed = spec.base.base_seed;
  o.limits = spec.base.limits;
  const sim::Scenario base = io::load_scenario_text(spec.base.scenario_text, spec.base.source, o);
  res.scenario_yaml = io::to_yaml(base);
  res.joints = sim::joints(base);
  res.blocks = removable_blocks(base);
  // --Q and --R fit the plant's joints, a contact term its environment (InputError).
  spec.objective.value(sim::Metrics(res.joints, base.environment.has_value()));
  const std::string& source = spec.base.source;

  std::map<std::string, Variant> cache;  // by the sorted removed set
  // Runs the variants not run yet, in parallel; returns them in the order asked.
  auto run = [&](const std::vector<std::vector<std::string>>& sets) {
    std::vector<std::string> keys;
    std::vector<std::size_t> todo;
    std::vector<Variant*> pending;
    for (const auto& removed : sets) {
      const std::string key = key_of(removed);
      keys.push_back(key);
      if (cache.count(key)) continue;
      Variant v;
      v.removed = removed;
      try {
        v.yaml = without_blocks(res.scenario_yaml, removed);
        io::LoadOptions lo;
        lo.limits = spec.base.limits;
        io::load_scenario_text(v.yaml, source, lo);  // the scenario rules must accept it
      } catch (const InputError& e) {
        v.refused = e.what();
        v.yaml.clear();
      }
      Variant& stored = cache[key] = std::move(v);
      if (stored.refused.empty()) {
        todo.push_back(pending.size());
        pending.push_back(&stored);
      }
    }
    if (!todo.empty()) {
      sweep::PoolOptions p = pool;
      p.on_done = {};
      const auto outcomes = sweep::run_pool(
          todo,
          [&](std::size_t i) {
            io::LoadOptions lo;
            lo.limits = spec.base.limits;
            lo.limits->max_log_bytes = HUGE_VAL;
            return sweep::run_scenario(io::load_scenario_text(pending[i]->yaml, source, lo));
          },
          p);
      for (std::size_t k = 0; k < todo.size(); ++k) {
        Variant& v = *pending[todo[k]];
        v.outcome = outcomes[k];
        if (v.outcome.status == sweep::RunStatus::completed) v.objective = spec.objective.value(v.outcome.metrics);
      }
    }
    std::vector<Variant> out;
    for (const auto& k : keys) out.push_back(cache.at(k));
    return out;
  };

  std::vector<std::vector<std::string>> sets{{}};
  for (const auto& b : res.blocks) sets.push_back({b.name});
  auto first = run(sets);
  res.full = first.front();
  res.single.assign(first.begin() + 1, first.end());
  if (res.full.outcome.status != sweep::RunStatus::completed)
    throw InputError("ablate: the full law does not complete (" + res.full.outcome.reason +
                     "): there is nothing to compare the variants with");
  const double limit = spec.factor * res.full.objective;

  // Greedy backward elimination.
  std::vector<std::string> removed;
  while (true) {
    std::vector<std::vector<std::string>> cand;
    for (const auto& b : res.blocks)
      if (!subsumed(b.name, removed)) {
        cand.push_back(removed);
        cand.back().push_back(b.name);
      }
    if (cand.empty()) {
      res.stop_reason = "every block removed";
      break;
    }
    const auto vs = run(cand);
    const Variant* pick = nullptr;
    for (const auto& v : vs)
      if (v.refused.empty() && v.outcome.status == sweep::RunStatus::completed && v.objective <= limit &&
          (!pick || v.objective < pick->objective))
        pick = &v;
    if (!pick) {
      res.stop_reason = "no further removal keeps the run completed within " + format_number(spec.factor) +
                        " times the full law's index (" + format_short(limit, 4) + ")";
      break;
    }
    removed = pick->removed;
    res.elimination.push_back(*pick);
  }

  // The timing phase: whole runs of each variant reported, interleaved with the full law's, in
  // this thread (an elimination step already among the single removals is not timed twice). A
  // variant that diverges is not timed: its run is shorter, the setup's share of it larger.
  std::vector<Variant*> timed;
  for (auto& v : res.single)
    if (v.refused.empty() && v.outcome.status == sweep::RunStatus::completed) timed.push_back(&v);
  std::vector<Variant*> again;  // elimination steps that are single removals: their time copied
  for (auto& v : res.elimination) {
    const auto it = std::find_if(res.single.begin(), res.single.end(), [&](const Variant& s) { return s.removed == v.removed; });
    if (it != res.single.end()) again.push_back(&v);
    else timed.push_back(&v);
  }
  time_variants(res.full, timed, source, spec.repeats, spec.on_timing_progress);
  for (Variant* v : again) {
    const auto it = std::find_if(res.single.begin(), res.single.end(), [&](const Variant& s) { return s.removed == v->removed; });
    v->time = it->time;
  }
  return res;
}

std::string ablate_csv(const AblateResult& r) {
  std::ostringstream s;
  const int n = r.joints;
  s << "table,variant,removed,status,reason,objective,objective_ratio,max_abs_e,rms_e,rms_u";
  for (const char* m : {"max_abs_e", "rms_e", "rms_u"})
    for (int j = 1; j <= n; ++j) s << "," << m << "_" << j;
  s << ",run_s_per_step,saved_s_per_step_median,saved_s_per_step_lo,saved_s_per_step_hi,saved_resolved,"
       "resolution_s_per_step,control_steps,timing_repeats\n";
  Objective emax, erms, urms;
  emax.terms = {{1, "max_abs_e"}};
  erms.terms = {{1, "rms_e"}};
  urms.terms = {{1, "rms_u"}};
  auto num = [](double x) { return std::isnan(x) ? std::string() : format_number(x); };
  auto line = [&](const char* table, const Variant& v) {
    std::string reason = v.refused.empty() ? v.outcome.reason : v.refused;
    for (char& c : reason)
      if (c == ',' || c == '"' || c == '\n') c = ';';
    const bool ran = v.refused.empty();
    const bool done = ran && v.outcome.status == sweep::RunStatus::completed;
    s << table << "," << v.label() << "," << join(v.removed, ";") << ","
      << (ran ? run_status_name(v.outcome.status) : "refused") << "," << reason << "," << num(v.objective) << ","
      << num(done ? v.objective / r.full.objective : NAN);
    const auto& m = v.outcome.metrics;
    const bool have = ran && m.dof == n;
    s << "," << (have && done ? num(emax.value(m)) : "") << "," << (have && done ? num(erms.value(m)) : "") << ","
      << (have && done ? num(urms.value(m)) : "");
    for (const JVec* vec : {&m.max_abs_e, &m.rms_e, &m.rms_u})
      for (int j = 0; j < n; ++j) s << "," << (have && done ? num((*vec)(j)) : "");
    const ControllerTime& t = v.time;
    s << "," << num(t.run_median) << "," << num(t.saved_median) << "," << num(t.saved_lo) << "," << num(t.saved_hi) << ","
      << (t.resolved ? 1 : 0) << "," << num(t.resolution) << "," << t.samples << "," << t.repeats << "\n";
  };
  line("full", r.full);
  for (const auto& v : r.single) line("single", v);
  for (const auto& v : r.elimination) line("elimination", v);
  return s.str();
}

}  // namespace racsim::design
