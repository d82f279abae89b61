#pragma once
// Pieces every run shares (arm, flexible arm, mass-spring-damper): what a
// loop holds besides its plant and controller (RunBase), the divergence test
// of SPEC 6/8 and the log channels of a blocks controller.

#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

#include "racsim/control/controller.h"
#include "racsim/core/state_visitor.h"
#include "racsim/core/strings.h"
#include "racsim/model/trajectory.h"
#include "racsim/sim/events.h"
#include "racsim/sim/integrator.h"
#include "racsim/sim/metrics.h"
#include "racsim/sim/scheduler.h"
#include "racsim/sim/sensors.h"
#include "racsim/sim/task_reference.h"
#include "racsim/sim/simulation.h"

namespace racsim::sim {

/// The first divergence criterion met, in this order: non-finite state,
/// non-finite estimate, ‖estimates‖ above the limit, some |e_i| above e_max;
/// "" if none. `est` names the estimates ("x_bar"), `unit` follows the error
/// limit (" rad"); one error is written |e|, several |e1|, |e2|, ...
inline std::string divergence_reason(bool state_finite, double est_norm, const double* e, int n,
                                     const LimitsConfig& lim, const char* est, const char* unit,
                                     const double* u = nullptr, const char* u_unit = " N*m",
                                     const double* u_prev = nullptr) {
  if (!state_finite) return "non-finite plant state";
  if (!std::isfinite(est_norm)) return "non-finite parameter estimate";
  if (est_norm > lim.xbar_norm_max) return std::string("|") + est + "| > " + format_short(lim.xbar_norm_max);
  for (int i = 0; i < n; ++i)
    if (std::abs(e[i]) > lim.e_max)
      return "|e" + (n > 1 ? std::to_string(i + 1) : std::string()) + "| > " + format_short(lim.e_max) + unit;
  if (u)
    for (int i = 0; i < n; ++i) {
      const std::string j = n > 1 ? std::to_string(i + 1) : std::string();
      if (std::abs(u[i]) > lim.u_max) return "|u" + j + "| > " + format_short(lim.u_max) + u_unit;
      if (u_prev && std::abs(u[i] - u_prev[i]) > lim.du_max)
        return "|u" + j + " - its last value| > " + format_short(lim.du_max) + u_unit + " in one instant";
    }
  return "";
}

/// The quick test of every step: no divergence criterion is met (divergence_reason() would be "").
template <class State, class E>
bool within_limits(const State& x, double est_norm, const E& e, const E& u, const LimitsConfig& lim,
                   const E* u_prev = nullptr) {
  if (!x.allFinite() || !std::isfinite(est_norm) || est_norm > lim.xbar_norm_max) return false;
  for (int i = 0; i < e.size(); ++i)
    if (std::abs(e(i)) > lim.e_max) return false;
  if (lim.u_max < HUGE_VAL)
    for (int i = 0; i < u.size(); ++i)
      if (std::abs(u(i)) > lim.u_max) return false;
  if (u_prev)
    for (int i = 0; i < u.size(); ++i)
      if (std::abs(u(i) - (*u_prev)(i)) > lim.du_max) return false;
  return true;
}

/// u clipped to [−umax, umax] (a NaN stays NaN, as Eigen's cwiseMax/cwiseMin keep it).
inline double saturate(double u, double umax) { return std::min(std::max(u, -umax), umax); }

/// Records a divergence in r; true when there is one.
inline bool mark_diverged(const std::string& why, double t, RunResult& r) {
  if (why.empty()) return false;
  r.status = Status::diverged;
  r.diverged_time = t;
  r.reason = why;
  return true;
}

/// Copies the visited state of `from` into `to` (two loops of one scenario) through `buffer`.
template <class Run>
void copy_visited(Run& from, Run& to, std::vector<double>& buffer) {
  buffer.clear();
  StateAppend gather;
  gather.out = &buffer;
  from.visit_state(gather);
  StateCopyIn scatter;
  scatter.at = buffer.data();
  to.visit_state(scatter);
}

/// What every loop of run_instants (instant_loop.h) holds besides its plant
/// and controller, built from the scenario for n measured signals: the
/// reference, the integrator over State, the sensors, the metrics (over
/// per-joint vectors V) and the events; and the hooks that are the same for
/// all. A loop derives from it and adds its plant, its controller and its
/// signals.
template <class State, class V = JVec>
class RunBase {
 public:
  void invalidate() { stepper_.invalidate(); }
  long substeps() const { return stepper_.substeps(); }
  Metrics metrics() const { return metrics_.result(); }

 protected:
  RunBase(const Scenario& s, int n)
      : s_(s),
        h_(s.integrator.step),
        traj_(s),
        stepper_(method_from_name(s.integrator.method), s.integrator.rtol, s.integrator.atol),
        sensors_(s.noise, n),
        metrics_(n, s.metrics.settle_time, s.duration * (1.0 - s.metrics.drift_window)),
        events_(s.events, s.integrator.step, s.duration) {}

  /// A copy of o's state that is not visited (analysis/: the loop's probes): the integrator's
  /// kept stages and step size, the noise stream, the events' cursor (and the plant with them).
  template <class Plant>
  void copy_base_from(const RunBase& o, Plant& plant, const Plant& o_plant) {
    stepper_ = o.stepper_;
    sensors_ = o.sensors_;
    if (events_.cursor() != o.events_.cursor()) {
      plant = o_plant;  // the plant changes through events only
      events_.set_cursor(o.events_.cursor());
    }
    traj_.copy_state_from(o.traj_);  // a task reference's warm start
    t_ = o.t_;
    step_err_ = o.step_err_;
    u_prev_ = o.u_prev_;
    have_u_prev_ = o.have_u_prev_;
  }

  /// limits.du_max: the last instant's input, for the next instant's jump test (null before the
  /// first instant, or without the limit).
  const V* last_input() const { return have_u_prev_ ? &u_prev_ : nullptr; }
  /// Keeps this instant's input for the next one's test (only with limits.du_max).
  template <class U>
  void remember_input(const U& u) {
    if (s_.limits.du_max < HUGE_VAL) u_prev_ = u, have_u_prev_ = true;
  }

  /// The events due at tick n act on `plant`; true if one did.
  template <class Plant>
  bool apply_events(long n, double t, Plant& plant) {
    t_ = t;
    return events_.apply_due(n, plant);
  }
  /// One step of h from t of x' = f(t, x); its error estimate is kept and logged.
  template <class F>
  void integrate(F&& f, double t, State& x) {
    step_err_ = stepper_.step(f, t, x, h_);
    metrics_.add_integrator_error(step_err_);
  }
  /// integrate() with the crossings of s(x) = 0 located inside the step, the side held by `hold`
  /// (a contact, sim/integrator.h).
  template <class F, class S, class Hold>
  void integrate_located(F&& f, S&& s, Hold&& hold, double t, State& x) {
    step_err_ = stepper_.step_located(f, s, hold, t, x, h_);
    metrics_.add_integrator_error(step_err_);
  }
  /// The error metrics of an arm's instant (a NaN would poison the RMS: such instants are left out).
  template <class E, class U>
  void add_arm_metrics(double t, const E& e, const U& u, double xbar_norm, bool saturated) {
    if (e.allFinite() && u.allFinite()) metrics_.add(t, e, u, xbar_norm, saturated);
  }
  void time_channel(ChannelList& c) { c.push_back({"time", "s", "time of the row", 1, &t_, {}}); }
  void integrator_channel(ChannelList& c, const char* what) {
    // A number: the estimate mixes the state's components in their own units (rad and rad/s, or m and m/s).
    c.push_back({"integrator/error", "1", what, 1, &step_err_, {}});
  }

  const Scenario& s_;
  double h_;
  ReferenceSource traj_;  // the joint trajectory, or the task trajectory through the IK
  Stepper<State> stepper_;
  Sensors sensors_;
  MetricsAccumulator<V> metrics_;
  EventQueue events_;
  V u_prev_;                   // the last instant's input (remember_input)
  bool have_u_prev_ = false;
  double t_ = 0, step_err_ = 0;  // the time of the row and the last step's error estimate (logged)
};

/// An arm's divergence test (SPEC 6): the quick test, and the reason only when one is met.
template <class State, class E>
bool arm_diverged(const State& x, double xbar_norm, const E& e, const E& u, const LimitsConfig& lim, double t,
                  RunResult& r, const char* e_unit = " rad", const char* u_unit = " N*m", const E* u_prev = nullptr) {
  if (within_limits(x, xbar_norm, e, u, lim, u_prev)) return false;
  return mark_diverged(divergence_reason(x.allFinite(), xbar_norm, e.data(), static_cast<int>(e.size()), lim,
                                         "x_bar", e_unit, u.data(), u_unit, u_prev ? u_prev->data() : nullptr),
                       t, r);
}

/// The channels of a blocks controller: each block's held output ("input/<block>",
/// `held_what` describing it), each block's internal state, and the regressor's
/// true vector (described by `true_what`) when there is a feedforward.
inline void controller_channels(ChannelList& c, const Scheduler& sch, const control::Controller& ctl,
                                const std::vector<JVec>& parts, const control::FeedforwardBlock* ff,
                                const model::ParamVec& x_true, const std::string& held_what,
                                const std::string& true_what, const char* u_unit = "N*m") {
  const int n = static_cast<int>(ctl.lambda.size());
  for (int b = 0; b < sch.block_count(); ++b) {
    const auto& blk = sch.block(b);
    if (!blk.has_output()) continue;
    c.push_back({"input/" + blk.name(), u_unit, held_what + " of the " + blk.name() + " block", n,
                 parts[static_cast<std::size_t>(b)].data(), {}});
  }
  for (const auto& t : ctl.tasks)
    for (const auto& b : t.blocks) b->channels(c);
  if (ff)
    c.push_back({"controller/feedforward/x_true", "", true_what, ff->regressor().size(), x_true.data(),
                 ff->regressor().parameter_names()});
}

}  // namespace racsim::sim
