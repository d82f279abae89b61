#include "racsim/design/ablate.h"

#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <map>
#include <set>
#include <sstream>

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

/// "adaptive_feedback.2" -> ("adaptive_feedback", 2); ("feedback", -1) for a name without index.
std::pair<std::string, int> split_index(const std::string& b) {
  const auto dot = b.rfind('.');
  if (dot == std::string::npos) return {b, -1};
  return {b.substr(0, dot), std::stoi(b.substr(dot + 1))};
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
      b.push_back({"extra_adaptation." + std::to_string(j), "adaptation filter " + std::to_string(j + 2)});
  }
  if (c.feedback) b.push_back({"feedback", "the feedback O(s) y"});
  if (c.integral) b.push_back({"integral", "the integral K2 f"});
  for (std::size_t j = 0; j < c.adaptive_feedback.size(); ++j)
    b.push_back({"adaptive_feedback." + std::to_string(j), "adaptive feedback block " + std::to_string(j + 1)});
  if (c.flexibility) b.push_back({"flexibility", "the flexibility compensator"});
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
    } else if (b == "feedback" || b == "integral" || b == "flexibility") {
      need(b.c_str());
      ctl.remove(b);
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
    if (r == "feedforward" && (b == "adaptation" || b == "rho" || is_part(b) || b.rfind("extra_adaptation.", 0) == 0))
      return true;
    if (r == "adaptation" && b.rfind("extra_adaptation.", 0) == 0) return true;
  }
  return false;
}

std::string key_of(std::vector<std::string> removed) {
  std::sort(removed.begin(), removed.end());
  return join(removed, ",");
}

/// The thread CPU time of one empty timed interval (two clock reads), the median of many.
double clock_overhead() {
  std::vector<double> d(2001);
  for (auto& x : d) {
    const double a = sim::thread_cpu_seconds();
    x = sim::thread_cpu_seconds() - a;
  }
  std::nth_element(d.begin(), d.begin() + 1000, d.end());
  return d[1000];
}

ControllerTime time_controller(const std::string& yaml, const std::string& source, int repeats) {
  ControllerTime t;
  if (repeats <= 0) return t;
  t.clock_overhead = clock_overhead();
  const sim::Scenario s = io::load_scenario_text(yaml, source);
  std::vector<double> per_step;
  auto& clock = sim::controller_clock();
  for (int k = 0; k < repeats; ++k) {
    clock = sim::ControllerClock{true, 0, 0};
    sim::simulate(s, nullptr);
    t.samples = clock.samples;
    if (clock.samples > 0) per_step.push_back(clock.seconds / static_cast<double>(clock.samples) - t.clock_overhead);
  }
  clock = sim::ControllerClock{};
  if (per_step.empty()) return t;
  std::sort(per_step.begin(), per_step.end());
  const std::size_t n = per_step.size();
  t.median = n % 2 ? per_step[n / 2] : 0.5 * (per_step[n / 2 - 1] + per_step[n / 2]);
  t.min = per_step.front();
  t.max = per_step.back();
  return t;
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
  spec.objective.value(sim::Metrics(res.joints));  // --Q and --R fit the plant's joints (InputError)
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

  // The controller's time per step, one variant after another in this process.
  auto timed = [&](Variant& v) {
    if (v.refused.empty()) v.time = time_controller(v.yaml, source, spec.repeats);
  };
  timed(res.full);
  for (auto& v : res.single) timed(v);
  for (auto& v : res.elimination) {
    const auto it = std::find_if(res.single.begin(), res.single.end(), [&](const Variant& s) { return s.removed == v.removed; });
    if (it != res.single.end()) v.time = it->time;
    else timed(v);
  }
  return res;
}

std::string ablate_csv(const AblateResult& r) {
  std::ostringstream s;
  const int n = r.joints;
  s << "table,variant,removed,status,reason,objective,objective_ratio,max_abs_e,rms_e,rms_u";
  for (const char* m : {"max_abs_e", "rms_e", "rms_u"})
    for (int j = 1; j <= n; ++j) s << "," << m << "_" << j;
  s << ",controller_s_per_step_median,controller_s_per_step_min,controller_s_per_step_max,control_steps,clock_overhead_s\n";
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
    s << "," << num(v.time.median) << "," << num(v.time.min) << "," << num(v.time.max) << "," << v.time.samples << "," << num(v.time.clock_overhead) << "\n";
  };
  line("full", r.full);
  for (const auto& v : r.single) line("single", v);
  for (const auto& v : r.elimination) line("elimination", v);
  return s.str();
}

}  // namespace racsim::design
