#pragma once
// The second phase of reading a scenario: the checks that need its plant (the
// number of joints n, the parameters an event may change, the regressors it
// offers). The loader (io/scenario_yaml.cpp) runs them after the strict read,
// on an archive that locates key paths from the top of the file: A offers
// check(ok, key, msg), check_choice(value, choices, key) and has_path(key).

#include <algorithm>
#include <cmath>
#include <iterator>
#include <stdexcept>
#include <string>
#include <vector>

#include "racsim/sim/plants.h"
#include "racsim/sim/scenario.h"
#include "racsim/sim/task_reference.h"

namespace racsim::sim {

/// A task trajectory's checks (docs/task_space.md): plant type serial with a tool, the task rows
/// (as many as the n joints), the seed's size; then the whole path, every integrator step (the
/// IK converges, the task rows of J stay above ik.sigma_min).
template <class A>
void task_checks(const Scenario& s, A& a, int n) {
  const auto& tt = *s.task_trajectory;
  a.check(s.plant.type == "serial", "task_trajectory",
          "a task trajectory is for plant type serial (found " + s.plant.type + ")");
  a.check(s.plant.tool.has_value(), "task_trajectory",
          "a task trajectory needs plant.tool (the frame it moves: plant.tool: {link: ..., xyz: [...]})");
  bool rows_ok = true;
  try {
    model::task_rows(tt.components, n);
  } catch (const std::invalid_argument& e) {
    rows_ok = false;
    a.check(false, tt.components.empty() ? "task_trajectory" : "task_trajectory.components", e.what());
  }
  const bool seed_ok = !tt.ik.q_seed || tt.ik.q_seed->size() == static_cast<std::size_t>(n);
  a.check(seed_ok, "task_trajectory.ik.q_seed", "expected " + std::to_string(n) + " values, one per joint");
  if (s.plant.type != "serial" || !s.plant.tool || !rows_ok || !seed_ok) return;  // an archive that only collects
  if (const auto p = task_path_problem(s)) a.check(false, p->key, p->message);
}

/// Returns the plant's warnings (usable but physically odd data).
template <class A>
std::vector<std::string> plant_checks(const Scenario& s, A& a) {
  const PlantKind& kind = plant_kind(s.plant.type);
  std::vector<std::string> warnings;
  if (kind.problems)
    for (const auto& p : kind.problems(s)) {
      if (p.error) a.check(false, p.key, p.message);
      warnings.push_back(p.message);
    }
  const int n = kind.joints(s);
  const auto un = static_cast<std::size_t>(n);
  const std::string joints = std::to_string(n) + (n == 1 ? " joint" : " joints");
  const std::string per_joint = "expected " + std::to_string(n) + (n == 1 ? " value" : " values, one per joint") +
                                " (plant type " + s.plant.type + " has " + joints + ")";
  const std::string diag = "expected a scalar or " + std::to_string(n) + " values, one per joint (plant type " +
                           s.plant.type + " has " + joints + ")";
  // The contact (docs/contact.md): a surface for a serial arm's tool frame, a sensor for the contact.
  if (s.environment) {
    a.check(s.plant.type == "serial", "environment",
            "an environment is for plant type serial (found plant type " + s.plant.type + ")");
    a.check(s.plant.type != "serial" || s.plant.tool.has_value(), "environment",
            "an environment acts on the tool frame: give plant.tool {link, xyz, rpy}");
  }
  a.check(!s.ft_sensor || s.environment.has_value(), "ft_sensor",
          "a force/torque sensor measures the contact: give an environment");
  a.check(!a.has_path("trajectory") || s.trajectory.size() == un, "trajectory",
          "expected one entry per joint (plant type " + s.plant.type + " has " + joints + ")");
  a.check(!s.initial.q || s.initial.q->size() == un, "initial.q", per_joint);
  a.check(s.initial.qd.empty() || s.initial.qd.size() == un, "initial.qd", per_joint);
  const bool siso_scheme = control::is_siso_scheme(s.controller.scheme);
  // The msd takes chapter 2's schemes and the blocks schemes that need no regressor.
  a.check(siso_scheme ? kind.siso : !(kind.siso && s.controller.feedforward), "controller.scheme",
          kind.siso ? "plant type " + s.plant.type +
                          " takes scheme str or mrac, or a scheme without a feedforward (pd, pid, decentralized)"
                    : "schemes str and mrac are for plant type msd");
  const bool comp = s.controller.flexibility.has_value();
  a.check(kind.flexible == comp, kind.flexible ? "controller.scheme" : "controller.flexibility",
          kind.flexible ? "plant type " + s.plant.type +
                              " needs a flexibility compensator (scheme flexible, or composite with flexibility)"
                        : "the flexibility compensator is for the flexible-joint plants");
  const std::pair<const char*, const Diag*> per[] = {{"saturation", &s.saturation},
                                                     {"noise.q", &s.noise.q},
                                                     {"noise.qd", &s.noise.qd},
                                                     {"noise.quantization.q", &s.noise.quantization.q},
                                                     {"noise.quantization.qd", &s.noise.quantization.qd},
                                                     {"disturbance.constant", &s.disturbance.constant}};
  for (const auto& [key, d] : per) a.check(d->fits(n), key, diag);
  if (s.disturbance.sine) a.check(s.disturbance.sine->amplitude.fits(n), "disturbance.sine.amplitude", diag);
  if (kind.flexible) {
    const std::pair<const char*, const Diag*> flex[] = {
        {"plant.N", &s.plant.N}, {"plant.Ja", &s.plant.Ja}, {"plant.Ba", &s.plant.Ba},
        {"plant.Kc", &s.plant.Kc}, {"plant.Fc", &s.plant.Fc}};
    for (const auto& [key, d] : flex) a.check(d->fits(n), key, diag);
  }
  if (s.controller.needs_task_signals()) {  // task_motion, force, impedance, admittance, project: at a tool
    const bool serial = s.plant.type == "serial";
    a.check(serial && s.plant.tool, serial ? "plant" : "plant.type",
            std::string("the task-space laws (task_motion, force, impedance, admittance, task_space.project; scheme ") +
                s.controller.scheme + ") act at a tool frame: they need plant type serial with a plant.tool" +
                (serial ? "" : ", found plant type " + s.plant.type));
  }
  if (s.controller.force_blocks())  // force, admittance: the wrench of a sensor on a contact
    a.check(s.ft_sensor && s.environment, s.ft_sensor ? "environment" : "ft_sensor",
            std::string("the force loop (force, admittance; scheme ") + s.controller.scheme +
                ") reads a force/torque sensor: it needs an ft_sensor and an environment to touch");
  const auto params = kind.event_parameters(s);
  for (std::size_t i = 0; i < s.events.size(); ++i)
    a.check_choice(s.events[i].param, params, "events." + std::to_string(i) + ".param");
  if (kind.positive_parameters) {  // the events in time order leave masses and lengths positive
    auto value = kind.positive_parameters(s);
    std::vector<std::size_t> order(s.events.size());
    for (std::size_t i = 0; i < order.size(); ++i) order[i] = i;
    std::stable_sort(order.begin(), order.end(), [&](std::size_t x, std::size_t y) { return s.events[x].t < s.events[y].t; });
    for (const std::size_t i : order) {
      const EventConfig& e = s.events[i];
      for (auto& [name, v] : value) {
        if (name != e.param) continue;
        const char* how = e.set ? "set" : e.scale ? "scale" : "add";
        apply_op(v, e.set ? ParamOp::set : e.scale ? ParamOp::scale : ParamOp::add, e.set ? *e.set : e.scale ? *e.scale : *e.add);
        a.check(v > 0 && std::isfinite(v), "events." + std::to_string(i) + "." + how,
                "the event leaves " + name + " at " + format_short(v, 6) + " from t = " + format_number(e.t) +
                    " s; it must stay positive and finite");
      }
    }
  }
  // The regressor, and the sizes of every gain.
  int m = -1;
  if (const auto& ff = s.controller.feedforward) {
    const auto family = kind.regressors ? kind.regressors(s) : nullptr;
    a.check(family != nullptr, "controller.feedforward", "plant type " + s.plant.type + " offers no regressor");
    auto names = family->names();
    names.push_back("auto");
    a.check_choice(ff->regressor, names, "controller.feedforward.regressor");
    a.check(ff->compensate.empty() || family->partial_models(), "controller.feedforward.compensate",
            "leaving parts of the model out needs a serial arm's regressor (plant type serial or flexible_serial)");
    m = family->make(ff->regressor == "auto" ? family->default_for(s.controller.scheme) : ff->regressor)->size();
  }
  s.controller.size_checks(a, "controller.", n, m);
  if (s.expect) {
    // A contact metric's statement needs an environment.
    auto contact = [](const char* name) {
      return std::any_of(std::begin(kContactMetrics), std::end(kContactMetrics),
                         [&](const char* c) { return std::string(name) == c; });
    };
    const std::string touch = "a contact metric: the run needs an environment to touch";
    for (const auto& m : s.expect->entries())
      a.check(!*m.bounds || !contact(m.name) || s.environment.has_value(), std::string("expect.") + m.name, touch);
    if (const auto& x = s.expect->ensemble)
      for (const auto& m : x->entries())
        a.check(!*m.bounds || !contact(m.name) || s.environment.has_value(), std::string("expect.ensemble.") + m.name,
                touch);
    for (const auto& m : s.expect->entries()) {
      if (!m.per_joint || !*m.bounds) continue;
      for (const char* which : {"below", "above"}) {
        const auto& d = std::string(which) == "below" ? (*m.bounds)->below : (*m.bounds)->above;
        a.check(!d || d->fits(n), std::string("expect.") + m.name + "." + which, diag);
      }
    }
    if (const auto& x = s.expect->ensemble)
      for (const auto& m : x->entries()) {
        if (!m.per_joint || !*m.bounds) continue;
        for (const auto& [level, b] : (*m.bounds)->given())
          for (const auto* d : {&b->below, &b->above})
            a.check(!*d || (*d)->fits(n), std::string("expect.ensemble.") + m.name + "." + level, diag);
      }
  }
  if (s.task_trajectory) task_checks(s, a, n);
  // A force loop presses on the surface where the reference brings the tool (docs/contact.md).
  if (s.plant.type == "serial" && s.plant.tool && s.environment && s.environment->plane)
    if (const auto p = surface_reach_problem(s)) a.check(false, p->key, p->message);
  return warnings;
}

}  // namespace racsim::sim
