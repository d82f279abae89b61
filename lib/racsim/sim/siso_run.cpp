// The chapter 2 loop: mass-spring-damper, one controller task with its delay
// and ZOH, the same instants and order as the arm (simulation.h):
// events, sample (one noise draw each for y, y', y''), the task computes,
// the output of delay_samples periods ago is held, integrate to the next tick.
#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <vector>

#include "racsim/control/siso.h"
#include "racsim/core/strings.h"
#include "racsim/model/msd.h"
#include "racsim/sim/delay_line.h"
#include "racsim/sim/instant_loop.h"
#include "racsim/sim/loop.h"
#include "racsim/sim/run_parts.h"
#include "racsim/sim/siso_run.h"

namespace racsim::sim {

namespace {

using State = model::MassSpringDamper::State;

std::unique_ptr<control::SisoController> build(const control::ControllerConfig& c, double T, int delay) {
  if (c.str) {
    const auto& s = *c.str;
    const auto psi = s.Psi0.expand<Eigen::Vector4d>(4);
    return std::make_unique<control::SelfTuningRegulator>(
        std::array<double, 4>{s.theta0[0], s.theta0[1], s.theta0[2], s.theta0[3]},
        std::array<double, 4>{psi(0), psi(1), psi(2), psi(3)}, s.lambda, T, delay);
  }
  const auto& m = *c.mrac;
  const Eigen::Vector2d q = m.Q.expand<Eigen::Vector2d>(2);
  return std::make_unique<control::MracLyapunov>(m.design == "acceleration", m.ka, m.kv, m.kp, q.asDiagonal(),
                                                 m.beta.expand<Eigen::Vector3d>(3),
                                                 Eigen::Vector3d(m.x0[0], m.x0[1], m.x0[2]), T);
}

class SisoRun : public RunBase<State> {
 public:
  explicit SisoRun(const Scenario& s) : RunBase(s, 1), plant_(s.plant.m, s.plant.d, s.plant.k) {
    const std::string task = s.controller.str ? s.controller.str->task : s.controller.mrac->task;
    const auto* tc = s.controller.tasks.find(task);
    if (!tc || !s.initial.q || !s.logging.period) throw std::invalid_argument("simulate_siso: scenario not resolved");
    T_ = tc->period;
    period_ = ticks(T_, h_);
    ctrl_ = build(s.controller, T_, tc->delay_samples);
    line_ = DelayLine<double>(tc->delay_samples, s.controller.prestart, 0.0);
    delay_ = tc->delay_samples;
    x_ << s.initial.q->at(0), s.initial.qd.at(0);
    umax_ = s.saturation.values.at(0);
    x_true_.assign(static_cast<std::size_t>(ctrl_->parameter_count()), 0.0);
  }

  // ---- the hooks of run_instants (instant_loop.h), in their order ----
  bool events(long n, double t) { return apply_events(n, t, plant_); }
  bool sample(long n, double t, RunResult& r) {
    ref_ = traj_.at(t);
    r_ = ref_.r(0);
    if (n % period_ != 0) return false;
    const long k = n / period_;
    // Measurement: one draw each for y, y', y'' (y'' from the plant under the held input).
    control::SisoSample smp;
    smp.t = t;
    smp.y = meas_y_ = sensors_.angle(x_(0), 0);
    smp.yd = sensors_.rate(x_(1), 0);
    smp.ydd = sensors_.unquantized_rate(plant_.derivatives(t, x_, u_)(1), 0);  // an accelerometer: no resolution given
    smp.r = ref_.r(0);
    smp.rd = ref_.rd(0);
    smp.rdd = ref_.rdd(0);
    smp.r_next = traj_.at(t + T_).r(0);
    // The output of delay_samples periods ago is held (0, or with prestart the first output, before).
    held_ = line_.push(k, ctrl_->update(smp));
    est_norm_ = ctrl_->estimate_norm();
    ++r.samples;
    return true;
  }
  void input_and_errors(double) {
    u_ = std::clamp(held_, -umax_, umax_);
    sat_ = u_ != held_ ? 1.0 : 0.0;
    e_ = ref_.r(0) - x_(0);
    ed_ = ref_.rd(0) - x_(1);
  }
  bool diverged(double t, RunResult& r) {
    return mark_diverged(divergence_reason(x_.allFinite(), est_norm_, &e_, 1, s_.limits, "estimates", "", &u_, " N",
                                           last_input() ? last_input()->data() : nullptr),
                         t, r);
  }
  void add_metrics(double t) {
    if (std::isfinite(e_) && std::isfinite(u_))
      metrics_.add(t, JVec::Constant(1, e_), JVec::Constant(1, u_), est_norm_, sat_ > 0);
    remember_input(JVec::Constant(1, u_));
  }
  void refresh_logged() { ctrl_->true_parameters(plant_.m(), plant_.d(), plant_.k(), x_true_.data()); }
  void step(double t) {
    integrate([this](double tt, const State& x) { return plant_.derivatives(tt, x, u_); }, t, x_);
  }

  // ---- the loop's state (sim/loop.h) ----
  void visit_state(StateVisitor& v) {
    v("plant", "y", x_.data(), 1, StateKind::joints);
    v("plant", "yd", x_.data() + 1, 1, StateKind::joints);
    ctrl_->visit_state(v);
    v("held/control", "u", &held_, 1, StateKind::joints);
    line_.visit_state(v, "delay/control");
  }
  void after_state_set() {
    est_norm_ = ctrl_->estimate_norm();
    u_ = std::clamp(held_, -umax_, umax_);  // the input held since the last instant (the sample's y'' uses it)
    stepper_.invalidate();
  }
  std::vector<long> task_periods() const { return {period_}; }
  long startup_ticks() const { return period_ * delay_; }
  void assign_from(const SisoRun& o, std::vector<double>& buffer) {
    line_ = o.line_;
    ctrl_->copy_from(*o.ctrl_);
    copy_visited(const_cast<SisoRun&>(o), *this, buffer);
    copy_base_from(o, plant_, o.plant_);
    est_norm_ = o.est_norm_;
    u_ = o.u_;
  }

  ChannelList channels() {
    ChannelList c;
    time_channel(c);
    c.push_back({"plant/y", "m", "output y (true)", 1, x_.data(), {}});
    c.push_back({"plant/yd", "m/s", "output velocity y' (true)", 1, x_.data() + 1, {}});
    c.push_back({"measurement/y", "m", "measured y at the last sample", 1, &meas_y_, {}});
    c.push_back({"reference/r", "m", "reference (model output y_m for MRAC)", 1, &r_, {}});
    c.push_back({"error/e", "m", "e = r - y (true y)", 1, &e_, {}});
    c.push_back({"error/ed", "m/s", "e' = r' - y' (true)", 1, &ed_, {}});
    c.push_back({"input/u", "N", "applied input (held, after saturation)", 1, &u_, {}});
    c.push_back({"input/saturated", "1", "1 where saturation clipped the input", 1, &sat_, {}});
    const std::size_t estimates = c.size();  // the controller's first channel: its estimates
    ctrl_->channels(c);
    c.push_back({std::string("controller/") + ctrl_->name() + "/true", c[estimates].unit,
                 "true values of the estimated parameters (follow the events)", ctrl_->parameter_count(),
                 x_true_.data(), c[estimates].columns});
    integrator_channel(c, "local error estimate of the step ending at this row (rk45)");
    return c;
  }

 private:
  double T_ = 0;
  long period_ = 1;
  int delay_ = 1;
  model::MassSpringDamper plant_;
  std::unique_ptr<control::SisoController> ctrl_;
  DelayLine<double> line_;
  model::Reference ref_;
  double umax_ = HUGE_VAL;
  // Current values, read by the log channels.
  double held_ = 0, u_ = 0, sat_ = 0, e_ = 0, ed_ = 0, r_ = 0, meas_y_ = 0, est_norm_ = 0;
  State x_ = State::Zero();
  std::vector<double> x_true_;
};

}  // namespace

RunResult simulate_siso(const Scenario& scenario, LogSink* sink) {
  SisoRun run(scenario);
  return run_instants(run, sink, scenario, 1);
}

std::unique_ptr<Loop> siso_loop(const Scenario& scenario) {
  return make_run_loop<SisoRun>(scenario, 1, [](const Scenario& s) { return std::make_unique<SisoRun>(s); });
}

}  // namespace racsim::sim
