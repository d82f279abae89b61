#pragma once
// Task-space trajectories of a tool frame (docs/task_space.md): segments in time order, each
// over [t0, t1], evaluated analytically into a TaskPoint (model/kinematics.h): the pose (R, p),
// the velocity (v; ω) and the classical acceleration (a; α), all in base coordinates.
//
//   line     p = p0 + σ(t) (p1 − p0),   R = R0 Exp(σ(t) θ k̂)   (R0ᵀ R1 = Exp(θ k̂), θ ∈ [0, π])
//            v = σ' Δp, a = σ'' Δp;     ω = σ' θ R0 k̂, α = σ'' θ R0 k̂
//   quintic  a line with the quintic time scaling (below), starting and ending at rest
//   circle   p = c + ρ (cos φ u + sin φ w), φ = φ0 + Δφ σ(t), (u, w, n̂) right-handed
//            v = ρ φ' (−sin φ u + cos φ w), a = ρ φ'' (−sin φ u + cos φ w) − ρ φ'² (cos φ u + sin φ w)
//            orientation held (R = Rs), or rotating about n̂: R = Exp((φ − φ0) n̂) Rs, ω = φ' n̂, α = φ'' n̂
//   hold     the pose, at rest
// Time scaling σ(t) of s = (t − t0)/(t1 − t0): linear σ = s (constant speed: the velocity jumps
// at the segment's ends) or quintic σ = 10 s³ − 15 s⁴ + 6 s⁵ (at rest at both ends).
// Orientation between two poses: the constant-axis rotation R0 Exp(σ θ k̂), the same path as
// the quaternion slerp from R0 to R1 at the same σ.
// Before the first segment, between segments and after the last, the pose is held.

#include <optional>
#include <string>
#include <vector>

#include <Eigen/Dense>

#include "racsim/model/config_spec.h"
#include "racsim/model/kinematics.h"

namespace racsim::model {

/// A pose in YAML: origin xyz (m) and roll-pitch-yaw rpy (rad, URDF's Rz(y) Ry(p) Rx(r), as
/// plant.tool's); rpy omitted: the orientation of the previous segment's end is held.
struct TaskPoseConfig {
  std::vector<double> xyz{0.0, 0.0, 0.0};
  std::optional<std::vector<double>> rpy;
  template <class A>
  void visit(A& a) {
    a("xyz", xyz, Spec::any("m"));
    a("rpy", rpy, Spec::any("rad"));
    a.check(xyz.size() == 3, "xyz", "expected 3 values (m)");
    a.check(!rpy || rpy->size() == 3, "rpy", "expected 3 values: roll, pitch, yaw (rad)");
  }
};

/// The keys of each segment type (the others are errors that name the type's keys).
inline bool task_segment_has(const std::string& type, const std::string& key) {
  if (key == "type" || key == "t0" || key == "t1") return true;
  if (type == "line" || type == "quintic") return key == "from" || key == "to" || (type == "line" && key == "scaling");
  if (type == "circle")
    return key == "centre" || key == "radius" || key == "normal" || key == "start_angle" || key == "angle" ||
           key == "speed" || key == "scaling" || key == "orientation";
  if (type == "hold") return key == "pose";
  return false;
}

/// One segment of a task-space trajectory over [t0, t1].
struct TaskSegmentConfig {
  std::string type = "line";  ///< line, circle, quintic, hold
  double t0 = 0.0;            ///< s
  double t1 = 1.0;            ///< s, > t0
  // line, quintic
  std::optional<TaskPoseConfig> from;  ///< default: the previous segment's end pose
  std::optional<TaskPoseConfig> to;
  std::string scaling = "linear";      ///< line, circle: linear (constant speed) or quintic
  // circle
  std::vector<double> centre{0.0, 0.0, 0.0};  ///< m
  double radius = 0.1;                        ///< m
  std::vector<double> normal{0.0, 0.0, 1.0};  ///< the plane's normal (any length)
  double start_angle = 0.0;                   ///< rad, φ0, from u towards w (docs/task_space.md)
  std::optional<double> angle;                ///< rad, the angle covered Δφ (signed) ...
  std::optional<double> speed;                ///< ... or m/s along the circle (linear scaling only)
  std::string orientation = "held";           ///< held, or rotate (about the normal with φ)
  // hold
  std::optional<TaskPoseConfig> pose;  ///< default: the previous segment's end pose

  template <class A>
  void visit(A& a) {
    a("type", type, Spec::one_of({"line", "circle", "quintic", "hold"}));
    static const char* const keys[] = {"from", "to", "scaling", "centre", "radius", "normal", "start_angle",
                                       "angle", "speed", "orientation", "pose"};
    for (const char* k : keys)
      a.check(!a.has(k) || task_segment_has(type, k), k, "not a key of a " + type + " segment");
    a("t0", t0, Spec::nonnegative("s"));
    a("t1", t1, Spec::positive("s"));
    a.check(t1 > t0, "t1", "expected t1 > t0");
    const bool writing = A::kWriting;
    if (!writing || type == "line" || type == "quintic") {
      a("from", from);
      a("to", to);
    }
    if (!writing || type == "line" || type == "circle") a("scaling", scaling, Spec::one_of({"linear", "quintic"}));
    if (!writing || type == "circle") {
      a("centre", centre, Spec::any("m"));
      a("radius", radius, Spec::positive("m"));
      a("normal", normal, Spec::any());
      a("start_angle", start_angle, Spec::any("rad"));
      a("angle", angle, Spec::any("rad"));
      a("speed", speed, Spec::any("m/s"));
      a("orientation", orientation, Spec::one_of({"held", "rotate"}));
    }
    if (!writing || type == "hold") a("pose", pose);
    if (type == "line" || type == "quintic") a.check(to.has_value(), "type", "a " + type + " segment needs `to`");
    if (type == "circle") {
      a.check(centre.size() == 3, "centre", "expected 3 values (m)");
      a.check(normal.size() == 3 && (normal[0] != 0 || normal[1] != 0 || normal[2] != 0), "normal",
              "expected 3 values, not all zero");
      a.check(angle.has_value() != speed.has_value(), angle ? "speed" : "type",
              "a circle needs exactly one of angle (rad) and speed (m/s)");
      a.check(!speed || scaling == "linear", "speed", "speed is for scaling linear (constant speed); give angle");
    }
  }
};

/// What is wrong with a list of segments that each read well: time order, the first pose
/// missing, a segment that starts away from the previous end (1e-6 m, 1e-6 rad). key is the
/// path under the list ("3.from"); empty when all is well.
struct TaskSegmentProblem {
  std::string key, message;
};
std::vector<TaskSegmentProblem> task_segment_problems(const std::vector<TaskSegmentConfig>& segments);

/// The trajectory of a tool frame. Construction checks the segments (task_segment_problems:
/// std::invalid_argument with the first); evaluation allocates nothing.
class TaskTrajectory {
 public:
  explicit TaskTrajectory(const std::vector<TaskSegmentConfig>& segments);
  /// The point at t (any t: held before the first segment and after the last).
  void at(double t, TaskPoint& out) const;
  TaskPoint at(double t) const {
    TaskPoint p;
    at(t, p);
    return p;
  }
  /// The segment in effect at t: the one whose [t0, t1] holds t, else the last one that ended
  /// before t (a gap holds its end), else the first.
  int segment_at(double t) const;
  int size() const { return static_cast<int>(seg_.size()); }
  /// The segment's start and end poses (resolved: from the previous end where not given).
  const Pose& start_pose(int i) const { return seg_[static_cast<std::size_t>(i)].start; }
  const Pose& end_pose(int i) const { return seg_[static_cast<std::size_t>(i)].end; }

 private:
  enum class Kind { line, circle, hold };
  struct Segment {
    Kind kind = Kind::hold;
    bool quintic = false;
    double t0 = 0, t1 = 1;
    Pose start, end;
    // line: Δp, and the rotation's axis in base coordinates (R0 k̂) and angle θ
    Eigen::Vector3d dp = Eigen::Vector3d::Zero(), axis = Eigen::Vector3d::UnitZ();
    double theta = 0;
    // circle
    Eigen::Vector3d c = Eigen::Vector3d::Zero(), u = Eigen::Vector3d::UnitX(), w = Eigen::Vector3d::UnitY(),
                    n = Eigen::Vector3d::UnitZ();
    double rho = 0, phi0 = 0, dphi = 0;
    bool rotate = false;
  };
  static void evaluate(const Segment& s, double t, TaskPoint& out);
  std::vector<Segment> seg_;
};

/// The plane's in-plane axes of a circle with normal n̂ (unit): u the base x axis projected on
/// the plane (the base y axis when n̂ is within 25° of x), w = n̂ × u.
void circle_axes(const Eigen::Vector3d& n, Eigen::Vector3d& u, Eigen::Vector3d& w);

}  // namespace racsim::model
