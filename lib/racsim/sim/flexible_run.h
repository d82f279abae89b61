#pragma once
// The chapter 6 loop, for any flexible-joint arm of n joints: the arm under the
// rigid scheme on the link side (its tasks and blocks, scheduler.h) and the
// flexibility compensator on its own task (delay and ZOH of its own), in the
// order of instant_loop.h:
//   ua = sat(K_nt N⁻¹ Σ held u_ta + held uc),  uc = −H2 (K_cv v' + K_cp v).
// The measurement is ql, ql', qa, qa' (one noise draw each, amplitudes noise.q
// for angles and noise.qd for rates); v = N⁻¹ qa − ql from it.
//
// An Arm offers: State (ql, qa, ql', qa' stacked, 4n), dof(), derivatives(t, x,
// ua), resting_actuators(ql), N(), Ja(), Ba(), Kc() (JVec), link() with
// parameters(), and apply(name, op, value) for events.

#include <memory>
#include <stdexcept>
#include <vector>

#include "racsim/control/controller.h"
#include "racsim/control/tustin.h"
#include "racsim/model/flexible_arm.h"
#include "racsim/sim/delay_line.h"
#include "racsim/sim/instant_loop.h"
#include "racsim/sim/run_parts.h"
#include "racsim/sim/scheduler.h"

namespace racsim::sim {

template <class Arm>
class FlexRun : public RunBase<typename Arm::State> {
  using Base = RunBase<typename Arm::State>;

 public:
  using State = typename Arm::State;

  FlexRun(const Scenario& s, Arm plant, const model::RegressorFamily* family)
      : Base(s, plant.dof()),
        plant_(std::move(plant)),
        n_(plant_.dof()),
        controller_(control::build_controller(s.controller, n_, family)),
        scheduler_(*controller_, h_) {
    const auto& f = *s.controller.flexibility;
    const auto* tc = s.controller.tasks.find(f.task);
    if (!tc || !s.initial.q || !s.logging.period || f.Knt.empty())
      throw std::invalid_argument("simulate_flexible: scenario not resolved");
    const JVec zero = JVec::Zero(n_);
    fperiod_ = ticks(tc->period, h_);
    fline_ = DelayLine<JVec>(tc->delay_samples, s.controller.prestart, zero);
    const JVec p6 = f.P6.expand<JVec>(n_);
    // H2 (K_cv v' + K_cp v) by Tustin: the low-pass P6/(s + P6) of the measured combination.
    h2_ = control::TustinFilter<JVec>(p6, p6, tc->period, zero);
    kcv_ = f.Kcv.expand<JVec>(n_);
    kcp_ = f.Kcp.expand<JVec>(n_);
    gain_ = f.Knt.expand<JVec>(n_).cwiseQuotient(plant_.N());  // K_nt N⁻¹
    JVec ql0(n_), qd0(n_);
    for (int i = 0; i < n_; ++i) {
      ql0(i) = s.initial.q->at(static_cast<std::size_t>(i));
      qd0(i) = s.initial.qd.at(static_cast<std::size_t>(i));
    }
    x_ = State::Zero(4 * n_);
    x_.segment(0, n_) = ql0;
    x_.segment(n_, n_) = plant_.resting_actuators(ql0);
    x_.segment(2 * n_, n_) = qd0;
    x_.segment(3 * n_, n_) = plant_.N().cwiseProduct(qd0);
    umax_ = s.saturation.expand<JVec>(n_);
    mql_ = mqld_ = mqa_ = mqad_ = e_ = ed_ = y_ = v_ = u_ = sat_ = uc_ = torque_part_ = zero;
    ff_ = controller_->feedforward();
    if (ff_) x_true_.resize(ff_->regressor().size());
    parts_.resize(static_cast<std::size_t>(scheduler_.block_count()), zero);
  }

  int dof() const { return n_; }

  // ---- the hooks of run_instants (instant_loop.h), in their order ----
  bool events(long n, double t) {
    const bool changed = apply_events(n, t, plant_);
    plant_changed_ = plant_changed_ || changed;
    return changed;
  }
  bool sample(long n, double t, RunResult& r) {
    ref_ = traj_.at(t);
    const bool ctl = scheduler_.due(n), flex = n % fperiod_ == 0;
    if (!ctl && !flex) return false;
    // One measurement, one draw per signal: ql1..qln, ql1'..qln', qa1..qan, qa1'..qan'; the link and
    // the actuator sensors share the noise amplitudes and the resolution (noise.quantization).
    for (int i = 0; i < n_; ++i) mql_(i) = sensors_.angle(x_(i), i);
    for (int i = 0; i < n_; ++i) mqld_(i) = sensors_.rate(x_(2 * n_ + i), i);
    for (int i = 0; i < n_; ++i) mqa_(i) = sensors_.angle(x_(n_ + i), i);
    for (int i = 0; i < n_; ++i) mqad_(i) = sensors_.rate(x_(3 * n_ + i), i);
    if (ctl) {
      scheduler_.run(n, control::make_signals(t, mql_, mqld_, ref_, controller_->lambda));
      xbar_norm_ = controller_->estimate_norm();
    }
    if (flex) {
      const long k = n / fperiod_;
      const JVec v = mqa_.cwiseQuotient(plant_.N()) - mql_, vd = mqad_.cwiseQuotient(plant_.N()) - mqld_;
      const JVec in = kcv_.cwiseProduct(vd) + kcp_.cwiseProduct(v);
      // prestart: the controller ran at rest before t = 0, so H2 had settled on its input.
      if (k == 0 && controller_->prestart) h2_.settle_at(in);
      uc_ = fline_.push(k, -h2_.update(in));
    }
    ++r.samples;
    return true;
  }
  void input_and_errors(double) {
    torque_part_ = gain_.cwiseProduct(scheduler_.held_sum());
    const JVec ua = torque_part_ + uc_;
    u_ = ua.cwiseMax(-umax_).cwiseMin(umax_);
    sat_ = (u_.array() != ua.array()).template cast<double>().matrix();
    e_ = ref_.r - x_.segment(0, n_);
    ed_ = ref_.rd - x_.segment(2 * n_, n_);
    y_ = ed_ + controller_->lambda.cwiseProduct(e_);
    v_ = x_.segment(n_, n_).cwiseQuotient(plant_.N()) - x_.segment(0, n_);
  }
  bool diverged(double t, RunResult& r) {
    return arm_diverged(x_, xbar_norm_, e_, u_, s_.limits, t, r, " rad", " N*m", Base::last_input());
  }
  void add_metrics(double t) {
    add_arm_metrics(t, e_, u_, xbar_norm_, sat_.sum() > 0);
    Base::remember_input(u_);
  }
  void refresh_logged() {
    for (int b = 0; b < scheduler_.block_count(); ++b) parts_[static_cast<std::size_t>(b)] = scheduler_.held(b);
    if (ff_ && plant_changed_)
      x_true_ = ff_->regressor().true_parameters(model::flexible_plant_parameters(
          plant_.link().parameters(), plant_.N(), plant_.Kc(), plant_.Ja(), plant_.Ba(), kcp_));
    plant_changed_ = false;
  }
  void step(double t) {
    integrate([this](double tt, const State& x) { return plant_.derivatives(tt, x, u_); }, t, x_);
  }

  // ---- the loop's state (sim/loop.h) ----
  void visit_state(StateVisitor& v) {
    v("plant", "ql", x_.data(), n_, StateKind::joints);
    v("plant", "qa", x_.data() + n_, n_, StateKind::joints);
    v("plant", "qld", x_.data() + 2 * n_, n_, StateKind::joints);
    v("plant", "qad", x_.data() + 3 * n_, n_, StateKind::joints);
    controller_->visit_state(v);
    scheduler_.visit_state(v);
    h2_.visit_state(v, "flexibility", "H2", "H2.in_prev");
    v("held/flexibility", "uc", uc_.data(), n_, StateKind::joints);
    fline_.visit_state(v, "delay/flexibility");
  }
  void after_state_set() {
    xbar_norm_ = controller_->estimate_norm();
    stepper_.invalidate();
  }
  long startup_ticks() const {
    return std::max(scheduler_.startup_ticks(), fperiod_ * s_.controller.tasks.find(s_.controller.flexibility->task)->delay_samples);
  }
  std::vector<long> task_periods() const {
    auto p = scheduler_.periods();
    p.push_back(fperiod_);
    return p;
  }
  void assign_from(const FlexRun& o, std::vector<double>& buffer) {
    scheduler_.copy_from(o.scheduler_);
    fline_ = o.fline_;
    copy_visited(const_cast<FlexRun&>(o), *this, buffer);
    Base::copy_base_from(o, plant_, o.plant_);
    plant_changed_ = o.plant_changed_;
    xbar_norm_ = o.xbar_norm_;
  }

  ChannelList channels() {
    const int n = n_;
    ChannelList c;
    time_channel(c);
    c.push_back({"plant/q", "rad", "link positions ql (true)", n, x_.data(), {}});
    c.push_back({"plant/qd", "rad/s", "link velocities ql' (true)", n, x_.data() + 2 * n, {}});
    c.push_back({"plant/qa", "rad", "actuator positions qa (true)", n, x_.data() + n, {}});
    c.push_back({"plant/qad", "rad/s", "actuator velocities qa' (true)", n, x_.data() + 3 * n, {}});
    c.push_back({"plant/v", "rad", "joint deflection v = N^-1 qa - ql (true)", n, v_.data(), {}});
    c.push_back({"measurement/q", "rad", "measured link positions at the last sample (noise, quantization)", n,
                 mql_.data(), {}});
    c.push_back({"measurement/qd", "rad/s", "measured link velocities at the last sample", n, mqld_.data(), {}});
    c.push_back({"measurement/qa", "rad", "measured actuator positions at the last sample", n, mqa_.data(), {}});
    c.push_back({"measurement/qad", "rad/s", "measured actuator velocities at the last sample", n, mqad_.data(), {}});
    c.push_back({"reference/r", "rad", "desired positions r", n, ref_.r.data(), {}});
    c.push_back({"reference/rd", "rad/s", "desired velocities r'", n, ref_.rd.data(), {}});
    c.push_back({"error/e", "rad", "tracking error e = r - ql (true)", n, e_.data(), {}});
    c.push_back({"error/ed", "rad/s", "velocity error (true)", n, ed_.data(), {}});
    c.push_back({"error/y", "rad/s", "filtered error y = e' + Lambda e (true)", n, y_.data(), {}});
    c.push_back({"input/u", "N*m", "applied actuator input ua (after saturation)", n, u_.data(), {}});
    c.push_back({"input/saturated", "1", "1 where saturation clipped the input", n, sat_.data(), {}});
    c.push_back({"input/torque_part", "N*m", "K_nt N^-1 u_ta, the rigid scheme's part of ua", n, torque_part_.data(), {}});
    c.push_back({"input/uc", "N*m", "held flexibility compensation uc", n, uc_.data(), {}});
    controller_channels(c, scheduler_, *controller_, parts_, ff_, x_true_, "held link-side torque",
                        "true parameter vector of the regressor, with Je, Be (6.3.5)");
    integrator_channel(c, "largest local error estimate of the step ending at this row");
    return c;
  }

 private:
  using Base::apply_events, Base::integrate, Base::add_arm_metrics, Base::time_channel, Base::integrator_channel;
  using Base::s_, Base::h_, Base::traj_, Base::sensors_, Base::stepper_;

  Arm plant_;
  int n_;
  std::unique_ptr<control::Controller> controller_;
  Scheduler scheduler_;
  const control::FeedforwardBlock* ff_ = nullptr;
  long fperiod_ = 1;
  DelayLine<JVec> fline_;  // the compensator's outputs through its task's delay
  control::TustinFilter<JVec> h2_;
  JVec kcv_, kcp_, gain_, umax_;
  bool plant_changed_ = true;
  // Current values, read by the log channels.
  double xbar_norm_ = 0;
  State x_;
  JVec mql_, mqld_, mqa_, mqad_;
  model::Reference ref_;
  JVec e_, ed_, y_, v_, u_, sat_, uc_, torque_part_;
  std::vector<JVec> parts_;
  model::ParamVec x_true_;
};

/// Runs a resolved scenario on the flexible-joint `arm` (whose link side's regressors are `family`).
template <class Arm>
RunResult simulate_flexible(const Scenario& s, Arm arm, const model::RegressorFamily* family, LogSink* sink) {
  FlexRun<Arm> run(s, std::move(arm), family);
  return run_instants(run, sink, s, run.dof());
}

}  // namespace racsim::sim
