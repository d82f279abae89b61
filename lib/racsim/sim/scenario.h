#pragma once
// A scenario: everything one run needs. Plain structs with in-class defaults;
// each visit() names its keys once, for the strict YAML reader, the YAML
// writer (the resolved scenario stored in every output) and the key lister.
// docs/scenario.md documents every key.

#include <array>
#include <cmath>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "racsim/control/config.h"
#include "racsim/core/diag.h"
#include "racsim/core/strings.h"
#include "racsim/model/environment.h"
#include "racsim/model/inverse_kinematics.h"
#include "racsim/model/plant_config.h"
#include "racsim/model/trajectory.h"
#include "racsim/sim/ft_sensor.h"

namespace racsim::sim {

struct InitialConfig {
  std::optional<std::vector<double>> q;  ///< rad; default r(0)
  std::vector<double> qd;                ///< rad/s; empty: at rest (resolve() writes the n zeros)
  template <class A>
  void visit(A& a) {
    a("q", q, Spec::any("rad"));
    a("qd", qd, Spec::any("rad/s"));  // sizes are checked against the plant (Scenario)
  }
};

/// At time t, plant parameter `param` := set, *= scale or += add (exactly one).
struct EventConfig {
  double t = 0.0;
  std::string param;
  std::optional<double> set, scale, add;
  template <class A>
  void visit(A& a) {
    a("t", t, Spec::nonnegative("s"));
    a("param", param);
    a("set", set);
    a("scale", scale);
    a("add", add);
    const int n = (a.has("set") ? 1 : 0) + (a.has("scale") ? 1 : 0) + (a.has("add") ? 1 : 0);
    a.check(n == 1, "param", "an event needs exactly one of set, scale, add");
  }
};

struct QuantizationConfig {
  Diag q = 0.0;   ///< rad, position resolution (0 = none)
  Diag qd = 0.0;  ///< rad/s, velocity resolution (0 = none)
  template <class A>
  void visit(A& a) {
    a("q", q, Spec::nonnegative("rad"));
    a("qd", qd, Spec::nonnegative("rad/s"));
  }
};

struct NoiseConfig {
  std::string type = "uniform";  ///< uniform (amplitude = max magnitude) or gaussian (amplitude = std dev)
  Diag q = 0.0;                  ///< rad
  Diag qd = 0.0;                 ///< rad/s
  std::uint64_t seed = 1;
  QuantizationConfig quantization;
  template <class A>
  void visit(A& a) {
    a("type", type, Spec::one_of({"uniform", "gaussian"}));
    a("q", q, Spec::nonnegative("rad"));
    a("qd", qd, Spec::nonnegative("rad/s"));
    a("seed", seed);
    a("quantization", quantization);
  }
};

struct IntegratorConfig {
  std::string method = "auto";  ///< resolve(): rk45_adaptive for the flexible arm, else rk45
  double step = 0.0005;  ///< s, must divide every task period
  double rtol = 1e-8;    ///< rk45_adaptive: relative tolerance of each sub-step
  double atol = 1e-10;   ///< rk45_adaptive: absolute tolerance (rad, rad/s)
  template <class A>
  void visit(A& a) {
    a("method", method, Spec::one_of({"auto", "rk45", "rk4", "rk45_adaptive"}));
    a("step", step, Spec::positive("s"));
    a("rtol", rtol, Spec::positive());
    a("atol", atol, Spec::positive());
  }
};

struct LoggingConfig {
  std::optional<double> period;  ///< s; default: the fastest task period
  std::string compression = "none";  ///< of the HDF5 datasets: none, or deflate (shuffle + deflate level 1)
  template <class A>
  void visit(A& a) {
    a("period", period, Spec::positive("s"));
    a("compression", compression, Spec::one_of({"none", "deflate"}));
  }
};

struct LimitsConfig {
  double e_max = 3.141592653589793;          ///< rad: |e_i| beyond this is divergence
  double xbar_norm_max = 1e4;    ///< ‖x̄‖ beyond this is divergence
  /// N·m (N for the mass-spring-damper): an applied |u_i| beyond this is divergence (the
  /// onset of bursts, where the runaway limits above come much later; none by default)
  double u_max = HUGE_VAL;
  /// N·m (N): an applied input that changes by more than this from one instant to the next is
  /// divergence: a bound on the input's high-frequency content (a smooth input changes by a few
  /// N·m per sample, a burst by its whole swing; none by default)
  double du_max = HUGE_VAL;
  template <class A>
  void visit(A& a) {
    a("e_max", e_max, Spec::positive("rad").inf_allowed());
    a("xbar_norm_max", xbar_norm_max, Spec::positive().inf_allowed());
    a("u_max", u_max, Spec::positive("N*m").inf_allowed());
    a("du_max", du_max, Spec::positive("N*m").inf_allowed());
  }
};

struct MetricsConfig {
  double settle_time = 0.0;   ///< s: error metrics start here
  double drift_window = 0.25; ///< fraction of the duration, at the end, for the ‖x̄‖ trend
  template <class A>
  void visit(A& a) {
    a("settle_time", settle_time, Spec::nonnegative("s"));
    a("drift_window", drift_window, Spec::positive().at_most(1.0));
  }
};

/// Bounds on one metric: below and/or above, a scalar or one value per joint.
struct Bound {
  std::optional<Diag> below, above;
  template <class A>
  void visit(A& a) {
    a("below", below, Spec::any().inf_allowed());
    a("above", above, Spec::any().inf_allowed());
    if (below && above && !below->values.empty() && !above->values.empty()) {  // x > above and x < below: no value can meet both when above >= below
      bool possible = true;
      const std::size_t n = std::max(below->values.size(), above->values.size());
      for (std::size_t i = 0; i < n; ++i)
        possible = possible && above->values[std::min(i, above->values.size() - 1)] <
                                   below->values[std::min(i, below->values.size() - 1)];
      a.check(possible, "above", "expected below the bound `below` (no value is above and below them)");
    }
  }
};

/// Bounds on the quantiles of one metric over a seed ensemble (sim/ensemble.h).
struct QuantileBounds {
  std::optional<Bound> min, q05, q50, q95, max;
  template <class A>
  void visit(A& a) {
    a("min", min);
    a("q05", q05);
    a("q50", q50);
    a("q95", q95);
    a("max", max);
  }
  /// Each given bound, by its quantile's name.
  std::vector<std::pair<const char*, const Bound*>> given() const {
    std::vector<std::pair<const char*, const Bound*>> out;
    const std::pair<const char*, const std::optional<Bound>*> all[] = {
        {"min", &min}, {"q05", &q05}, {"q50", &q50}, {"q95", &q95}, {"max", &max}};
    for (const auto& [name, b] : all)
      if (*b) out.emplace_back(name, &**b);
    return out;
  }
};

/// The metrics an expectation bounds, each with bounds B: a Bound on one run, QuantileBounds
/// over a seed ensemble. Per-joint metrics take 1 or n values (Scenario::plant_checks), the
/// scalar ones one.
template <class B>
struct MetricBounds {
  std::optional<B> max_abs_e, rms_e, max_abs_u, peak_xbar_norm, max_integrator_error, drift, saturated, rms_u, int_e2,
      int_u2, diverged_time;
  /// The contact's (a plant with an environment, sim/metrics.h).
  std::optional<B> force_error_max, force_error_rms, free_error_max, free_error_rms, impact_peak, contact_losses;
  /// Every metric, by name, in metrics.h's order (the divergence time last), and whether it is per joint.
  struct Entry {
    const char* name;
    const std::optional<B>* bounds;
    bool per_joint;
  };
  std::array<Entry, 17> entries() const {
    return {{{"max_abs_e", &max_abs_e, true},
             {"rms_e", &rms_e, true},
             {"max_abs_u", &max_abs_u, true},
             {"peak_xbar_norm", &peak_xbar_norm, false},
             {"max_integrator_error", &max_integrator_error, false},
             {"drift", &drift, false},
             {"saturated", &saturated, false},
             {"rms_u", &rms_u, true},
             {"int_e2", &int_e2, true},
             {"int_u2", &int_u2, true},
             {"diverged_time", &diverged_time, false},
             {"force_error_max", &force_error_max, false},
             {"force_error_rms", &force_error_rms, false},
             {"free_error_max", &free_error_max, false},
             {"free_error_rms", &free_error_rms, false},
             {"impact_peak", &impact_peak, false},
             {"contact_losses", &contact_losses, false}}};
  }
  template <class A>
  void visit_metrics(A& a) {
    a("max_abs_e", max_abs_e);
    a("rms_e", rms_e);
    a("max_abs_u", max_abs_u);
    a("peak_xbar_norm", peak_xbar_norm);
    a("max_integrator_error", max_integrator_error);
    a("drift", drift);
    a("saturated", saturated);
    a("rms_u", rms_u);
    a("int_e2", int_e2);
    a("int_u2", int_u2);
    a("diverged_time", diverged_time);
    a("force_error_max", force_error_max);
    a("force_error_rms", force_error_rms);
    a("free_error_max", free_error_max);
    a("free_error_rms", free_error_rms);
    a("impact_peak", impact_peak);
    a("contact_losses", contact_losses);
  }
};

/// Statements over a seed ensemble (`racsim run --seeds N`): checked on the ensemble's
/// statistics, not on one run; a plain run does not check them.
struct EnsembleExpect : MetricBounds<QuantileBounds> {
  std::optional<std::uint64_t> seeds;  ///< the fewest members the statements are made over
  std::optional<Bound> p_diverged;     ///< on the whole Wilson 95 % interval of P(diverged)
  template <class A>
  void visit(A& a) {
    a("seeds", seeds);
    a("p_diverged", p_diverged);
    visit_metrics(a);
    a.check(!seeds || *seeds >= 1, "seeds", "expected at least 1");
    if (p_diverged)
      for (const auto* d : {&p_diverged->below, &p_diverged->above})
        a.check(!*d || ((*d)->values.size() == 1 && (*d)->values[0] >= 0 && (*d)->values[0] <= 1), "p_diverged",
                "expected one probability in [0, 1]");
    for (const auto& m : entries()) {
      if (m.per_joint || !*m.bounds) continue;
      for (const auto& [level, b] : (*m.bounds)->given())
        for (const auto* d : {&b->below, &b->above})
          a.check(!*d || (*d)->values.size() == 1, std::string(m.name) + "." + level, "expected one value");
    }
  }
};

/// Expectations checked after the run (`racsim run` exits 3 if one fails).
struct ExpectConfig : MetricBounds<Bound> {
  std::optional<std::string> status;  ///< completed or diverged
  std::optional<EnsembleExpect> ensemble;  ///< over seeds: checked by `racsim run --seeds N`
  template <class A>
  void visit(A& a) {
    a("status", status, Spec::one_of({"completed", "diverged"}));
    visit_metrics(a);
    a("ensemble", ensemble);
    for (const auto& m : entries()) {
      if (m.per_joint || !*m.bounds) continue;
      for (const char* which : {"below", "above"}) {
        const auto& d = std::string(which) == "below" ? (*m.bounds)->below : (*m.bounds)->above;
        a.check(!d || d->values.size() == 1, std::string(m.name) + "." + which, "expected one value");
      }
    }
  }
};

struct Scenario {
  std::string name = "unnamed";
  std::string description;
  double duration = 10.0;  ///< s
  model::PlantConfig plant;
  InitialConfig initial;
  /// One entry per joint; not given: the zero reference for every joint (resolve() sizes it).
  std::vector<model::JointTrajectoryConfig> trajectory{2};
  /// The tool frame's reference, turned into the joint reference by the IK (docs/task_space.md);
  /// instead of `trajectory`, plant type serial with a plant.tool.
  std::optional<model::TaskReferenceConfig> task_trajectory;
  std::vector<EventConfig> events;
  model::DisturbanceConfig disturbance;
  Diag saturation = HUGE_VAL;  ///< N·m per joint, .inf = none
  NoiseConfig noise;
  control::ControllerConfig controller = control::ControllerConfig::preset("slotine_li");
  IntegratorConfig integrator;
  LoggingConfig logging;
  LimitsConfig limits;
  MetricsConfig metrics;
  std::optional<ExpectConfig> expect;
  std::optional<model::EnvironmentConfig> environment;  ///< a surface the tool touches (docs/contact.md)
  std::optional<FtSensorConfig> ft_sensor;              ///< a wrist force/torque sensor (docs/contact.md)
  /// The plant's warnings found when the scenario was loaded (not a key).
  std::vector<std::string> warnings;

  template <class A>
  void visit(A& a) {
    a("name", name);
    a("description", description);
    a("duration", duration, Spec::positive("s"));
    a("plant", plant);
    a("initial", initial);
    if (!A::kWriting || !task_trajectory) a("trajectory", trajectory);  // with a task trajectory: the IK's
    a("task_trajectory", task_trajectory);
    a("events", events);
    a("disturbance", disturbance);
    a("saturation", saturation, Spec::positive("N*m").inf_allowed());
    a("noise", noise);
    a("controller", controller);
    a("integrator", integrator);
    a("logging", logging);
    a("limits", limits);
    a("metrics", metrics);
    a("environment", environment);
    a("ft_sensor", ft_sensor);
    a("expect", expect);
    cross_checks(a);
  }

 private:
  // The checks that need no plant; the plant's (joint counts, parameters, the
  // scheme it takes) are plant_checks() in sim/plant_checks.h.
  template <class A>
  void cross_checks(A& a) {
    const double h = integrator.step;
    // An instant that must be a whole number of steps (at least `least`); reported at the
    // key the user wrote: the instant's, or integrator.step when the instant is a default.
    auto steps_check = [&](double T, const std::string& key, const std::string& what, long least) {
      const bool ok = is_multiple(T, h) && std::round(T / h) >= static_cast<double>(least);
      const std::string need = least > 0 ? "a positive multiple" : "a multiple";
      if (a.has_path(key) || !a.has_path("integrator.step"))
        a.check(ok, key, "expected " + need + " of integrator.step (" + format_number(h) + " s)" + what);
      else
        a.check(ok, "integrator.step",
                "expected a step that divides " + key + " (" + format_number(T) + " s, not given: the default)" +
                    (least > 0 ? ", at most that long" : ""));
    };
    for (const auto& [name, task] : controller.tasks.items)
      steps_check(task.period, "controller.tasks." + name + ".period", "", 1);
    steps_check(duration, "duration", "", 1);
    if (logging.period) steps_check(*logging.period, "logging.period", "", 1);
    for (std::size_t i = 0; i < events.size(); ++i)
      steps_check(events[i].t, "events." + std::to_string(i) + ".t", " (events act at instants)", 0);
    a.check(metrics.settle_time < duration, "metrics.settle_time", "expected less than duration");
    if (ft_sensor) steps_check(ft_sensor->period, "ft_sensor.period", " (the sensor samples at instants)", 1);
    a.check(!task_trajectory || !a.has("trajectory"), "task_trajectory",
            "give trajectory (joint space) or task_trajectory, not both");
  }

 public:
  static bool is_multiple(double T, double h) {
    const double r = T / h;
    return std::abs(r - std::round(r)) <= 1e-9 * std::max(1.0, r);
  }
};

/// An instant as its integer count of integrator steps (SPEC 8: every task period,
/// event time and the duration is a multiple of the step).
inline long ticks(double t, double step) { return std::lround(t / step); }

/// Fills what the scenario leaves to be derived: the regressor of "auto", x̄(0)
/// values from "zero"/"true"/fractions (from the plant at t = 0), K_nt from K_nc,
/// the trajectory (zero) and the per-joint values given as scalars where the
/// output states one per joint, initial q from r(0), the logging period (fastest
/// task), integrator.method `auto` (the plant type's: rk45_adaptive for the
/// flexible arms, else rk45). The result is what the output file stores.
void resolve(Scenario& s);

/// The number of joints of the scenario's plant (1 for the mass-spring-damper).
int joints(const Scenario& s);

/// For a resolved scenario: a warning when its explicit fixed step cannot resolve
/// the plant's stiffest rate (the flexible arm's actuator friction Fc kf / Ja), the
/// step at which a fixed-step run turns unstable or silently inaccurate; empty if none.
std::string stiffness_warning(const Scenario& s);

}  // namespace racsim::sim
