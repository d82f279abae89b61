#pragma once
// The reference of a run (docs/task_space.md): the joint trajectory (model/trajectory.h), or the
// scenario's task_trajectory turned into joint references by the inverse kinematics
// (model/inverse_kinematics.h). And the checks of a task trajectory before the run: every
// instant's pose reachable, no instant near a singularity; and, for a force loop, that the
// reference brings the tool to the surface it is to press on.

#include <memory>
#include <optional>
#include <string>

#include "racsim/core/channel.h"
#include "racsim/model/inverse_kinematics.h"
#include "racsim/model/trajectory.h"
#include "racsim/sim/scenario.h"

namespace racsim::sim {

/// The configuration the IK of the first instant starts from: initial.q if given, else
/// task_trajectory.ik.q_seed, else zeros.
JVec task_start(const Scenario& s);

/// The task reference of a scenario with a task_trajectory (plant type serial with a tool),
/// warm-started from q_start. std::invalid_argument if the scenario has none.
std::unique_ptr<model::TaskReference> make_task_reference(const Scenario& s, const JVec& q_start);

/// A task trajectory's problem before the run: key ("task_trajectory.segments.<i>") and message.
struct TaskProblem {
  std::string key, message;
};
/// The first unreachable or near-singular instant of the scenario's task trajectory, checked at
/// every integrator step t = k h, 0 ≤ t ≤ duration, in the run's own order (the same warm
/// starts, so the run meets the same solutions): the IK does not converge, or σ_min of the task
/// rows of J at the solution is below ik.sigma_min. Nothing when all is well.
std::optional<TaskProblem> task_path_problem(const Scenario& s);

/// How far above the plane the reference's tool point may stay and still count as reaching it
/// (m): a force loop presses along the normal on its own, so a reference that stops a few mm
/// short of the surface (puma560_hybrid_press_circle.yaml: 1 mm) still meets it.
inline constexpr double kSurfaceReachTolerance = 0.01;

/// The reference's closest approach to the environment's plane: the least signed distance
/// n·(p_r(t) − p0) of the reference's tool point over the integrator steps t = k h, 0 ≤ t ≤
/// duration (p_r the task trajectory's point, or the tool frame at the joint reference r(t)), and
/// the first instant it is taken, and that point. The scenario needs an environment, a serial plant
/// and a plant.tool.
struct SurfaceApproach {
  double distance = 0;  ///< m, > 0 above the surface
  double t = 0;         ///< s
  Eigen::Vector3d p = Eigen::Vector3d::Zero();
};
SurfaceApproach surface_approach(const Scenario& s);

/// A force loop (force or admittance blocks) with an environment whose reference never comes
/// within kSurfaceReachTolerance of the plane: key (task_trajectory or trajectory) and message
/// with the closest approach. Nothing when it reaches, or when the scenario has no force loop.
std::optional<TaskProblem> surface_reach_problem(const Scenario& s);

/// What a run follows: the joint trajectory, or the task trajectory through the IK.
class ReferenceSource {
 public:
  explicit ReferenceSource(const Scenario& s);
  /// r, r', r'' at t (called once per instant in increasing t: the IK's warm start).
  template <class V>
  void at(double t, V& r, V& rd, V& rdd) {
    if (task_) {
      task_->at(t, r, rd, rdd);
      return;
    }
    joint_.at(t, r, rd, rdd);
  }
  /// The joint trajectory's r, r', r'' (the runs without a task trajectory).
  model::Reference at(double t) const { return joint_.at(t); }
  /// The task reference, or null.
  const model::TaskReference* task() const { return task_.get(); }
  /// The IK's warm-start state of o (a run of the same scenario).
  void copy_state_from(const ReferenceSource& o) {
    if (task_ && o.task_) task_->copy_state_from(*o.task_);
  }

 private:
  model::Trajectory joint_;
  std::unique_ptr<model::TaskReference> task_;
};

/// The logged task-space quantities of a run with a task trajectory: reference/tool_p,
/// reference/tool_R (row by row), error/tool_p (the reference minus the true tool position),
/// refreshed at the log's rows only.
class TaskLog {
 public:
  void channels(ChannelList& c);
  /// From the reference's last point and the true q.
  void refresh(const model::TaskReference& ref, const JVec& q_true);

 private:
  Eigen::Vector3d p_ref_ = Eigen::Vector3d::Zero(), err_ = Eigen::Vector3d::Zero();
  double R_[9] = {};
};

}  // namespace racsim::sim
