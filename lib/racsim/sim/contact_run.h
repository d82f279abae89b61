#pragma once
// The environment's part of a rigid run (docs/contact.md): the wrist force/torque sensor
// (ft_sensor.h), sampled at its own instants, whose delivered wrench fills
// control::TaskSignals::wrench (base coordinates) at the controller's samples; the contact's
// log: the running peak of |f| and the count of contact losses, both at the instants; and the
// contact metrics of sim/metrics.h, at the same instants. Off (nothing done, nothing logged)
// unless the plant has an environment.

#include <algorithm>
#include <string>
#include <cmath>
#include <optional>
#include <utility>
#include <vector>

#include "racsim/control/signals.h"
#include "racsim/control/task_signals.h"
#include "racsim/control/task_space.h"
#include "racsim/core/channel.h"
#include "racsim/core/state_visitor.h"
#include "racsim/model/kinematics.h"
#include "racsim/sim/ft_sensor.h"
#include "racsim/sim/metrics.h"
#include "racsim/sim/scenario.h"

namespace racsim::sim {

class ContactPart {
 public:
  bool on() const { return on_; }

  /// From the scenario: on with the plant's environment; the sensor, if given.
  template <class Arm>
  void start(const Scenario& s, const Arm& plant) {
    on_ = plant.has_environment();
    if (!on_) return;
    settle_ = s.metrics.settle_time;
    // The metrics' task frame and selection (all motion without a task-space law), and F_d.
    const auto& c = s.controller;
    if (c.task_space) {
      const auto& ts = *c.task_space;
      Rt_ = model::rpy_rotation(ts.rpy.at(0), ts.rpy.at(1), ts.rpy.at(2));
      s0_ = Eigen::Map<const control::Vec6>(ts.motion.data());
      for (const auto& p : ts.phases) phases_.emplace_back(p.t, Eigen::Map<const control::Vec6>(p.motion.data()));
    }
    const std::vector<double>* F_d = c.force ? &c.force->F_d : c.impedance ? &c.impedance->F_d
                                     : c.admittance ? &c.admittance->F_d : nullptr;
    if (F_d) F_d_ = Eigen::Map<const control::Vec6>(F_d->data());
    if (s.ft_sensor) ft_.emplace(*s.ft_sensor, s.integrator.step, s.noise.seed);
  }

  void channels(ChannelList& c) {
    if (!on_) return;
    c.push_back({"plant/peak_contact_force", "N", "largest |f| of the contact so far (at the instants)", 1, &peak_, {}});
    c.push_back({"plant/contact_losses", "1", "transitions from contact to free so far (at the instants)", 1,
                 &losses_, {}});
    if (ft_)
      c.push_back({"measurement/wrench", "",
                   std::string("the F/T sensor's delivered wrench (f; n) at the tool's origin, ") +
                       (ft_->tool_frame() ? "tool axes" : "base coordinates"),
                   6, delivered_.data(), {"fx [N]", "fy [N]", "fz [N]", "nx [N*m]", "ny [N*m]", "nz [N*m]"}});
  }

  /// The sensor's sample at tick n, if due: the true wrench at x in the sensor's frame.
  template <class Arm, class State>
  void sense(long n, const Arm& plant, const State& x) {
    if (!ft_ || !ft_->due(n)) return;
    model::Vector6d w;
    Eigen::Matrix3d R;
    plant.contact(x, &w, &R);
    if (ft_->tool_frame()) {
      const Eigen::Vector3d f = R.transpose() * w.head<3>(), m = R.transpose() * w.tail<3>();
      w.head<3>() = f;
      w.tail<3>() = m;
    }
    delivered_ = ft_->sample(n, w);
  }

  /// The sensor's last delivery into the controller's task signals, in base coordinates: a
  /// tool-frame reading turned by R, the tool's axes as the controller measures them.
  void deliver(control::TaskSignals& task, const Eigen::Matrix3d& R) const {
    if (!ft_) return;
    if (ft_->tool_frame()) {
      task.wrench.head<3>() = R * delivered_.head<3>();
      task.wrench.tail<3>() = R * delivered_.tail<3>();
    } else {
      task.wrench = delivered_;
    }
    task.has_wrench = true;
  }

  // ---- the loop's state (sim/loop.h), for the analysis layer ----
  /// The sensor's state and the delivery the controller reads until the next one.
  void visit_state(StateVisitor& v) {
    if (!ft_) return;
    ft_->visit_state(v);
    v("ft_sensor", "delivered", delivered_.data(), 6, StateKind::other);
  }
  /// The sensor's period (ticks) beside the controller's tasks', for the loop's hyperperiod.
  void add_period(std::vector<long>& p) const {
    if (ft_) p.push_back(ft_->period_ticks());
  }
  long startup_ticks() const { return ft_ ? ft_->startup_ticks() : 0; }

  /// The contact's metrics at an instant t of the true state x; p_ref() the reference's tool
  /// origin at t (called after settle_time only).
  template <class Arm, class State, class Ref>
  void add_metrics(double t, const Arm& plant, const State& x, Ref&& p_ref) {
    if (!on_) return;
    model::Vector6d w;
    Eigen::Vector3d p;
    const bool active = plant.contact(x, &w, nullptr, &p).active;
    peak_ = std::max(peak_, w.head<3>().norm());
    if (was_active_ && !active) losses_ += 1;
    was_active_ = active;
    if (t < settle_) return;
    const control::Vec6& s = control::selection_at(phases_, s0_, t);
    const Eigen::Vector3d ep = Rt_.transpose() * (p_ref() - p);               // task frame
    const Eigen::Vector3d eF = F_d_.head<3>() + Rt_.transpose() * w.head<3>();  // F_d − F_a, F_a = −f
    double free2 = 0, force2 = 0;
    bool forces = false;
    for (int i = 0; i < 3; ++i) {
      free2 += s(i) * ep(i) * ep(i);
      force2 += (1 - s(i)) * eF(i) * eF(i);
      forces = forces || s(i) == 0;
    }
    // Instants of a non-finite state are left out (as the arm's metrics do: a NaN poisons the RMS).
    if (std::isfinite(free2)) free_.add(std::sqrt(free2));
    if (active && forces && std::isfinite(force2)) force_.add(std::sqrt(force2));
  }
  /// The contact metrics into m (sim/metrics.h).
  void fill(Metrics& m) const {
    if (!on_) return;
    m.contact = true;
    force_.into(m.force_error_max, m.force_error_rms);
    free_.into(m.free_error_max, m.free_error_rms);
    m.impact_peak = peak_;
    m.contact_losses = losses_;
  }

 private:
  bool on_ = false;
  std::optional<FtSensor> ft_;
  model::Vector6d delivered_ = model::Vector6d::Zero();  // the sensor's output, its frame (logged)
  double peak_ = 0, losses_ = 0;
  bool was_active_ = false;
  // The metrics' task frame, selection (and its phases), desired wrench; their accumulators.
  double settle_ = 0;
  Eigen::Matrix3d Rt_ = Eigen::Matrix3d::Identity();
  control::Vec6 s0_ = control::Vec6::Ones(), F_d_ = control::Vec6::Zero();
  std::vector<std::pair<double, control::Vec6>> phases_;
  struct MaxRms {
    double max = 0, sum2 = 0;
    long n = 0;
    void add(double v) { max = std::max(max, v), sum2 += v * v, ++n; }
    void into(double& mx, double& rms) const {
      mx = n ? max : NAN;
      rms = n ? std::sqrt(sum2 / static_cast<double>(n)) : NAN;
    }
  };
  MaxRms force_, free_;
};

}  // namespace racsim::sim
