#include "racsim/model/kinematics.h"

#include <stdexcept>
#include <vector>

#include "racsim/core/strings.h"
#include "racsim/model/serial_description.h"

namespace racsim::model {

using Eigen::Matrix3d;
using Eigen::Vector3d;

// Named, not anonymous: the library builds in unity batches beside serial_arm.cpp's helpers.
namespace kinematics_detail {

void check_tool(const SerialArm& arm, const ToolFrame& tool) {
  if (tool.link < 0 || tool.link >= arm.dof())
    throw std::out_of_range(arm.description().source + ": a tool frame on link index " + std::to_string(tool.link) +
                            "; the arm's links are 0 to " + std::to_string(arm.dof() - 1));
}

// Every body frame's pose in the base, up to the tool's link, from the poses in the parents.
void base_poses(const SerialArm& arm, const JVec& q, int last, Matrix3d* R, Vector3d* p) {
  Matrix3d Rl[kMaxJoints];
  Vector3d pl[kMaxJoints];
  arm.body_poses(q, Rl, pl);
  R[0] = Rl[0], p[0] = pl[0];
  for (int i = 1; i <= last; ++i) {
    p[i] = p[i - 1] + R[i - 1] * pl[i];
    R[i] = R[i - 1] * Rl[i];
  }
}

}  // namespace kinematics_detail

int link_index(const SerialDescription& d, const std::string& name) {
  std::vector<std::string> names;
  for (std::size_t i = 0; i < d.links.size(); ++i) {
    if (d.links[i].name == name) return static_cast<int>(i);
    names.push_back(d.links[i].name);
  }
  std::string msg = "no link \"" + name + "\" in " + d.source;
  if (const std::string close = closest_match(name, names); !close.empty()) msg += "; did you mean \"" + close + "\"?";
  throw std::invalid_argument(msg + " (the arm's links: " + join(names, ", ") + ")");
}

ToolFrame tool_frame(const SerialDescription& d, const std::string& link, const Vector3d& xyz, const Vector3d& rpy) {
  ToolFrame t;
  t.link = link_index(d, link);
  t.R = rpy_rotation(rpy(0), rpy(1), rpy(2));
  t.p = xyz;
  return t;
}

Pose frame_pose(const SerialArm& arm, const JVec& q, const ToolFrame& tool) {
  kinematics_detail::check_tool(arm, tool);
  Matrix3d R[kMaxJoints];
  Vector3d p[kMaxJoints];
  kinematics_detail::base_poses(arm, q, tool.link, R, p);
  const int k = tool.link;
  return {R[k] * tool.R, p[k] + R[k] * tool.p};
}

void jacobian(const SerialArm& arm, const JVec& q, const ToolFrame& tool, Jacobian& J, Pose* pose) {
  kinematics_detail::check_tool(arm, tool);
  Matrix3d R[kMaxJoints];
  Vector3d p[kMaxJoints];
  kinematics_detail::base_poses(arm, q, tool.link, R, p);
  const int k = tool.link;
  const Vector3d origin = p[k] + R[k] * tool.p;
  J.setZero(6, arm.dof());
  for (int i = 0; i <= k; ++i) {
    // Joint i's twist in base coordinates: the axis w, the velocity u of body i's origin; carried
    // to the tool's origin, u + w × (origin − p_i).
    const Vector6d S = arm.joint_twist(i);
    const Vector3d w = R[i] * S.head<3>(), u = R[i] * S.tail<3>();
    J.col(i).head<3>() = u + w.cross(origin - p[i]);
    J.col(i).tail<3>() = w;
  }
  if (pose) *pose = {R[k] * tool.R, origin};
}

FrameMotion frame_motion(const SerialArm& arm, const JVec& q, const JVec& qd, const ToolFrame& tool) {
  kinematics_detail::check_tool(arm, tool);
  Matrix3d Rl[kMaxJoints];
  Vector3d pl[kMaxJoints];
  arm.body_poses(q, Rl, pl);
  // Outward, in each body's coordinates: its velocity (w; v at its origin) and its spatial
  // acceleration (dw; dv at its origin) at q'' = 0: a_i = X a_{i−1} + v_i × S_i q'_i.
  Vector3d w = Vector3d::Zero(), v = Vector3d::Zero(), dw = Vector3d::Zero(), dv = Vector3d::Zero();
  Matrix3d R = Matrix3d::Identity();
  Vector3d p = Vector3d::Zero();
  for (int i = 0; i <= tool.link; ++i) {
    const Matrix3d Rt = Rl[i].transpose();
    const Vector6d S = arm.joint_twist(i);
    const Vector3d sw = S.head<3>() * qd(i), sv = S.tail<3>() * qd(i);
    dv = Rt * (dv + dw.cross(pl[i]));
    dw = Rt * dw;
    v = Rt * (v + w.cross(pl[i])) + sv;
    w = Rt * w + sw;
    dv += w.cross(sv) + v.cross(sw);  // (w; v) × (sw; sv)
    dw += w.cross(sw);
    p += R * pl[i];
    R = R * Rl[i];
  }
  // At the tool's origin: the velocity and spatial acceleration carried there, and the classical
  // acceleration a = (spatial a) + w × v of that point.
  const Vector3d vt = v + w.cross(tool.p), at = dv + dw.cross(tool.p) + w.cross(vt);
  FrameMotion m;
  m.pose = {R * tool.R, p + R * tool.p};
  m.velocity << R * vt, R * w;
  m.bias << R * at, R * dw;
  return m;
}

Vector6d jacobian_dot_qdot(const SerialArm& arm, const JVec& q, const JVec& qd, const ToolFrame& tool) {
  return frame_motion(arm, q, qd, tool).bias;
}

double sigma_min(const Jacobian& J, JacobianRows rows) {
  using Block = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, 0, 6, kMaxJoints>;
  Block A;
  switch (rows) {
    case JacobianRows::all: A = J; break;
    case JacobianRows::linear: A = J.topRows<3>(); break;
    case JacobianRows::angular: A = J.bottomRows<3>(); break;
  }
  // One-sided Jacobi: the small singular values to relative accuracy (a singular J gives ~1e-16,
  // where the eigenvalues of JᵀJ would give its square root, ~1e-8).
  const Eigen::JacobiSVD<Block> svd(A);
  return svd.singularValues().minCoeff();
}

}  // namespace racsim::model
