// Task-space trajectories (model/task_trajectory.h) and the inverse kinematics
// (model/inverse_kinematics.h) against independent facts: each segment's velocity and
// acceleration against central differences of its positions and rotations (ω from the log of
// R(t + h) R(t − h)ᵀ), continuity at the joins, the orientation path against Eigen's quaternion
// slerp, and the IK's solution against the forward kinematics, its q' against J q' = ẋ and
// against the differences of q, its q'' against the differences of q' (second order in h).
#include <gtest/gtest.h>

#include <cmath>

#include "racsim/model/inverse_kinematics.h"
#include "racsim/model/serial_description.h"
#include "racsim/model/task_trajectory.h"
#include "serial_fixtures.h"

namespace racsim::model {
namespace {

using Eigen::Matrix3d;
using Eigen::Vector3d;

TaskPoseConfig pose(Vector3d p, std::optional<Vector3d> rpy = std::nullopt) {
  TaskPoseConfig c;
  c.xyz = {p.x(), p.y(), p.z()};
  if (rpy) c.rpy = std::vector<double>{rpy->x(), rpy->y(), rpy->z()};
  return c;
}

// A path of every kind: a line at constant speed turning the tool, a gap, a quintic move, a
// circle turning the tool with the quintic scaling, a circle at constant speed, a hold.
std::vector<TaskSegmentConfig> every_kind() {
  std::vector<TaskSegmentConfig> v;
  TaskSegmentConfig line;
  line.type = "line";
  line.t0 = 0.2;
  line.t1 = 1.0;
  line.from = pose({0.5, 0.1, 0.3}, Vector3d(0.1, -0.2, 0.3));
  line.to = pose({0.6, -0.1, 0.4}, Vector3d(0.5, 0.4, -0.6));
  v.push_back(line);
  TaskSegmentConfig q;
  q.type = "quintic";
  q.t0 = 1.2;
  q.t1 = 2.0;
  q.to = pose({0.55, 0.0, 0.35});  // orientation held
  v.push_back(q);
  TaskSegmentConfig c;
  c.type = "circle";
  c.t0 = 2.0;
  c.t1 = 3.0;
  c.normal = {0.2, -0.3, 1.0};
  Vector3d u, w;
  const Vector3d n = Vector3d(0.2, -0.3, 1.0).normalized();
  circle_axes(n, u, w);
  c.radius = 0.05;
  c.start_angle = 0.7;
  const Vector3d centre = Vector3d(0.55, 0.0, 0.35) - 0.05 * (std::cos(0.7) * u + std::sin(0.7) * w);
  c.centre = {centre.x(), centre.y(), centre.z()};
  c.angle = 4.0;
  c.scaling = "quintic";
  c.orientation = "rotate";
  v.push_back(c);
  TaskSegmentConfig c2 = c;
  c2.t0 = 3.0;
  c2.t1 = 4.0;
  c2.start_angle = 4.7;
  c2.angle.reset();
  c2.speed = -0.2;
  c2.scaling = "linear";
  c2.orientation = "held";
  v.push_back(c2);
  TaskSegmentConfig h;
  h.type = "hold";
  h.t0 = 4.0;
  h.t1 = 4.5;
  v.push_back(h);
  return v;
}

Vector3d log_rotation(const Matrix3d& R) {
  const Eigen::AngleAxisd aa(R);
  return aa.angle() * aa.axis();
}

TEST(TaskTrajectory, VelocityAndAccelerationAreTheDerivativesOfThePose) {
  const TaskTrajectory traj(every_kind());
  const double h = 1e-5;
  int checked = 0;
  for (int i = 0; i < traj.size(); ++i) {
    // Inside each segment (the differences must not straddle a join).
    const double t0 = i == 0 ? 0.2 : i == 1 ? 1.2 : i == 2 ? 2.0 : i == 3 ? 3.0 : 4.0;
    const double t1 = i == 0 ? 1.0 : i == 1 ? 2.0 : i == 2 ? 3.0 : i == 3 ? 4.0 : 4.5;
    for (int k = 1; k < 10; ++k) {
      const double t = t0 + (t1 - t0) * k / 10.0;
      const TaskPoint P = traj.at(t), Pp = traj.at(t + h), Pm = traj.at(t - h);
      const Vector3d v_fd = (Pp.pose.p - Pm.pose.p) / (2 * h);
      const Vector3d a_fd = (Pp.velocity.head<3>() - Pm.velocity.head<3>()) / (2 * h);
      const Vector3d a_fd2 = (Pp.pose.p - 2 * P.pose.p + Pm.pose.p) / (h * h);
      const Vector3d w_fd = log_rotation(Pp.pose.R * Pm.pose.R.transpose()) / (2 * h);
      const Vector3d al_fd = (Pp.velocity.tail<3>() - Pm.velocity.tail<3>()) / (2 * h);
      EXPECT_LT((P.velocity.head<3>() - v_fd).norm(), 1e-8) << "segment " << i << " t " << t;
      EXPECT_LT((P.acceleration.head<3>() - a_fd).norm(), 1e-7) << "segment " << i << " t " << t;
      EXPECT_LT((P.acceleration.head<3>() - a_fd2).norm(), 1e-3) << "segment " << i << " t " << t;
      EXPECT_LT((P.velocity.tail<3>() - w_fd).norm(), 1e-8) << "segment " << i << " t " << t;
      EXPECT_LT((P.acceleration.tail<3>() - al_fd).norm(), 1e-7) << "segment " << i << " t " << t;
      EXPECT_LT((P.pose.R.transpose() * P.pose.R - Matrix3d::Identity()).norm(), 1e-14);
      ++checked;
    }
  }
  EXPECT_EQ(checked, 45);
  // Something moved: the line's and circle's velocities are not zero.
  EXPECT_GT(traj.at(0.6).velocity.norm(), 0.1);
  EXPECT_GT(traj.at(2.5).velocity.tail<3>().norm(), 1.0);
  // The constant-speed circle runs at its speed, 0.2 m/s.
  EXPECT_NEAR(traj.at(3.5).velocity.head<3>().norm(), 0.2, 1e-14);
}

TEST(TaskTrajectory, SegmentsJoinAndThePoseIsHeldOutsideThem) {
  const auto segs = every_kind();
  const TaskTrajectory traj(segs);
  for (int i = 0; i + 1 < traj.size(); ++i) {
    EXPECT_LT((traj.end_pose(i).p - traj.start_pose(i + 1).p).norm(), 1e-6) << i;
    EXPECT_LT((traj.end_pose(i).R - traj.start_pose(i + 1).R).norm(), 1e-6) << i;
    // The pose is continuous across the join (the end of i approached from inside).
    const double t1 = segs[static_cast<std::size_t>(i)].t1;
    EXPECT_LT((traj.at(t1 - 1e-9).pose.p - traj.at(segs[static_cast<std::size_t>(i + 1)].t0).pose.p).norm(), 1e-6);
  }
  // Before the first segment, in the gap [1, 1.2], after the last: held, at rest.
  EXPECT_EQ(traj.at(0.0).pose.p, traj.start_pose(0).p);
  EXPECT_EQ(traj.at(0.0).velocity, Vector6d::Zero());
  EXPECT_EQ(traj.at(1.1).pose.p, traj.end_pose(0).p);
  EXPECT_EQ(traj.at(1.1).velocity, Vector6d::Zero());
  EXPECT_EQ(traj.at(9.0).pose.p, traj.end_pose(4).p);
  EXPECT_EQ(traj.segment_at(1.1), 0);
  EXPECT_EQ(traj.segment_at(0.0), 0);
  EXPECT_EQ(traj.segment_at(2.5), 2);
  // The quintic segment starts and ends at rest.
  EXPECT_LT(traj.at(1.2).velocity.norm() + traj.at(2.0 - 1e-12).velocity.norm(), 1e-9);
  // The circle's radius: every point at 0.05 m from the centre, in the plane.
  const Vector3d c(segs[2].centre[0], segs[2].centre[1], segs[2].centre[2]);
  const Vector3d n = Vector3d(0.2, -0.3, 1.0).normalized();
  for (double t = 2.0; t <= 4.0; t += 0.1) {
    EXPECT_NEAR((traj.at(t).pose.p - c).norm(), 0.05, 1e-14);
    EXPECT_NEAR((traj.at(t).pose.p - c).dot(n), 0.0, 1e-15);
  }
}

TEST(TaskTrajectory, OrientationIsTheSlerpBetweenThePoses) {
  const auto segs = every_kind();
  const TaskTrajectory traj(segs);
  const Matrix3d R0 = rpy_rotation(0.1, -0.2, 0.3), R1 = rpy_rotation(0.5, 0.4, -0.6);
  EXPECT_LT((traj.at(0.2).pose.R - R0).norm(), 1e-15);
  EXPECT_LT((traj.at(1.0).pose.R - R1).norm(), 1e-14);
  const Eigen::Quaterniond q0(R0), q1(R1);
  for (int k = 0; k <= 8; ++k) {
    const double s = k / 8.0;  // the line's linear scaling: σ = s
    const Matrix3d slerp = q0.slerp(s, q1).toRotationMatrix();
    EXPECT_LT((traj.at(0.2 + 0.8 * s).pose.R - slerp).norm(), 1e-14) << s;
  }
  // ω is constant along the line: θ/T about the fixed axis.
  const Eigen::AngleAxisd aa(R0.transpose() * R1);
  EXPECT_NEAR(traj.at(0.5).velocity.tail<3>().norm(), aa.angle() / 0.8, 1e-13);
}

TEST(TaskTrajectory, SegmentProblemsNameTheSegment) {
  auto segs = every_kind();
  EXPECT_TRUE(task_segment_problems(segs).empty());
  segs[1].from = pose({0.6, -0.1, 0.41});  // 1 cm off the line's end
  auto p = task_segment_problems(segs);
  ASSERT_EQ(p.size(), 1u);
  EXPECT_EQ(p[0].key, "1.from");
  EXPECT_NE(p[0].message.find("0.01 m"), std::string::npos) << p[0].message;
  segs = every_kind();
  segs[2].centre[0] += 0.002;
  p = task_segment_problems(segs);
  ASSERT_EQ(p.size(), 2u);  // the circle, and the next circle which starts at the (moved) end
  EXPECT_EQ(p[0].key, "2.centre");
  segs = every_kind();
  segs[1].t0 = 0.9;
  p = task_segment_problems(segs);
  ASSERT_EQ(p.size(), 1u);
  EXPECT_EQ(p[0].key, "1.t0");
  segs = every_kind();
  segs[0].from.reset();
  p = task_segment_problems(segs);
  ASSERT_FALSE(p.empty());
  EXPECT_EQ(p[0].key, "0");
  EXPECT_THROW(TaskTrajectory{segs}, std::invalid_argument);
}

// ---- the inverse kinematics --------------------------------------------------------------

TEST(TaskRows, DefaultsAndNames) {
  EXPECT_EQ(task_rows({}, 6).count, 6);
  EXPECT_EQ(task_rows({}, 3).names(), "x, y, z");
  EXPECT_EQ(task_rows({"z", "x"}, 2).names(), "x, z");
  EXPECT_THROW(task_rows({}, 2), std::invalid_argument);
  EXPECT_THROW(task_rows({"x"}, 2), std::invalid_argument);
  EXPECT_THROW(task_rows({"x", "q"}, 2), std::invalid_argument);
}

struct Arm {
  const char* name;
  std::shared_ptr<const SerialDescription> d;
  ToolFrame tool;
  TaskRows rows;
  JVec q0;  // a configuration away from singularities
  std::vector<TaskSegmentConfig> segments;
};

// The PUMA with a turned tool 10 cm beyond its flange: a line turning the tool, then a circle
// turning it about the normal, all six components. The thesis's two-link arm in its x-z plane.
std::vector<Arm> arms() {
  std::vector<Arm> out;
  {
    Arm a{"puma", serial_description(testing_support::puma560_dh()), {}, task_rows({}, 6), JVec(6), {}};
    a.tool = tool_frame(*a.d, "link6", Vector3d(0.01, -0.02, 0.1), Vector3d(0.2, 0.1, -0.3));
    a.q0 << 0.3, 0.6, 2.6, 0.4, 0.9, -0.5;
    const Pose X0 = frame_pose(SerialArm(a.d), a.q0, a.tool);
    const Vector3d rpy0 = X0.R.eulerAngles(2, 1, 0).reverse();  // URDF rpy: R = Rz(y) Ry(p) Rx(r)
    TaskSegmentConfig line;
    line.type = "line";
    line.scaling = "quintic";
    line.t0 = 0;
    line.t1 = 1;
    line.from = pose(X0.p, rpy0);
    line.to = pose(X0.p + Vector3d(0.05, -0.08, 0.04), rpy0 + Vector3d(0.2, -0.15, 0.3));
    a.segments.push_back(line);
    const Vector3d p1 = X0.p + Vector3d(0.05, -0.08, 0.04);
    TaskSegmentConfig c;
    c.type = "circle";
    c.t0 = 1;
    c.t1 = 2;
    c.radius = 0.04;
    c.centre = {p1.x() - 0.04, p1.y(), p1.z()};  // normal z: u = x, start angle 0
    c.angle = 5.0;
    c.scaling = "quintic";
    c.orientation = "rotate";
    a.segments.push_back(c);
    out.push_back(a);
  }
  {
    Arm a{"two_link", serial_description(testing_support::thesis_two_link_dh()), {}, task_rows({"x", "z"}, 2), JVec(2), {}};
    a.tool = tool_frame(*a.d, "link2", Vector3d(0.05, 0, 0), Vector3d(0, 0, 0));
    a.q0 << 0.4, 1.2;
    const Pose X0 = frame_pose(SerialArm(a.d), a.q0, a.tool);
    TaskSegmentConfig c;
    c.type = "circle";
    c.t0 = 0;
    c.t1 = 1.5;
    c.normal = {0, 1, 0};  // the x-z plane; u = x, w = n × u = -z
    c.radius = 0.1;
    c.centre = {X0.p.x() - 0.1, X0.p.y(), X0.p.z()};
    c.angle = 6.283185307179586;
    c.scaling = "quintic";
    a.segments.push_back(c);
    out.push_back(a);
  }
  return out;
}

TEST(InverseKinematics, SolutionAndExactDerivatives) {
  IkConfig cfg;
  for (const auto& a : arms()) {
    const TaskTrajectory traj(a.segments);
    TaskReference ref(traj, InverseKinematics(SerialArm(a.d), a.tool, a.rows, cfg), a.q0);
    InverseKinematics check(SerialArm(a.d), a.tool, a.rows, cfg);
    const int n = a.q0.size();
    const double h = 1e-3, t_end = a.segments.back().t1;
    JVec q(n), qd(n), qdd(n);
    std::vector<JVec> Q, QD, QDD;
    int most_iterations = 0;
    for (int k = 0; k * h <= t_end + 1e-12; ++k) {
      const double t = k * h;
      const auto res = ref.at(t, q, qd, qdd);
      ASSERT_TRUE(res.converged) << a.name << " t " << t;
      if (k > 0) most_iterations = std::max(most_iterations, res.iterations);
      Q.push_back(q);
      QD.push_back(qd);
      QDD.push_back(qdd);
      // FK(q) equals the pose in the task rows; J q' equals the reference twist there.
      const TaskPoint& X = ref.point();
      const FrameMotion m = frame_motion(SerialArm(a.d), q, qd, a.tool);
      Vector6d err;
      err.head<3>() = X.pose.p - m.pose.p;
      err.tail<3>() = log_rotation(X.pose.R * m.pose.R.transpose());
      // The acceleration J q'' + J'q' of the joint reference equals the task's.
      Jacobian J;
      jacobian(SerialArm(a.d), q, a.tool, J);
      const Vector6d acc = J * qdd + m.bias;
      for (int i = 0; i < a.rows.count; ++i) {
        const int r = a.rows.index[static_cast<std::size_t>(i)];
        EXPECT_LT(std::abs(err(r)), 1e-12) << a.name << " t " << t;
        EXPECT_LT(std::abs(m.velocity(r) - X.velocity(r)), 1e-12) << a.name << " t " << t;
        EXPECT_LT(std::abs(acc(r) - X.acceleration(r)), 1e-9) << a.name << " t " << t;
      }
    }
    // Warm-started, one or two Newton iterations per instant.
    EXPECT_LE(most_iterations, 2) << a.name;
    // q' and q'' against central differences of q and q'. Both are exact derivatives: the
    // difference error is O(h²) (checked by halving h below). Not across a join, where the
    // jerk jumps (the difference of q' is then first order in h).
    double worst_qd = 0, worst_qdd = 0;
    for (std::size_t k = 1; k + 1 < Q.size(); ++k) {
      bool straddles = false;
      for (const auto& sg : a.segments)
        for (const double tj : {sg.t0, sg.t1}) straddles = straddles || std::abs(tj - k * h) < 1.5 * h;
      if (straddles) continue;
      worst_qd = std::max(worst_qd, ((Q[k + 1] - Q[k - 1]) / (2 * h) - QD[k]).cwiseAbs().maxCoeff());
      worst_qdd = std::max(worst_qdd, ((QD[k + 1] - QD[k - 1]) / (2 * h) - QDD[k]).cwiseAbs().maxCoeff());
    }
    EXPECT_LT(worst_qd, 1e-3) << a.name;
    EXPECT_LT(worst_qdd, 1e-2) << a.name;
    // Second order: at one instant inside a segment, the difference error at h and h/2.
    const double t = 0.37 * t_end;
    auto fd_error = [&](double hh) {
      TaskReference r2(traj, InverseKinematics(SerialArm(a.d), a.tool, a.rows, cfg), a.q0);
      JVec qa(n), qda(n), qdda(n), qb(n), qdb(n), qddb(n), qc(n), qdc(n), qddc(n);
      // From q0 along the path to t - hh (coarse steps: the warm start follows), then t, t + hh.
      for (double s = 0; s < t - hh; s += 0.01) r2.at(s, qa, qda, qdda);
      r2.at(t - hh, qa, qda, qdda);
      r2.at(t, qb, qdb, qddb);
      r2.at(t + hh, qc, qdc, qddc);
      return std::make_pair(((qc - qa) / (2 * hh) - qdb).norm(), ((qdc - qda) / (2 * hh) - qddb).norm());
    };
    const auto e1 = fd_error(2e-3), e2 = fd_error(1e-3);
    EXPECT_GT(e1.first / e2.first, 3.5) << a.name << " " << e1.first << " " << e2.first;
    EXPECT_LT(e1.first / e2.first, 4.5) << a.name;
    EXPECT_GT(e1.second / e2.second, 3.5) << a.name << " " << e1.second << " " << e2.second;
    EXPECT_LT(e1.second / e2.second, 4.5) << a.name;
  }
}

TEST(InverseKinematics, ConvergesFromAFarSeedAndFailsOnAnUnreachablePose) {
  IkConfig cfg;
  const auto a = arms()[0];
  InverseKinematics ik(SerialArm(a.d), a.tool, a.rows, cfg);
  const Pose X = frame_pose(SerialArm(a.d), a.q0, a.tool);
  JVec q = a.q0 + (JVec(6) << 0.3, -0.2, 0.25, 0.4, -0.3, 0.5).finished();
  const auto res = ik.solve(X, q);
  ASSERT_TRUE(res.converged) << res.residual;
  EXPECT_LT((ik.pose(q).p - X.p).norm(), 1e-12);
  EXPECT_GT(ik.sigma_min_rows(), 1e-2);
  // The check's shortcut |det A| / ‖A‖_F^(m−1) is a lower bound of σ_min (and not zero here);
  // above it, the SVD's value itself.
  EXPECT_LE(ik.sigma_min_rows_if_below(0.0), ik.sigma_min_rows() * (1 + 1e-12));
  EXPECT_GT(ik.sigma_min_rows_if_below(0.0), 1e-6);
  EXPECT_EQ(ik.sigma_min_rows_if_below(1e9), ik.sigma_min_rows());
  // From the zero configuration (the PUMA's wrist singularity, q5 = 0): the damped step.
  JVec z = JVec::Zero(6);
  EXPECT_TRUE(ik.solve(X, z).converged);
  // 3 m away: beyond the PUMA's reach (about 0.9 m).
  Pose far = X;
  far.p = Vector3d(3, 0, 0.5);
  JVec q2 = a.q0;
  const auto bad = ik.solve(far, q2);
  EXPECT_FALSE(bad.converged);
  EXPECT_GT(bad.residual, 1.0);
  EXPECT_EQ(bad.iterations, cfg.max_iterations);
}

}  // namespace
}  // namespace racsim::model
