#include "racsim/model/task_trajectory.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "racsim/core/strings.h"
#include "racsim/model/serial_description.h"

namespace racsim::model {

using Eigen::Matrix3d;
using Eigen::Vector3d;

namespace {

constexpr double kJoinPosition = 1e-6;  // m: a segment's start this close to the previous end joins it
constexpr double kJoinAngle = 1e-6;     // rad

Vector3d vec3(const std::vector<double>& v) { return Vector3d(v.at(0), v.at(1), v.at(2)); }

// The angle of the rotation R0ᵀ R1 (0 … π).
double rotation_angle(const Matrix3d& R0, const Matrix3d& R1) {
  return Eigen::AngleAxisd(R0.transpose() * R1).angle();
}

// σ, σ', σ'' of s = (t − t0)/(t1 − t0) clamped to [0, 1], linear or quintic.
void time_scaling(bool quintic, double t0, double t1, double t, double& sg, double& sgd, double& sgdd) {
  const double T = t1 - t0;
  if (!quintic) {  // on the closed [t0, t1] at the speed 1/T (the pose is held outside)
    sg = std::min(std::max((t - t0) / T, 0.0), 1.0);
    sgd = 1.0 / T;
    sgdd = 0.0;
    return;
  }
  if (t <= t0 || t >= t1) {
    sg = t <= t0 ? 0.0 : 1.0;
    sgd = sgdd = 0.0;
    return;
  }
  const double s = (t - t0) / T;
  const double s2 = s * s, s3 = s2 * s;
  sg = s3 * (10 - 15 * s + 6 * s2);
  sgd = 30 * s2 * (1 - 2 * s + s2) / T;
  sgdd = 60 * s * (1 - 3 * s + 2 * s2) / (T * T);
}

// A pose from YAML; rpy omitted: R_held.
Pose pose_of(const TaskPoseConfig& c, const Matrix3d& R_held) {
  Pose X;
  X.p = vec3(c.xyz);
  X.R = c.rpy ? rpy_rotation(c.rpy->at(0), c.rpy->at(1), c.rpy->at(2)) : R_held;
  return X;
}

// The problem with a start pose that does not join the previous end, or "".
std::string join_problem(const Pose& start, const Pose& prev_end, bool check_orientation) {
  const double dp = (start.p - prev_end.p).norm();
  const double da = check_orientation ? rotation_angle(prev_end.R, start.R) : 0.0;
  if (dp <= kJoinPosition && da <= kJoinAngle) return {};
  return "the segment starts " + format_short(dp, 3) + " m" +
         (check_orientation ? " and " + format_short(da, 3) + " rad" : std::string()) +
         " away from the previous segment's end (at " + format_vector(prev_end.p.data(), 3) +
         " m); a segment starts where the previous one ends (within 1e-6 m and 1e-6 rad)";
}

}  // namespace

void circle_axes(const Vector3d& n, Vector3d& u, Vector3d& w) {
  const Vector3d ref = std::abs(n.x()) > 0.9 ? Vector3d::UnitY() : Vector3d::UnitX();
  u = (ref - ref.dot(n) * n).normalized();
  w = n.cross(u);
}

std::vector<TaskSegmentProblem> task_segment_problems(const std::vector<TaskSegmentConfig>& segments) {
  std::vector<TaskSegmentProblem> out;
  Pose prev;  // the previous segment's end
  for (std::size_t i = 0; i < segments.size(); ++i) {
    const TaskSegmentConfig& c = segments[i];
    const std::string at = std::to_string(i);
    if (i > 0 && c.t0 < segments[i - 1].t1)
      out.push_back({at + ".t0", "expected t0 at or after the previous segment's t1 (" +
                                     format_number(segments[i - 1].t1) + " s): segments in time order"});
    if (c.type == "line" || c.type == "quintic") {
      if (!c.from && i == 0) out.push_back({at, "the first segment needs `from` (its start pose)"});
      if (c.from && i > 0) {
        const Pose start = pose_of(*c.from, prev.R);
        if (auto why = join_problem(start, prev, c.from->rpy.has_value()); !why.empty())
          out.push_back({at + ".from", why});
      }
      const Pose start = c.from ? pose_of(*c.from, prev.R) : prev;
      if (c.to) prev = pose_of(*c.to, start.R);
    } else if (c.type == "hold") {
      if (!c.pose && i == 0) out.push_back({at, "the first segment needs `pose`"});
      if (c.pose && i > 0)
        if (auto why = join_problem(pose_of(*c.pose, prev.R), prev, c.pose->rpy.has_value()); !why.empty())
          out.push_back({at + ".pose", why});
      if (c.pose) prev = pose_of(*c.pose, prev.R);
    } else if (c.type == "circle" && c.centre.size() == 3 && c.normal.size() == 3) {
      const Vector3d n = vec3(c.normal).normalized();
      Vector3d u, w;
      circle_axes(n, u, w);
      Pose start = prev;
      start.p = vec3(c.centre) + c.radius * (std::cos(c.start_angle) * u + std::sin(c.start_angle) * w);
      if (i > 0)
        if (auto why = join_problem(start, prev, false); !why.empty())
          out.push_back({at + ".centre", "the circle's start point c + radius (cos(start_angle) u + sin(start_angle) w) = " +
                                             format_vector(start.p.data(), 3) + " m: " + why});
      const double dphi = c.angle ? *c.angle : (c.speed ? *c.speed * (c.t1 - c.t0) / c.radius : 0.0);
      const double phi1 = c.start_angle + dphi;
      prev.p = vec3(c.centre) + c.radius * (std::cos(phi1) * u + std::sin(phi1) * w);
      if (c.orientation == "rotate") prev.R = Eigen::AngleAxisd(dphi, n).toRotationMatrix() * start.R;
      else prev.R = start.R;
    }
  }
  return out;
}

TaskTrajectory::TaskTrajectory(const std::vector<TaskSegmentConfig>& segments) {
  if (segments.empty()) throw std::invalid_argument("task_trajectory.segments: expected at least one segment");
  if (const auto p = task_segment_problems(segments); !p.empty())
    throw std::invalid_argument("task_trajectory.segments." + p[0].key + ": " + p[0].message);
  Pose prev;
  for (const auto& c : segments) {
    Segment s;
    s.t0 = c.t0;
    s.t1 = c.t1;
    if (c.type == "line" || c.type == "quintic") {
      s.kind = Kind::line;
      s.quintic = c.type == "quintic" || c.scaling == "quintic";
      s.start = c.from ? pose_of(*c.from, prev.R) : prev;
      s.end = pose_of(*c.to, s.start.R);
      s.dp = s.end.p - s.start.p;
      const Eigen::AngleAxisd aa(s.start.R.transpose() * s.end.R);
      s.theta = aa.angle();
      s.axis = s.start.R * aa.axis();  // R0 k̂: the axis is fixed in the base too
    } else if (c.type == "hold") {
      s.kind = Kind::hold;
      s.start = s.end = c.pose ? pose_of(*c.pose, prev.R) : prev;
    } else {
      s.kind = Kind::circle;
      s.quintic = c.scaling == "quintic";
      s.c = vec3(c.centre);
      s.n = vec3(c.normal).normalized();
      circle_axes(s.n, s.u, s.w);
      s.rho = c.radius;
      s.phi0 = c.start_angle;
      s.dphi = c.angle ? *c.angle : *c.speed * (c.t1 - c.t0) / c.radius;
      s.rotate = c.orientation == "rotate";
      s.start = prev;
      s.start.p = s.c + s.rho * (std::cos(s.phi0) * s.u + std::sin(s.phi0) * s.w);
      TaskPoint end;
      evaluate(s, s.t1, end);
      s.end = end.pose;
    }
    prev = s.end;
    seg_.push_back(s);
  }
}

int TaskTrajectory::segment_at(double t) const {
  int k = 0;
  for (int i = 0; i < size(); ++i)
    if (seg_[static_cast<std::size_t>(i)].t0 <= t) k = i;
  return k;
}

void TaskTrajectory::at(double t, TaskPoint& out) const {
  const Segment& s = seg_[static_cast<std::size_t>(segment_at(t))];
  if (t < s.t0 || t > s.t1) {  // before the first segment, or in a gap or after the last: held
    out.pose = t < s.t0 ? s.start : s.end;
    out.velocity.setZero();
    out.acceleration.setZero();
    return;
  }
  evaluate(s, t, out);
}

void TaskTrajectory::evaluate(const Segment& s, double t, TaskPoint& out) {
  auto v = out.velocity.head<3>(), w = out.velocity.tail<3>();
  auto a = out.acceleration.head<3>(), al = out.acceleration.tail<3>();
  if (s.kind == Kind::hold) {
    out.pose = s.start;
    out.velocity.setZero();
    out.acceleration.setZero();
    return;
  }
  double sg, sgd, sgdd;
  time_scaling(s.quintic, s.t0, s.t1, t, sg, sgd, sgdd);
  if (s.kind == Kind::line) {
    out.pose.p = s.start.p + sg * s.dp;
    v = sgd * s.dp;
    a = sgdd * s.dp;
    // R0 Exp(σ θ k̂) = Exp(σ θ R0 k̂) R0: a rotation about the fixed base axis R0 k̂.
    out.pose.R = Eigen::AngleAxisd(sg * s.theta, s.axis).toRotationMatrix() * s.start.R;
    w = (sgd * s.theta) * s.axis;
    al = (sgdd * s.theta) * s.axis;
    return;
  }
  // circle
  const double phi = s.phi0 + s.dphi * sg, phid = s.dphi * sgd, phidd = s.dphi * sgdd;
  const double c = std::cos(phi), sn = std::sin(phi);
  const Vector3d radial = c * s.u + sn * s.w, tangent = -sn * s.u + c * s.w;
  out.pose.p = s.c + s.rho * radial;
  v = (s.rho * phid) * tangent;
  a = (s.rho * phidd) * tangent - (s.rho * phid * phid) * radial;
  if (s.rotate) {
    out.pose.R = Eigen::AngleAxisd(phi - s.phi0, s.n).toRotationMatrix() * s.start.R;
    w = phid * s.n;
    al = phidd * s.n;
  } else {
    out.pose.R = s.start.R;
    w.setZero();
    al.setZero();
  }
}

}  // namespace racsim::model
