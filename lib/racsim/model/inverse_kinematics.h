#pragma once
// Damped-least-squares inverse kinematics of a tool frame, with exact derivatives
// (docs/task_space.md), and the joint reference of a task-space trajectory.
//
// Task rows: m of the six components (x, y, z, rx, ry, rz) of the tool's pose, m = n (square,
// non-redundant; redundancy is left for later). A = the rows of J (model/kinematics.h).
// Residual at q: e = rows of (p_ref − p(q); log(R_ref R(q)ᵀ)), base coordinates.
// Newton with a damped-least-squares step:
//   Δq = Aᵀ (A Aᵀ + λ² I)⁻¹ e,   λ² = damping (1 − μ/σ_s)² if μ < σ_s, else 0,
//   μ = |det A|^(1/m) (the manipulability's m-th root, the singular values' geometric mean),
//   σ_s = ik.sigma_min;  ‖Δq‖∞ limited to 0.5 rad.
// Since μ ≥ σ_min(A), the step is the undamped Newton step wherever the path check admits the
// path (σ_min(A) ≥ σ_s): quadratic convergence to e = 0. Converged: max |e_i| ≤ tolerance.
// Then at the converged q, exactly:
//   A q' = ẋ_rows,   A q'' = ẍ_rows − (J' q')_rows   (ẋ = (v; ω), ẍ = (a; α), a classical).
// Nothing allocates on the heap after construction.

#include <array>
#include <optional>
#include <string>
#include <vector>

#include "racsim/core/types.h"
#include "racsim/model/config_spec.h"
#include "racsim/model/kinematics.h"
#include "racsim/model/task_trajectory.h"

namespace racsim::model {

struct IkConfig {
  double damping = 1e-2;      ///< λ² at a singular A (μ = 0); m² and rad² mixed as the rows are
  double tolerance = 1e-12;   ///< m and rad: converged when every |e_i| is at most this
  int max_iterations = 50;    ///< Newton iterations per instant at most
  double sigma_min = 1e-3;    ///< the singularity threshold: σ_min of the task rows below it is an error
  /// The configuration the first instant's IK starts from when initial.q is not given (rad; zeros).
  std::optional<std::vector<double>> q_seed;
  template <class A>
  void visit(A& a) {
    a("damping", damping, Spec::nonnegative());
    a("tolerance", tolerance, Spec::positive("m, rad"));
    a("max_iterations", max_iterations, Spec::positive().at_most(10000));
    a("sigma_min", sigma_min, Spec::positive());
    a("q_seed", q_seed, Spec::any("rad"));
  }
};

/// The scenario's `task_trajectory:` key: the tool's trajectory, the task rows, the IK.
struct TaskReferenceConfig {
  std::vector<TaskSegmentConfig> segments;
  std::vector<std::string> components;  ///< empty: the default for n joints (task_rows)
  IkConfig ik;
  template <class A>
  void visit(A& a) {
    a("segments", segments);
    if (!A::kWriting || !components.empty()) a("components", components);
    a("ik", ik);
    a.check(!segments.empty(), "segments", "expected at least one segment");
    static const std::vector<std::string> names = {"x", "y", "z", "rx", "ry", "rz"};
    for (std::size_t i = 0; i < components.size(); ++i) {
      a.check_choice(components[i], names, "components." + std::to_string(i));
      for (std::size_t j = 0; j < i; ++j)
        a.check(components[i] != components[j], "components." + std::to_string(i), "component named twice");
    }
    for (const auto& p : task_segment_problems(segments)) a.check(false, "segments." + p.key, p.message);
  }
};

/// The task rows: which of the six components (0-2 position x, y, z; 3-5 orientation rx, ry, rz).
struct TaskRows {
  int count = 0;
  std::array<int, 6> index{};
  std::string names() const;  ///< "x, z"
};

/// The rows named (x, y, z, rx, ry, rz), or for none the default of n joints: all six for n = 6,
/// x, y, z for n = 3. Otherwise (another n without names, or m ≠ n) std::invalid_argument
/// saying why.
TaskRows task_rows(const std::vector<std::string>& components, int n);

/// The inverse kinematics of one tool frame on one arm.
class InverseKinematics {
 public:
  InverseKinematics(SerialArm arm, ToolFrame tool, TaskRows rows, const IkConfig& cfg);

  struct Result {
    bool converged = false;
    int iterations = 0;
    double residual = 0;  ///< max |e_i| at the returned q (m, rad)
  };
  /// Newton–DLS from q (in: the start, out: the solution) to the pose X.
  Result solve(const Pose& X, JVec& q);
  /// q', q'' at the q of the last converged solve (its J kept) for the point's velocity and
  /// acceleration.
  void derivatives(const JVec& q, const TaskPoint& x, JVec& qd, JVec& qdd);
  /// σ_min of the task rows of J at the last solve's q.
  double sigma_min_rows() const;
  /// The same where it may be below `threshold`; elsewhere a lower bound of it that is at least
  /// the threshold (|det A| / ‖A‖_F^(m−1), from the solve's LU: no SVD).
  double sigma_min_rows_if_below(double threshold) const;
  /// The tool's pose at q.
  Pose pose(const JVec& q) const { return frame_pose(arm_, q, tool_); }
  const TaskRows& rows() const { return rows_; }
  const IkConfig& config() const { return cfg_; }
  int dof() const { return n_; }

 private:
  using RowMat = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, 0, 6, kMaxJoints>;
  using SqMat = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, 0, 6, 6>;
  using RowVec = Eigen::Matrix<double, Eigen::Dynamic, 1, 0, 6, 1>;
  void residual(const Pose& X, const Pose& at, RowVec& e) const;
  void select(const Vector6d& full, RowVec& out) const;

  SerialArm arm_;
  ToolFrame tool_;
  TaskRows rows_;
  IkConfig cfg_;
  int n_ = 0;
  // Workspace, sized once.
  Jacobian J_;
  RowMat A_;
  SqMat G_;
  RowVec e_, y_;
  Eigen::PartialPivLU<SqMat> lu_;
};

/// A task-space trajectory turned into a joint reference r, r', r'' by the inverse kinematics,
/// warm-started at each call from the previous call's solution extrapolated to t
/// (q + Δt q' + Δt²/2 q''). Called once per instant in increasing t, as a run does; its state
/// (the last solution) is copied with copy_state_from.
class TaskReference {
 public:
  TaskReference(TaskTrajectory traj, InverseKinematics ik, const JVec& q_start);
  /// r = q(t), r' = q'(t), r'' = q''(t); the solve's result (a failure keeps the last iterate).
  template <class V>
  InverseKinematics::Result at(double t, V& r, V& rd, V& rdd) {
    const InverseKinematics::Result res = solve(t);
    r = q_;
    rd = qd_;
    rdd = qdd_;
    return res;
  }
  /// The task-space point of the last call.
  const TaskPoint& point() const { return point_; }
  const TaskTrajectory& trajectory() const { return traj_; }
  InverseKinematics& ik() { return ik_; }
  const InverseKinematics& ik() const { return ik_; }
  /// Starts again from q_start (a fresh run).
  void reset(const JVec& q_start);
  /// The state of o (a reference of the same scenario): its last solution and time.
  void copy_state_from(const TaskReference& o);

 private:
  InverseKinematics::Result solve(double t);
  TaskTrajectory traj_;
  InverseKinematics ik_;
  TaskPoint point_;
  JVec q_, qd_, qdd_;
  double t_last_ = 0;
  bool started_ = false;
};

}  // namespace racsim::model
