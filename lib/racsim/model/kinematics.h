#pragma once
// Kinematics of a serial arm (model/serial_arm.h): the pose of a link or tool frame, its
// geometric Jacobian J(q), the acceleration bias J'(q, q') q', and the smallest singular value
// of J (docs/kinematics.md).
//
// Conventions:
//   - Frames. B_0 is the world frame (gravity along −z; a scenario's plant.base is part of
//     link 1's transform, so "base coordinates" are world coordinates). Link i (0-based here,
//     i < dof()) carries the body frame the dynamics use, B_{i+1} in serial_arm.h's numbering:
//     its DH frame, or its URDF link frame. A tool frame is a fixed pose (R, p) in one link's
//     body frame; a link's own frame is the tool with R = I, p = 0.
//   - Jacobian layout (KDL's): J is 6 x n, rows 0–2 the linear velocity of the tool frame's
//     origin, rows 3–5 its angular velocity, both in base coordinates:
//       (v; ω) = J(q) q'.
//     The columns of the joints past the tool's link are zero.
//   - Bias: J'(q, q') q' = (a; α) at q'' = 0, with a the classical (not spatial) acceleration
//     of the tool's origin and α the angular acceleration, base coordinates: (a; α) = J q'' + J' q'.
// Nothing allocates on the heap.

#include <string>

#include <Eigen/Dense>

#include "racsim/core/types.h"
#include "racsim/model/serial_arm.h"

namespace racsim::model {

// ToolFrame (a frame fixed on one link: its link index, axes R and origin p in the link's body
// frame) is declared in serial_arm.h, whose plant logs one (SerialArm::set_tool).

/// The index of the link named `name` in d. Unknown: std::invalid_argument naming d.source,
/// the closest link name ("did you mean") and the arm's links:
///   no link "lnk6" in plant.dh; did you mean "link6"? (the arm's links: link1, ..., link6)
/// A set-up call: it allocates (the names, for the message).
int link_index(const SerialDescription& d, const std::string& name);

/// The tool on the link named `link` at origin xyz (m) with roll-pitch-yaw angles rpy (rad,
/// URDF's Rz(yaw) Ry(pitch) Rx(roll)), both in the link's body frame. Unknown link: link_index's error.
ToolFrame tool_frame(const SerialDescription& d, const std::string& link, const Eigen::Vector3d& xyz,
                     const Eigen::Vector3d& rpy);

/// A rigid transform: axes R and origin p of a frame in base coordinates.
struct Pose {
  Eigen::Matrix3d R = Eigen::Matrix3d::Identity();
  Eigen::Vector3d p = Eigen::Vector3d::Zero();
};

using Vector6d = Eigen::Matrix<double, 6, 1>;
/// 6 x n, n ≤ kMaxJoints, fixed storage.
using Jacobian = Eigen::Matrix<double, 6, Eigen::Dynamic, 0, 6, kMaxJoints>;

/// A point of a task-space reference (model/task_trajectory.h) or a measured tool frame: the pose,
/// the velocity (v; ω) and the acceleration (a; α) of the frame's origin, base coordinates (a the
/// classical acceleration, as in J'q' below).
struct TaskPoint {
  Pose pose;
  Vector6d velocity = Vector6d::Zero();
  Vector6d acceleration = Vector6d::Zero();
};

/// The pose of the tool frame in the base at q.
Pose frame_pose(const SerialArm& arm, const JVec& q, const ToolFrame& tool);

/// The geometric Jacobian of the tool frame at q (the layout above), and its pose if asked.
void jacobian(const SerialArm& arm, const JVec& q, const ToolFrame& tool, Jacobian& J, Pose* pose = nullptr);

/// The tool frame's motion at (q, q'), by the recursion of body velocities and accelerations
/// (independent of J): its pose, velocity (v; ω) = J q' and bias (a; α) = J' q', base coordinates.
struct FrameMotion {
  Pose pose;
  Vector6d velocity = Vector6d::Zero();
  Vector6d bias = Vector6d::Zero();
};
FrameMotion frame_motion(const SerialArm& arm, const JVec& q, const JVec& qd, const ToolFrame& tool);

/// J'(q, q') q' of the tool frame (frame_motion's bias).
Vector6d jacobian_dot_qdot(const SerialArm& arm, const JVec& q, const JVec& qd, const ToolFrame& tool);

/// Which rows of J a singular value is of: all six, the linear ones (the tool's position: the
/// measure for an arm of fewer than six joints), or the angular ones.
enum class JacobianRows { all, linear, angular };

/// The smallest singular value of J (of the rows chosen): 0 at a singular configuration, the
/// distance to one otherwise. Of min(rows, n) values. Its unit mixes m and rad for `all`: it
/// changes with the unit of length (docs/kinematics.md).
double sigma_min(const Jacobian& J, JacobianRows rows = JacobianRows::all);

}  // namespace racsim::model
