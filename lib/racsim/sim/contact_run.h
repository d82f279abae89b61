#pragma once
// The environment's part of a rigid run (docs/contact.md): the wrist force/torque sensor
// (ft_sensor.h), sampled at its own instants, whose delivered wrench fills
// control::TaskSignals::wrench (base coordinates) at the controller's samples, and the contact's
// log: the running peak of |f| and the count of contact losses, both at the instants. Off
// (nothing done, nothing logged) unless the plant has an environment.

#include <algorithm>
#include <string>
#include <cmath>
#include <optional>

#include "racsim/control/signals.h"
#include "racsim/control/task_signals.h"
#include "racsim/core/channel.h"
#include "racsim/sim/ft_sensor.h"
#include "racsim/sim/scenario.h"

namespace racsim::sim {

class ContactPart {
 public:
  bool on() const { return on_; }

  /// From the scenario: on with the plant's environment; the sensor, if given.
  template <class Arm>
  void start(const Scenario& s, const Arm& plant) {
    on_ = plant.has_environment();
    if (!on_ || !s.ft_sensor) return;
    ft_.emplace(*s.ft_sensor, s.integrator.step, s.noise.seed);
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

  /// The contact's metrics at an instant.
  template <class Arm, class State>
  void add_metrics(const Arm& plant, const State& x) {
    if (!on_) return;
    model::Vector6d w;
    const bool active = plant.contact(x, &w).active;
    peak_ = std::max(peak_, w.head<3>().norm());
    if (was_active_ && !active) losses_ += 1;
    was_active_ = active;
  }

 private:
  bool on_ = false;
  std::optional<FtSensor> ft_;
  model::Vector6d delivered_ = model::Vector6d::Zero();  // the sensor's output, its frame (logged)
  double peak_ = 0, losses_ = 0;
  bool was_active_ = false;
};

}  // namespace racsim::sim
