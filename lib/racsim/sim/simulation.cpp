#include "racsim/sim/simulation.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "racsim/control/controller.h"
#include "racsim/core/strings.h"
#include "racsim/model/regressor.h"
#include "racsim/model/rigid_arm.h"
#include "racsim/model/trajectory.h"
#include "racsim/sim/events.h"
#include "racsim/sim/instant_loop.h"
#include "racsim/sim/integrator.h"
#include "racsim/sim/run_parts.h"
#include "racsim/sim/scheduler.h"
#include "racsim/sim/sensors.h"

namespace racsim::sim {

namespace {

using State = model::RigidArm::State;


// Everything a run touches, with stable addresses for the log channels.
class Run {
 public:
  explicit Run(const Scenario& s)
      : s_(s),
        h_(s.integrator.step),
        plant_(s.plant, s.disturbance),
        traj_(s.trajectory),
        controller_(control::build_controller(s.controller)),
        scheduler_(*controller_, h_),
        stepper_(method_from_name(s.integrator.method), s.integrator.rtol, s.integrator.atol),
        sensors_(s.noise),
        metrics_(s.metrics.settle_time, s.duration * (1.0 - s.metrics.drift_window)),
        events_(s.events, s.integrator.step) {
    if (!s.initial.q || !s.logging.period) throw std::invalid_argument("simulate: scenario is not resolved");
    x_ << s.initial.q->at(0), s.initial.q->at(1), s.initial.qd.at(0), s.initial.qd.at(1);
    umax_ = s.saturation.expand<Vec2>(kJoints);
    ff_ = controller_->feedforward();
    if (ff_) x_true_.resize(ff_->regressor().size());
    parts_.resize(static_cast<std::size_t>(scheduler_.block_count()), Vec2::Zero());
  }

  ChannelList channels() {
    ChannelList c;
    c.push_back({"time", "s", "time of the row", 1, &t_, {}});
    c.push_back({"plant/q", "rad", "joint positions (true)", 2, x_.data(), {}});
    c.push_back({"plant/qd", "rad/s", "joint velocities (true)", 2, x_.data() + 2, {}});
    c.push_back({"plant/x", "x1..x3 kg*m^2, x4..x5 N*m*s/rad, x6..x7 N*m",
                 "physical parameters x1..x7 (3.6.3), after events", 7, plant_x_.data(), {}});
    c.push_back({"measurement/q", "rad", "measured positions at the last sample (noise, quantization)", 2,
                 meas_q_.data(), {}});
    c.push_back({"measurement/qd", "rad/s", "measured velocities at the last sample", 2, meas_qd_.data(), {}});
    c.push_back({"reference/r", "rad", "desired positions r", 2, ref_.r.data(), {}});
    c.push_back({"reference/rd", "rad/s", "desired velocities r'", 2, ref_.rd.data(), {}});
    c.push_back({"reference/rdd", "rad/s^2", "desired accelerations r''", 2, ref_.rdd.data(), {}});
    c.push_back({"error/e", "rad", "tracking error e = r - q (true q)", 2, e_.data(), {}});
    c.push_back({"error/ed", "rad/s", "velocity error e' = r' - q' (true)", 2, ed_.data(), {}});
    c.push_back({"error/y", "rad/s", "filtered error y = e' + Lambda e (true)", 2, y_.data(), {}});
    c.push_back({"input/u", "N*m", "applied torque (held sum, after saturation)", 2, u_.data(), {}});
    c.push_back({"input/saturated", "1", "1 where saturation clipped the input", 2, sat_.data(), {}});
    controller_channels(c, scheduler_, *controller_, parts_, ff_, x_true_, "held output",
                        "true parameter vector of the regressor (follows the events)");
    c.push_back({"integrator/error", "state units", "local error estimate of the step ending at this row (rk45)", 1,
                 &step_err_, {}});
    return c;
  }

  // ---- the hooks of run_instants (instant_loop.h), in their order ----
  bool events(long n, double t) {
    t_ = t;
    return events_.apply_due(n, plant_);
  }
  bool sample(long n, double t, RunResult& r) {
    ref_ = traj_.at(t);
    if (!scheduler_.due(n)) return false;
    sample_measurement();
    const auto sig = control::make_signals(t, meas_q_, meas_qd_, ref_, controller_->lambda);
    scheduler_.run(n, sig);
    xbar_norm_ = controller_->estimate_norm();
    ++r.samples;
    return true;
  }
  void input_and_errors(double) {
    const Vec2 held = scheduler_.held_sum();
    u_ = held.cwiseMax(-umax_).cwiseMin(umax_);
    sat_ = (u_.array() != held.array()).cast<double>().matrix();
    e_ = ref_.r - x_.head<2>();
    ed_ = ref_.rd - x_.tail<2>();
    y_ = ed_ + controller_->lambda.cwiseProduct(e_);
  }
  bool diverged(double t, RunResult& r) {
    return mark_diverged(divergence_reason(x_.allFinite(), xbar_norm_, e_.data(), kJoints, s_.limits, "x_bar", " rad"),
                         t, r);
  }
  void add_metrics(double t) {
    if (e_.allFinite() && u_.allFinite()) metrics_.add(t, e_, u_, xbar_norm_, sat_.sum() > 0);  // a NaN would poison the RMS
  }
  void step(double t) {
    // x' = f(t, x) under the held input u_ (the integrator never sees the controller).
    auto f = [this](double tt, const State& x) { return plant_.derivatives(tt, x, u_); };
    step_err_ = stepper_.step(f, t, x_, h_);
    metrics_.add_integrator_error(step_err_);
  }
  void invalidate() { stepper_.invalidate(); }
  long substeps() const { return stepper_.substeps(); }
  Metrics metrics() const { return metrics_.result(); }
  void refresh_logged() {
    plant_x_ = plant_.x();
    for (int b = 0; b < scheduler_.block_count(); ++b) parts_[static_cast<std::size_t>(b)] = scheduler_.held(b);
    if (ff_) x_true_ = ff_->regressor().true_parameters(plant_.x());
  }

 private:
  void sample_measurement() {
    // One draw per signal per instant, in the order q1, q2, q1', q2'.
    for (int i = 0; i < kJoints; ++i) meas_q_(i) = sensors_.angle(x_(i), i);
    for (int i = 0; i < kJoints; ++i) meas_qd_(i) = sensors_.rate(x_(2 + i), i);
  }

  const Scenario& s_;
  double h_;
  model::RigidArm plant_;
  model::Trajectory traj_;
  std::unique_ptr<control::Controller> controller_;
  Scheduler scheduler_;
  Stepper<State> stepper_;
  Sensors sensors_;
  MetricsAccumulator metrics_;
  EventQueue events_;
  const control::FeedforwardBlock* ff_ = nullptr;
  Vec2 umax_;

  // Current values, read by the log channels.
  double t_ = 0, step_err_ = 0, xbar_norm_ = 0;
  State x_;
  model::ArmX plant_x_ = model::ArmX::Zero();
  Vec2 meas_q_ = Vec2::Zero(), meas_qd_ = Vec2::Zero();
  model::Reference ref_;
  Vec2 e_, ed_, y_, u_ = Vec2::Zero(), sat_ = Vec2::Zero();
  std::vector<Vec2> parts_;
  model::ParamVec x_true_;
};

}  // namespace

RunResult simulate(const Scenario& scenario, LogSink* sink) {
  if (scenario.plant.type == "msd") return simulate_siso(scenario, sink);
  if (scenario.plant.type == "flexible2") return simulate_flexible(scenario, sink);
  Run run(scenario);
  return run_instants(run, sink, scenario);
}

}  // namespace racsim::sim
