#pragma once
// Task-space signals of one sample, beside the joint signals (signals.h), for the laws that act
// in the tool's frame (hybrid position/force, impedance, admittance; docs/contact.md). The run
// fills them only when the scenario has a task-space reference or a force/torque sensor;
// otherwise Signals::task is null and no joint-space law sees a difference.
//
// Everything is in base (world) coordinates at the tool frame's origin; twists and wrenches are
// stacked linear part first (KDL's layout, model/kinematics.h): velocity (v; ω), wrench (f; n).

#include "racsim/model/kinematics.h"

namespace racsim::control {

struct TaskSignals {
  /// The task-space reference at the sample: pose, velocity, acceleration (model/task_trajectory.h).
  model::TaskPoint ref;
  bool has_ref = false;
  /// The tool frame from the measured q and q': pose, twist J q', and J'q' in `acceleration`.
  model::TaskPoint measured;
  /// J(q) at the measured q, 6 x n.
  model::Jacobian J;
  bool has_measured = false;
  /// The wrench the environment exerts on the tool, as the force/torque sensor last delivered it
  /// (its period, delay, noise and filter applied), N and N·m.
  model::Vector6d wrench = model::Vector6d::Zero();
  bool has_wrench = false;
};

}  // namespace racsim::control
