#pragma once
// The environment's part of a rigid run (docs/contact.md): the wrist force/torque sensor
// (ft_sensor.h), which fills control::TaskSignals::wrench at its own samples, and the contact's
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

  /// From the scenario: on with the plant's environment; the sensor, with its signals, if given.
  template <class Arm>
  void start(const Scenario& s, const Arm& plant, control::TaskSignals& task, control::Signals& sig) {
    on_ = plant.has_environment();
    if (!on_ || !s.ft_sensor) return;
    ft_.emplace(*s.ft_sensor, s.integrator.step, s.noise.seed);
    task.has_wrench = true;
    sig.task = &task;
  }

  void channels(ChannelList& c, control::TaskSignals& task) {
    if (!on_) return;
    c.push_back({"plant/peak_contact_force", "N", "largest |f| of the contact so far (at the instants)", 1, &peak_, {}});
    c.push_back({"plant/contact_losses", "1", "transitions from contact to free so far (at the instants)", 1,
                 &losses_, {}});
    if (ft_)
      c.push_back({"measurement/wrench", "",
                   std::string("the F/T sensor's delivered wrench (f; n) at the tool's origin, ") +
                       (ft_->tool_frame() ? "tool axes" : "base coordinates"),
                   6, task.wrench.data(), {"fx [N]", "fy [N]", "fz [N]", "nx [N*m]", "ny [N*m]", "nz [N*m]"}});
  }

  /// The sensor's sample at tick n, if due: the true wrench at x in the sensor's frame.
  template <class Arm, class State>
  void sense(long n, const Arm& plant, const State& x, control::TaskSignals& task) {
    if (!ft_ || !ft_->due(n)) return;
    model::Vector6d w;
    Eigen::Matrix3d R;
    plant.contact(x, &w, &R);
    if (ft_->tool_frame()) {
      const Eigen::Vector3d f = R.transpose() * w.head<3>(), m = R.transpose() * w.tail<3>();
      w.head<3>() = f;
      w.tail<3>() = m;
    }
    task.wrench = ft_->sample(n, w);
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
  double peak_ = 0, losses_ = 0;
  bool was_active_ = false;
};

}  // namespace racsim::sim
