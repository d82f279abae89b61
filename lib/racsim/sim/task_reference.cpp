#include "racsim/sim/task_reference.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <vector>

#include "racsim/core/strings.h"
#include "racsim/model/kinematics.h"
#include "racsim/model/serial_description.h"

namespace racsim::sim {

namespace {

/// plant.tool of a serial scenario.
model::ToolFrame scenario_tool(const Scenario& s, const model::SerialDescription& arm) {
  const auto& t = *s.plant.tool;
  return model::tool_frame(arm, t.link, Eigen::Vector3d(t.xyz.at(0), t.xyz.at(1), t.xyz.at(2)),
                           Eigen::Vector3d(t.rpy.at(0), t.rpy.at(1), t.rpy.at(2)));
}

}  // namespace

JVec task_start(const Scenario& s) {
  const int n = joints(s);
  JVec q = JVec::Zero(n);
  const std::vector<double>* from = s.initial.q ? &*s.initial.q
                                    : (s.task_trajectory && s.task_trajectory->ik.q_seed) ? &*s.task_trajectory->ik.q_seed
                                                                                          : nullptr;
  if (from)
    for (int i = 0; i < n && i < static_cast<int>(from->size()); ++i) q(i) = (*from)[static_cast<std::size_t>(i)];
  return q;
}

std::unique_ptr<model::TaskReference> make_task_reference(const Scenario& s, const JVec& q_start) {
  if (!s.task_trajectory || !s.plant.tool) throw std::invalid_argument("the scenario has no task_trajectory and plant.tool");
  const auto arm = model::serial_description(s.plant);
  const model::ToolFrame tool = scenario_tool(s, *arm);
  const model::TaskRows rows = model::task_rows(s.task_trajectory->components, arm->dof());
  model::InverseKinematics ik(model::SerialArm(arm), tool, rows, s.task_trajectory->ik);
  return std::make_unique<model::TaskReference>(model::TaskTrajectory(s.task_trajectory->segments), std::move(ik),
                                                q_start);
}

std::optional<TaskProblem> task_path_problem(const Scenario& s) {
  auto ref = make_task_reference(s, task_start(s));
  const double h = s.integrator.step;
  const long n_end = ticks(s.duration, h);
  const int n = ref->ik().dof();
  const auto& cfg = s.task_trajectory->ik;
  JVec r(n), rd(n), rdd(n);
  for (long k = 0; k <= n_end; ++k) {
    const double t = static_cast<double>(k) * h;
    const auto res = ref->at(t, r, rd, rdd);
    // The singular values only where a problem is possible: σ_min ≥ |det A| / σ_max^(m−1) ≥
    // |det A| / ‖A‖_F^(m−1) (skipping the SVD where that bound already clears the threshold).
    const double sigma = res.converged ? ref->ik().sigma_min_rows_if_below(cfg.sigma_min) : 0.0;
    if (res.converged && sigma >= cfg.sigma_min) continue;
    // The messages (built only for the instant that fails).
    const int seg = ref->trajectory().segment_at(t);
    const std::string key = "task_trajectory.segments." + std::to_string(seg);
    const Eigen::Vector3d& p = ref->point().pose.p;
    const std::string where = "at t = " + format_number(t) + " s (segment " + std::to_string(seg) + ", tool at " +
                              format_vector(p.data(), 3) + " m)";
    if (!res.converged)
      return TaskProblem{key, "the pose " + where + " is not reachable: the inverse kinematics (" +
                                  ref->ik().rows().names() + ") did not converge in " +
                                  std::to_string(cfg.max_iterations) + " iterations, residual " +
                                  format_short(res.residual, 3) + " (m, rad) above ik.tolerance " +
                                  format_short(cfg.tolerance, 3) + "; it stopped at q = " +
                                  format_vector(r.data(), n) + " rad"};
    return TaskProblem{key, "the path passes a singularity " + where + ": sigma_min of the task rows (" +
                                ref->ik().rows().names() + ") of J is " + format_short(sigma, 3) +
                                ", below ik.sigma_min = " + format_short(cfg.sigma_min, 3) + ", at q = " +
                                format_vector(r.data(), n) + " rad"};
  }
  return std::nullopt;
}

SurfaceApproach surface_approach(const Scenario& s) {
  if (!s.environment || !s.environment->plane || !s.plant.tool)
    throw std::invalid_argument("the scenario has no environment.plane and plant.tool");
  const auto& plane = *s.environment->plane;
  const Eigen::Vector3d p0(plane.point.at(0), plane.point.at(1), plane.point.at(2));
  const Eigen::Vector3d n = Eigen::Vector3d(plane.normal.at(0), plane.normal.at(1), plane.normal.at(2)).normalized();
  const double h = s.integrator.step;
  const long n_end = ticks(s.duration, h);
  SurfaceApproach best;
  best.distance = HUGE_VAL;
  auto consider = [&](double t, const Eigen::Vector3d& p) {
    const double d = n.dot(p - p0);
    if (d < best.distance) best = {d, t, p};
  };
  if (s.task_trajectory) {  // the task trajectory's own point: no IK needed
    const model::TaskTrajectory path(s.task_trajectory->segments);
    model::TaskPoint X;
    for (long k = 0; k <= n_end; ++k) {
      const double t = static_cast<double>(k) * h;
      path.at(t, X);
      consider(t, X.pose.p);
    }
    return best;
  }
  // The tool frame at the joint reference (joints without an entry: the zero reference).
  const auto desc = model::serial_description(s.plant);
  const model::SerialArm arm(desc);
  const model::ToolFrame tool = scenario_tool(s, *desc);
  const int dof = desc->dof();
  const int given = std::min(dof, static_cast<int>(s.trajectory.size()));
  const model::Trajectory joint(std::vector<model::JointTrajectoryConfig>(s.trajectory.begin(), s.trajectory.begin() + given));
  JVec q = JVec::Zero(dof), r(given), rd(given), rdd(given);
  for (long k = 0; k <= n_end; ++k) {
    const double t = static_cast<double>(k) * h;
    if (given > 0) {
      joint.at(t, r, rd, rdd);
      q.head(given) = r;
    }
    consider(t, model::frame_pose(arm, q, tool).p);
  }
  return best;
}

std::optional<TaskProblem> surface_reach_problem(const Scenario& s) {
  if (!s.environment || !s.environment->plane || !s.plant.tool || !s.controller.force_blocks()) return std::nullopt;
  const SurfaceApproach a = surface_approach(s);
  if (a.distance <= kSurfaceReachTolerance) return std::nullopt;
  const bool task = s.task_trajectory.has_value();
  return TaskProblem{
      task ? "task_trajectory" : "trajectory",
      std::string("the reference never reaches the surface (environment.plane) that the force loop (scheme ") +
          s.controller.scheme + ") is to press on: its tool point stays above the plane at every integrator step " +
          "(0 <= t <= " + format_number(s.duration) + " s); its closest approach is " + format_short(a.distance, 4) +
          " m above it at t = " + format_number(a.t) + " s (tool at " + format_vector(a.p.data(), 3) +
          " m), more than the tolerance of " + format_number(kSurfaceReachTolerance) + " m; bring the " +
          (task ? "task trajectory" : "trajectory") + " down to the surface, or move environment.plane.point"};
}

ReferenceSource::ReferenceSource(const Scenario& s) : joint_(s.trajectory) {
  if (s.task_trajectory) task_ = make_task_reference(s, task_start(s));
}

void TaskLog::channels(ChannelList& c) {
  const std::vector<std::string> xyz = {"x", "y", "z"};
  c.push_back({"reference/tool_p", "m", "the task-space reference: the tool frame's origin (base coordinates)", 3,
               p_ref_.data(), xyz});
  c.push_back({"reference/tool_R", "1", "the task-space reference: the tool frame's axes, the rotation matrix row by row",
               9, R_, {"R11", "R12", "R13", "R21", "R22", "R23", "R31", "R32", "R33"}});
  c.push_back({"error/tool_p", "m", "the reference minus the true tool position (base coordinates)", 3, err_.data(),
               xyz});
}

void TaskLog::refresh(const model::TaskReference& ref, const JVec& q_true) {
  const model::Pose& X = ref.point().pose;
  p_ref_ = X.p;
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) R_[3 * i + j] = X.R(i, j);
  err_ = X.p - ref.ik().pose(q_true).p;
}

}  // namespace racsim::sim
