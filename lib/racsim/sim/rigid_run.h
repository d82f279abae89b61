#pragma once
// The loop of a rigid arm of n joints under a blocks controller, for any arm
// type (the closed-form two-link arm, a serial arm): the hooks of
// run_instants (instant_loop.h) in the order of SPEC 8.
//
// An Arm offers: kDof (its joint count, or Eigen::Dynamic), State (q, q'
// stacked, 2n), dof(), derivatives(t, x, u) with u a JVec, apply(name, op,
// value) for events, parameters() (what its regressors' true vectors are made
// of) and channels(ChannelList&) (its own logged quantities). The plant kind
// (plants.cpp) instantiates the loop. The quantities of every step are vectors
// of the arm's own size (fixed for the two-link arm: its speed stays); the
// controller, which runs at the samples, works on JVec.

#include <algorithm>
#include <cmath>
#include <memory>
#include <type_traits>
#include <stdexcept>
#include <utility>
#include <vector>

#include "racsim/control/controller.h"
#include "racsim/control/task_signals.h"
#include "racsim/control/task_space.h"
#include "racsim/model/kinematics.h"
#include "racsim/model/serial_description.h"
#include "racsim/sim/contact_run.h"
#include "racsim/sim/instant_loop.h"
#include "racsim/sim/run_parts.h"
#include "racsim/sim/scheduler.h"

namespace racsim::sim {

/// The units of an arm's joint quantities: rad, rad/s, rad/s², N·m unless the Arm says it
/// is linear (kLinear: the mass-spring-damper's m, m/s, m/s², N).
struct JointUnits {
  const char *q, *qd, *qdd, *u;
  const char *q_text, *u_text;  // " rad", " N*m": after a number in a message
};
template <class Arm, class = void>
struct ArmUnits {
  static constexpr JointUnits value{"rad", "rad/s", "rad/s^2", "N*m", " rad", " N*m"};
};
template <class Arm>
struct ArmUnits<Arm, std::enable_if_t<Arm::kLinear>> {
  static constexpr JointUnits value{"m", "m/s", "m/s^2", "N", " m", " N"};
};

/// True when Arm logs quantities of its state (refresh_logged(x) before a log row: a serial
/// arm's tool frame).
template <class Arm, class = void>
inline constexpr bool kLogsState = false;
template <class Arm>
inline constexpr bool kLogsState<Arm, std::void_t<decltype(std::declval<const Arm&>().refresh_logged(
                                          std::declval<const typename Arm::State&>()))>> = true;

/// True when Arm has a serial arm's kinematics (model/kinematics.h): the task-space laws run on it.
template <class Arm>
inline constexpr bool kToolKinematics = std::is_same_v<Arm, model::SerialArm>;

/// True when Arm can touch an environment (a serial arm: has_environment(), contact(x, w, R),
/// contact_switching(x); docs/contact.md).
template <class Arm, class = void>
inline constexpr bool kHasContact = false;
template <class Arm>
inline constexpr bool kHasContact<Arm, std::void_t<decltype(std::declval<const Arm&>().has_environment())>> = true;

/// The per-joint vector of a run on Arm: fixed-size when the arm's joint count is.
template <class Arm>
using JointVector = Eigen::Matrix<double, Arm::kDof, 1, 0, Arm::kDof == Eigen::Dynamic ? kMaxJoints : Arm::kDof, 1>;

template <class Arm>
class RigidRun : public RunBase<typename Arm::State, JointVector<Arm>> {
  using Base = RunBase<typename Arm::State, JointVector<Arm>>;

 public:
  using State = typename Arm::State;
  using JV = JointVector<Arm>;

  /// `family`: the arm's regressors (null if the controller has no feedforward).
  RigidRun(const Scenario& s, Arm plant, const model::RegressorFamily* family)
      : Base(s, plant.dof()),
        plant_(std::move(plant)),
        n_(plant_.dof()),
        controller_(control::build_controller(s.controller, n_, family)),
        scheduler_(*controller_, h_) {
    if (!s.initial.q || !s.logging.period) throw std::invalid_argument("simulate: scenario is not resolved");
    x_ = State::Zero(2 * n_);
    for (int i = 0; i < n_; ++i) {
      x_(i) = s.initial.q->at(static_cast<std::size_t>(i));
      x_(n_ + i) = s.initial.qd.at(static_cast<std::size_t>(i));
    }
    umax_ = s.saturation.expand<JV>(n_);
    saturates_ = !(umax_.array() == HUGE_VAL).all();
    input_limits_ = s.limits.u_max < HUGE_VAL || s.limits.du_max < HUGE_VAL;
    meas_q_ = meas_qd_ = u_ = sat_ = e_ = ed_ = y_ = r_ = rd_ = rdd_ = u_last_ = JV::Zero(n_);
    ff_ = controller_->feedforward();
    if (ff_) x_true_.resize(ff_->regressor().size());
    parts_.resize(static_cast<std::size_t>(scheduler_.block_count()), JVec::Zero(n_));
    if constexpr (kHasContact<Arm>) contact_.start(s, plant_);
    if (traj_.task()) sig_.task = &task_;  // a task trajectory: its reference at every sample
    if constexpr (kToolKinematics<Arm>)
      if (s.controller.needs_task_signals()) {
        if (!plant_.tool()) throw std::invalid_argument("simulate: the task-space blocks need a plant.tool");
        task_on_ = true;
        sig_.task = &task_;
        const auto ts = s.controller.task_space.value_or(control::TaskSpaceConfig{});
        if (ts.project) {
          project_ = true;
          const Eigen::Matrix3d R = model::rpy_rotation(ts.rpy.at(0), ts.rpy.at(1), ts.rpy.at(2));
          S_ = control::selection(R, Eigen::Map<const control::Vec6>(ts.motion.data()));
          for (const auto& p : ts.phases)
            S_phases_.emplace_back(p.t, control::selection(R, Eigen::Map<const control::Vec6>(p.motion.data())));
        }
      }
  }

  int dof() const { return n_; }

  ChannelList channels() {
    constexpr JointUnits U = ArmUnits<Arm>::value;
    ChannelList c;
    time_channel(c);
    c.push_back({"plant/q", U.q, "joint positions (true)", n_, x_.data(), {}});
    c.push_back({"plant/qd", U.qd, "joint velocities (true)", n_, x_.data() + n_, {}});
    plant_.channels(c);
    c.push_back({"measurement/q", U.q, "measured positions at the last sample (noise, quantization)", n_,
                 meas_q_.data(), {}});
    c.push_back({"measurement/qd", U.qd, "measured velocities at the last sample", n_, meas_qd_.data(), {}});
    c.push_back({"reference/r", U.q, "desired positions r", n_, r_.data(), {}});
    c.push_back({"reference/rd", U.qd, "desired velocities r'", n_, rd_.data(), {}});
    c.push_back({"reference/rdd", U.qdd, "desired accelerations r''", n_, rdd_.data(), {}});
    if (traj_.task()) task_log_.channels(c);
    c.push_back({"error/e", U.q, "tracking error e = r - q (true q)", n_, e_.data(), {}});
    c.push_back({"error/ed", U.qd, "velocity error e' = r' - q' (true)", n_, ed_.data(), {}});
    c.push_back({"error/y", U.qd, "filtered error y = e' + Lambda e (true)", n_, y_.data(), {}});
    c.push_back({"input/u", U.u, "applied torque (held sum, after saturation)", n_, u_.data(), {}});
    c.push_back({"input/saturated", "1", "1 where saturation clipped the input", n_, sat_.data(), {}});
    controller_channels(c, scheduler_, *controller_, parts_, ff_, x_true_, "held output",
                        "true parameter vector of the regressor (follows the events)", U.u);
    integrator_channel(c, "local error estimate of the step ending at this row (rk45)");
    if constexpr (kHasContact<Arm>) contact_.channels(c);
    return c;
  }

  // ---- the hooks of run_instants (instant_loop.h), in their order ----
  bool events(long n, double t) {
    const bool changed = apply_events(n, t, plant_);
    plant_changed_ = plant_changed_ || changed;
    event_now_ = changed;
    return changed;
  }
  bool sample(long n, double t, RunResult& r) {
    traj_.at(t, r_, rd_, rdd_);
    if constexpr (kHasContact<Arm>) contact_.sense(n, plant_, x_);  // the F/T sensor's sample, if due
    if (!scheduler_.due(n)) return false;
    if (traj_.task()) task_.ref = traj_.task()->point(), task_.has_ref = true;
    // One draw per signal per instant, in the order q1..qn, q1'..qn'.
    for (int i = 0; i < n_; ++i) meas_q_(i) = sensors_.angle(x_(i), i);
    for (int i = 0; i < n_; ++i) meas_qd_(i) = sensors_.rate(x_(n_ + i), i);
    control::set_signals(sig_, t, meas_q_, meas_qd_, r_, rd_, rdd_, controller_->lambda);  // in place: no copies
    if constexpr (kToolKinematics<Arm>)
      if (task_on_) {
        task_signals();
        if (project_) project_signals();
      }
    scheduler_.run(n, sig_);
    xbar_norm_ = controller_->estimate_norm();
    ++r.samples;
    return true;
  }
  void input_and_errors(double) {
    // Saturate the held sum; the errors on the true state. Written on the arm's own vector
    // type (for the two-link arm, fixed-size: the same vectorized code as before n joints).
    // Without saturation the input is the held sum and nothing is clipped (sat_ stays 0); e' and
    // y, which only the log reads, are formed for the logged rows (refresh_logged).
    constexpr int K = Arm::kDof;
    const Eigen::Map<const JV> held(scheduler_.held_sum().data(), n_);
    if (saturates_) {
      u_ = held.cwiseMax(-umax_).cwiseMin(umax_);
      sat_ = (u_.array() != held.array()).template cast<double>().matrix();
    } else {
      u_ = held;
    }
    e_ = r_ - x_.template segment<K>(0, n_);
  }
  bool diverged(double t, RunResult& r) {
    constexpr JointUnits U = ArmUnits<Arm>::value;
    // The quick test of every instant, without input limits: each |e_i| within e_max (which a
    // non-finite q fails too, r being finite), the velocities finite, ‖x̄‖ finite and within
    // its limit. Otherwise the whole test (arm_diverged: within_limits, the reason only when it fails).
    if (!input_limits_) {
      const LimitsConfig& lim = s_.limits;
      bool ok = std::isfinite(xbar_norm_) && xbar_norm_ <= lim.xbar_norm_max;
      for (int i = 0; i < n_; ++i) ok = ok && std::abs(e_(i)) <= lim.e_max && std::isfinite(x_(n_ + i));
      if (ok) return false;
    }
    return arm_diverged(x_, xbar_norm_, e_, u_, s_.limits, t, r, U.q_text, U.u_text, Base::last_input());
  }
  void add_metrics(double t) {
    add_arm_metrics(t, e_, u_, xbar_norm_, saturates_ && sat_.sum() > 0);
    if constexpr (kHasContact<Arm>)  // the reference's tool origin: the task trajectory's, or r's
      contact_.add_metrics(t, plant_, x_, [this]() -> Eigen::Vector3d {
        if (traj_.task()) return traj_.task()->point().pose.p;
        return model::frame_pose(plant_, r_, *plant_.tool()).p;
      });
    Base::remember_input(u_);
  }
  /// The run's metrics: the arm's, and the contact's (sim/metrics.h).
  Metrics metrics() const {
    Metrics m = Base::metrics();
    if constexpr (kHasContact<Arm>) contact_.fill(m);
    return m;
  }
  void step(double t) {
    // A new input on a plant affine in it: the kept first stage is corrected, not re-evaluated.
    if constexpr (Arm::kInputAffine) {
      if (input_changed_) {
        const JVec du = u_ - u_last_;
        stepper_.adjust_first_stage([&](State& k1) { plant_.input_response(x_, du, k1); });
        input_changed_ = false;
      }
      u_last_ = u_;
    }
    if constexpr (kHasContact<Arm>)
      if (contact_.on()) {  // the contact's transitions located inside the step (sim/integrator.h)
        integrate_located([this](double tt, const State& x) { return plant_.derivatives(tt, x, u_); },
                          [this](const State& x) { return plant_.contact_switching(x); },
                          [this](int free) { plant_.hold_contact(free < 0 ? model::ContactMode::law
                                                                 : free ? model::ContactMode::free
                                                                        : model::ContactMode::pushing); },
                          t, x_);
        return;
      }
    // x' = f(t, x) under the held input u_ (the integrator never sees the controller).
    // Inlined into the integrator's stages: the stage states stay in registers, no call per stage
    // on the chain of seven evaluations (which sets the step's time).
    integrate([this](double tt, const State& x) __attribute__((always_inline)) { return plant_.derivatives(tt, x, u_); },
              t, x_);
  }
  void invalidate() {
    if constexpr (Arm::kInputAffine)
      if (!event_now_) {  // only the input may change here: step() corrects the first stage
        input_changed_ = true;
        return;
      }
    stepper_.invalidate();
  }
  void refresh_logged() {
    constexpr int K = Arm::kDof;
    const Eigen::Map<const JV> lambda(controller_->lambda.data(), n_);
    ed_ = rd_ - x_.template segment<K>(n_, n_);
    y_ = ed_ + lambda.cwiseProduct(e_);
    if constexpr (kLogsState<Arm>) plant_.refresh_logged(x_);  // a serial arm's tool frame
    if (traj_.task()) task_log_.refresh(*traj_.task(), x_.head(n_));
    for (int b = 0; b < scheduler_.block_count(); ++b) parts_[static_cast<std::size_t>(b)] = scheduler_.held(b);
    if (ff_ && plant_changed_) x_true_ = ff_->regressor().true_parameters({plant_.parameters(), {}, {}});
    plant_changed_ = false;
  }

  /// The task-space signals of the sample (control/task_signals.h): the tool frame at the measured
  /// q, q' (pose, twist J q', J), and, without a task trajectory, the reference's tool frame from r, r', r''
  /// (pose, J r', J r'' + J' r').
  void task_signals() {
    const model::ToolFrame& tool = *plant_.tool();
    model::jacobian(plant_, meas_q_, tool, task_.J, &task_.measured.pose);
    task_.measured.velocity.noalias() = task_.J * meas_qd_;
    task_.has_measured = true;
    // The F/T sensor's last delivery, in base coordinates (a tool-frame reading turned by the
    // measured tool axes, as the controller would).
    if constexpr (kHasContact<Arm>) contact_.deliver(task_, task_.measured.pose.R);
    if (traj_.task()) return;  // the task trajectory's own point (sample())
    model::jacobian(plant_, r_, tool, J_ref_, &task_.ref.pose);
    task_.ref.velocity.noalias() = J_ref_ * rd_;
    task_.ref.acceleration.noalias() = J_ref_ * rdd_;
    task_.ref.acceleration += model::jacobian_dot_qdot(plant_, r_, rd_, tool);
    task_.has_ref = true;
  }

  /// The joint signals of the motion directions (controller.task_space.project): e, e' and r'' by
  /// P = J⁺ S J (control/task_space.h), then y, σ', σ'' from them.
  void project_signals() {
    // The selection of the sample's phase (controller.task_space.phases).
    P_ = control::motion_projection(task_.J, control::selection_at(S_phases_, S_, sig_.t));
    sig_.e = P_ * sig_.e;
    sig_.ed = P_ * sig_.ed;
    a_.noalias() = P_ * rdd_;
    const JVec& lambda = controller_->lambda;
    for (int i = 0; i < n_; ++i) {
      sig_.y(i) = sig_.ed(i) + lambda(i) * sig_.e(i);
      sig_.sd(i) = meas_qd_(i) + sig_.y(i);
      sig_.sdd(i) = a_(i) + lambda(i) * sig_.ed(i);
    }
  }

  // ---- the loop's state (sim/loop.h): what the analysis layer perturbs ----
  /// The plant's q, q', every block's state, the held outputs and delay lines, the F/T sensor's.
  void visit_state(StateVisitor& v) {
    v("plant", "q", x_.data(), n_, StateKind::joints);
    v("plant", "qd", x_.data() + n_, n_, StateKind::joints);
    controller_->visit_state(v);
    scheduler_.visit_state(v);
    if constexpr (kHasContact<Arm>) contact_.visit_state(v);  // the F/T sensor's filter, delay line, delivery
  }
  /// The controller's task periods (ticks), and the F/T sensor's: the loop's hyperperiod is their lcm.
  std::vector<long> task_periods() const {
    std::vector<long> p = scheduler_.periods();
    if constexpr (kHasContact<Arm>) contact_.add_period(p);
    return p;
  }
  long startup_ticks() const {
    long n = scheduler_.startup_ticks();
    if constexpr (kHasContact<Arm>) n = std::max(n, contact_.startup_ticks());
    return n;
  }
  /// After a visitor wrote the state: what follows from it is recomputed.
  void after_state_set() {
    xbar_norm_ = controller_->estimate_norm();
    stepper_.invalidate();
    input_changed_ = false;
  }
  /// Every state of o, a loop of the same scenario (its visited state and the rest).
  void assign_from(const RigidRun& o, std::vector<double>& buffer) {
    scheduler_.copy_from(o.scheduler_);
    copy_visited(const_cast<RigidRun&>(o), *this, buffer);
    Base::copy_base_from(o, plant_, o.plant_);
    plant_changed_ = o.plant_changed_;
    event_now_ = o.event_now_;
    input_changed_ = o.input_changed_;
    contact_ = o.contact_;
    task_ = o.task_;
    u_last_ = o.u_last_;
    xbar_norm_ = o.xbar_norm_;
  }

 private:
  using Base::apply_events, Base::integrate, Base::integrate_located, Base::add_arm_metrics, Base::time_channel, Base::integrator_channel;
  using Base::s_, Base::h_, Base::traj_, Base::stepper_, Base::sensors_;

  Arm plant_;
  int n_;
  std::unique_ptr<control::Controller> controller_;
  Scheduler scheduler_;
  const control::FeedforwardBlock* ff_ = nullptr;
  JV umax_;
  bool saturates_ = true;       // some joint's saturation is finite
  bool input_limits_ = true;    // limits.u_max or du_max given
  control::Signals sig_;        // the signals of the last sample (filled in place)
  TaskLog task_log_;            // a task trajectory's logged channels
  bool plant_changed_ = true;  // the true parameter vector is recomputed after events only
  bool event_now_ = false;      // an event acted at this instant (the plant itself changed)
  bool input_changed_ = false;  // a sample at this instant may have changed the input
  JV u_last_;                   // the input of the last step
  bool task_on_ = false;        // a task-space block runs: the samples fill task_
  bool project_ = false;        // the joint signals are the motion directions' (project_signals)
  control::Mat6 S_;             // the motion selection, base coordinates
  std::vector<std::pair<double, control::Mat6>> S_phases_;  // later ones, from their times on
  JMat P_;                      // its joint-space projection at the last sample
  JVec a_;                      // P r''
  control::TaskSignals task_;   // the task-space signals (sig_.task points here with a task trajectory or task_on_)
  model::Jacobian J_ref_;       // J at the reference (task_signals)

  // Current values, read by the log channels.
  double xbar_norm_ = 0;
  State x_;
  JV meas_q_, meas_qd_;
  JV r_, rd_, rdd_;  // the reference at this instant
  JV e_, ed_, y_, u_, sat_;
  std::vector<JVec> parts_;
  model::ParamVec x_true_;
  ContactPart contact_;        // the environment's part: the F/T sensor, the contact's log (contact_run.h)
};

/// Runs a resolved scenario on `arm` (whose regressors are `family`).
template <class Arm>
RunResult simulate_rigid(const Scenario& s, Arm arm, const model::RegressorFamily* family, LogSink* sink) {
  RigidRun<Arm> run(s, std::move(arm), family);
  return run_instants(run, sink, s, run.dof());
}

}  // namespace racsim::sim
