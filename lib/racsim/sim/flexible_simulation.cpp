// The chapter 6 loop: the flexible-joint arm under the rigid scheme on the link
// side (its tasks and blocks, scheduler.h) and the flexibility compensator on
// its own task (delay and ZOH of its own), in the order of instant_loop.h:
//   ua = sat(K_nt N⁻¹ Σ held u_ta + held uc),  uc = −H2 (K_cv v' + K_cp v).
// The measurement is ql, ql', qa, qa' (one noise draw each, amplitudes noise.q
// for angles and noise.qd for rates); v = N⁻¹ qa − ql from it.
#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "racsim/control/controller.h"
#include "racsim/core/strings.h"
#include "racsim/model/flexible_arm.h"
#include "racsim/model/regressor.h"
#include "racsim/model/trajectory.h"
#include "racsim/sim/delay_line.h"
#include "racsim/sim/events.h"
#include "racsim/sim/instant_loop.h"
#include "racsim/sim/integrator.h"
#include "racsim/sim/run_parts.h"
#include "racsim/sim/scheduler.h"
#include "racsim/sim/sensors.h"
#include "racsim/sim/simulation.h"

namespace racsim::sim {

namespace {

using State = model::FlexibleArm::State;

class FlexRun {
 public:
  explicit FlexRun(const Scenario& s)
      : s_(s), h_(s.integrator.step), plant_(s.plant, s.disturbance), traj_(s.trajectory),
        controller_(control::build_controller(s.controller)), scheduler_(*controller_, h_),
        stepper_(method_from_name(s.integrator.method), s.integrator.rtol, s.integrator.atol), sensors_(s.noise),
        metrics_(s.metrics.settle_time, s.duration * (1.0 - s.metrics.drift_window)),
        events_(s.events, s.integrator.step) {
    const auto& f = *s.controller.flexibility;
    const auto* tc = s.controller.tasks.find(f.task);
    if (!tc || !s.initial.q || !s.logging.period || f.Knt.empty())
      throw std::invalid_argument("simulate_flexible: scenario not resolved");
    fperiod_ = ticks(tc->period, h_);
    fline_ = DelayLine<Vec2>(tc->delay_samples, s.controller.prestart, Vec2::Zero());
    const Vec2 p6 = f.P6.expand<Vec2>(kJoints);
    // H2 (K_cv v' + K_cp v) by Tustin: the low-pass P6/(s + P6) of the measured combination.
    h2_ = control::TustinFilter<Vec2>(p6, p6, tc->period, Vec2::Zero());
    kcv_ = f.Kcv.expand<Vec2>(kJoints);
    kcp_ = f.Kcp.expand<Vec2>(kJoints);
    gain_ = f.Knt.expand<Vec2>(kJoints).cwiseQuotient(plant_.N());  // K_nt N⁻¹
    const Vec2 ql0(s.initial.q->at(0), s.initial.q->at(1));
    x_ << ql0, plant_.resting_actuators(ql0), s.initial.qd.at(0), s.initial.qd.at(1),
        plant_.N().cwiseProduct(Vec2(s.initial.qd.at(0), s.initial.qd.at(1)));
    umax_ = s.saturation.expand<Vec2>(kJoints);
    ff_ = controller_->feedforward();
    if (ff_) x_true_.resize(ff_->regressor().size());
    parts_.resize(static_cast<std::size_t>(scheduler_.block_count()), Vec2::Zero());
  }

  // ---- the hooks of run_instants (instant_loop.h), in their order ----
  bool events(long n, double t) {
    t_ = t;
    return events_.apply_due(n, plant_);
  }
  bool sample(long n, double t, RunResult& r) {
    ref_ = traj_.at(t);
    const bool ctl = scheduler_.due(n), flex = n % fperiod_ == 0;
    if (!ctl && !flex) return false;
    // One measurement, one draw per signal: ql1, ql2, ql1', ql2', qa1, qa2, qa1', qa2'; the link and
    // the actuator sensors share the noise amplitudes and the resolution (noise.quantization).
    for (int i = 0; i < kJoints; ++i) mql_(i) = sensors_.angle(x_(i), i);
    for (int i = 0; i < kJoints; ++i) mqld_(i) = sensors_.rate(x_(4 + i), i);
    for (int i = 0; i < kJoints; ++i) mqa_(i) = sensors_.angle(x_(2 + i), i);
    for (int i = 0; i < kJoints; ++i) mqad_(i) = sensors_.rate(x_(6 + i), i);
    if (ctl) {
      scheduler_.run(n, control::make_signals(t, mql_, mqld_, ref_, controller_->lambda));
      xbar_norm_ = controller_->estimate_norm();
    }
    if (flex) {
      const long k = n / fperiod_;
      const Vec2 v = mqa_.cwiseQuotient(plant_.N()) - mql_, vd = mqad_.cwiseQuotient(plant_.N()) - mqld_;
      const Vec2 in = kcv_.cwiseProduct(vd) + kcp_.cwiseProduct(v);
      // prestart: the controller ran at rest before t = 0, so H2 had settled on its input.
      if (k == 0 && controller_->prestart) h2_.settle_at(in);
      uc_ = fline_.push(k, -h2_.update(in));
    }
    ++r.samples;
    return true;
  }
  void input_and_errors(double) {
    torque_part_ = gain_.cwiseProduct(scheduler_.held_sum());
    const Vec2 ua = torque_part_ + uc_;
    u_ = ua.cwiseMax(-umax_).cwiseMin(umax_);
    sat_ = (u_.array() != ua.array()).cast<double>().matrix();
    e_ = ref_.r - x_.segment<2>(0);
    ed_ = ref_.rd - x_.segment<2>(4);
    y_ = ed_ + controller_->lambda.cwiseProduct(e_);
    v_ = x_.segment<2>(2).cwiseQuotient(plant_.N()) - x_.segment<2>(0);
  }
  bool diverged(double t, RunResult& r) {
    return mark_diverged(divergence_reason(x_.allFinite(), xbar_norm_, e_.data(), kJoints, s_.limits, "x_bar", " rad"),
                         t, r);
  }
  void add_metrics(double t) {
    if (e_.allFinite() && u_.allFinite()) metrics_.add(t, e_, u_, xbar_norm_, sat_.sum() > 0);
  }
  void refresh_logged() {
    for (int b = 0; b < scheduler_.block_count(); ++b) parts_[static_cast<std::size_t>(b)] = scheduler_.held(b);
    if (ff_) x_true_ = model::flexible_true_parameters(ff_->regressor(), plant_, kcp_);
  }
  void step(double t) {
    auto f = [this](double tt, const State& x) { return plant_.derivatives(tt, x, u_); };
    step_err_ = stepper_.step(f, t, x_, h_);
    metrics_.add_integrator_error(step_err_);
  }
  void invalidate() { stepper_.invalidate(); }
  long substeps() const { return stepper_.substeps(); }
  Metrics metrics() const { return metrics_.result(); }

  ChannelList channels() {
    ChannelList c;
    c.push_back({"time", "s", "time of the row", 1, &t_, {}});
    c.push_back({"plant/q", "rad", "link positions ql (true)", 2, x_.data(), {}});
    c.push_back({"plant/qd", "rad/s", "link velocities ql' (true)", 2, x_.data() + 4, {}});
    c.push_back({"plant/qa", "rad", "actuator positions qa (true)", 2, x_.data() + 2, {}});
    c.push_back({"plant/qad", "rad/s", "actuator velocities qa' (true)", 2, x_.data() + 6, {}});
    c.push_back({"plant/v", "rad", "joint deflection v = N^-1 qa - ql (true)", 2, v_.data(), {}});
    c.push_back({"measurement/q", "rad", "measured link positions at the last sample (noise, quantization)", 2,
                 mql_.data(), {}});
    c.push_back({"measurement/qd", "rad/s", "measured link velocities at the last sample", 2, mqld_.data(), {}});
    c.push_back({"measurement/qa", "rad", "measured actuator positions at the last sample", 2, mqa_.data(), {}});
    c.push_back({"measurement/qad", "rad/s", "measured actuator velocities at the last sample", 2, mqad_.data(), {}});
    c.push_back({"reference/r", "rad", "desired positions r", 2, ref_.r.data(), {}});
    c.push_back({"reference/rd", "rad/s", "desired velocities r'", 2, ref_.rd.data(), {}});
    c.push_back({"error/e", "rad", "tracking error e = r - ql (true)", 2, e_.data(), {}});
    c.push_back({"error/ed", "rad/s", "velocity error (true)", 2, ed_.data(), {}});
    c.push_back({"error/y", "rad/s", "filtered error y = e' + Lambda e (true)", 2, y_.data(), {}});
    c.push_back({"input/u", "N*m", "applied actuator input ua (after saturation)", 2, u_.data(), {}});
    c.push_back({"input/saturated", "1", "1 where saturation clipped the input", 2, sat_.data(), {}});
    c.push_back({"input/torque_part", "N*m", "K_nt N^-1 u_ta, the rigid scheme's part of ua", 2, torque_part_.data(), {}});
    c.push_back({"input/uc", "N*m", "held flexibility compensation uc", 2, uc_.data(), {}});
    controller_channels(c, scheduler_, *controller_, parts_, ff_, x_true_, "held link-side torque",
                        "true parameter vector of the regressor, with Je, Be (6.3.5)");
    c.push_back({"integrator/error", "state units", "largest local error estimate of the step ending at this row", 1,
                 &step_err_, {}});
    return c;
  }

 private:
  const Scenario& s_;
  double h_;
  model::FlexibleArm plant_;
  model::Trajectory traj_;
  std::unique_ptr<control::Controller> controller_;
  Scheduler scheduler_;
  Stepper<State> stepper_;
  Sensors sensors_;
  MetricsAccumulator metrics_;
  EventQueue events_;
  const control::FeedforwardBlock* ff_ = nullptr;
  long fperiod_ = 1;
  DelayLine<Vec2> fline_;  // the compensator's outputs through its task's delay
  control::TustinFilter<Vec2> h2_;
  Vec2 kcv_, kcp_, gain_, umax_;
  // Current values, read by the log channels.
  double t_ = 0, step_err_ = 0, xbar_norm_ = 0;
  State x_ = State::Zero();
  Vec2 mql_ = Vec2::Zero(), mqld_ = Vec2::Zero(), mqa_ = Vec2::Zero(), mqad_ = Vec2::Zero();
  model::Reference ref_;
  Vec2 e_, ed_, y_, v_, u_ = Vec2::Zero(), sat_ = Vec2::Zero(), uc_ = Vec2::Zero(), torque_part_ = Vec2::Zero();
  std::vector<Vec2> parts_;
  model::ParamVec x_true_;
};

}  // namespace

RunResult simulate_flexible(const Scenario& scenario, LogSink* sink) {
  FlexRun run(scenario);
  return run_instants(run, sink, scenario);
}

}  // namespace racsim::sim
