#include "racsim/model/inverse_kinematics.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <utility>

namespace racsim::model {

namespace {
constexpr double kMaxStep = 0.5;  // rad (m for a prismatic joint): the largest joint change of one iteration
const char* const kComponentNames[6] = {"x", "y", "z", "rx", "ry", "rz"};
}  // namespace

std::string TaskRows::names() const {
  std::string out;
  for (int i = 0; i < count; ++i) out += (i ? ", " : "") + std::string(kComponentNames[index[static_cast<std::size_t>(i)]]);
  return out;
}

TaskRows task_rows(const std::vector<std::string>& components, int n) {
  TaskRows r;
  if (components.empty()) {
    if (n != 6 && n != 3)
      throw std::invalid_argument("an arm of " + std::to_string(n) +
                                  " joints has no default task rows: name " + std::to_string(n) +
                                  " of x, y, z, rx, ry, rz (e.g. [x, z] for a two-link arm in the x-z plane)");
    r.count = n;
    for (int i = 0; i < n; ++i) r.index[static_cast<std::size_t>(i)] = i;
    return r;
  }
  if (components.size() > 6) throw std::invalid_argument("more than 6 task components");
  for (const auto& c : components) {
    const auto* end = kComponentNames + 6;
    const auto* it = std::find(kComponentNames, end, c);
    if (it == end) throw std::invalid_argument("unknown task component \"" + c + "\" (x, y, z, rx, ry, rz)");
    r.index[static_cast<std::size_t>(r.count++)] = static_cast<int>(it - kComponentNames);
  }
  for (int i = 1; i < r.count; ++i)  // the rows in J's order
    for (int j = i; j > 0 && r.index[static_cast<std::size_t>(j - 1)] > r.index[static_cast<std::size_t>(j)]; --j)
      std::swap(r.index[static_cast<std::size_t>(j - 1)], r.index[static_cast<std::size_t>(j)]);
  for (int i = 1; i < r.count; ++i)
    if (r.index[static_cast<std::size_t>(i)] == r.index[static_cast<std::size_t>(i - 1)])
      throw std::invalid_argument("task component " + std::string(kComponentNames[r.index[static_cast<std::size_t>(i)]]) +
                                  " named twice");
  if (r.count != n)
    throw std::invalid_argument(std::to_string(r.count) + " task components (" + r.names() + ") for an arm of " +
                                std::to_string(n) + " joints: the inverse kinematics needs as many as joints (" +
                                (r.count < n ? "redundancy is not handled yet" : "more rows than joints") + ")");
  return r;
}

InverseKinematics::InverseKinematics(SerialArm arm, ToolFrame tool, TaskRows rows, const IkConfig& cfg)
    : arm_(std::move(arm)), tool_(tool), rows_(rows), cfg_(cfg), n_(arm_.dof()) {
  if (rows_.count != n_) throw std::invalid_argument("inverse kinematics: the task rows must equal the joints");
  J_.resize(6, n_);
  A_.resize(rows_.count, n_);
  G_.resize(rows_.count, rows_.count);
  e_.resize(rows_.count);
  y_.resize(rows_.count);
  lu_ = Eigen::PartialPivLU<SqMat>(rows_.count);
}

void InverseKinematics::select(const Vector6d& full, RowVec& out) const {
  for (int i = 0; i < rows_.count; ++i) out(i) = full(rows_.index[static_cast<std::size_t>(i)]);
}

void InverseKinematics::residual(const Pose& X, const Pose& at, RowVec& e) const {
  Vector6d full;
  full.head<3>() = X.p - at.p;
  const Eigen::AngleAxisd aa(X.R * at.R.transpose());  // log(R_ref Rᵀ), base coordinates
  full.tail<3>() = aa.angle() * aa.axis();
  select(full, e);
}

InverseKinematics::Result InverseKinematics::solve(const Pose& X, JVec& q) {
  Result res;
  const int m = rows_.count;
  Pose at;
  for (;;) {
    // The pose and J at q; the residual there.
    jacobian(arm_, q, tool_, J_, &at);
    residual(X, at, e_);
    res.residual = e_.cwiseAbs().maxCoeff();
    if (!std::isfinite(res.residual)) return res;
    for (int i = 0; i < m; ++i) A_.row(i) = J_.row(rows_.index[static_cast<std::size_t>(i)]);
    if (res.residual <= cfg_.tolerance) {
      res.converged = true;
      lu_.compute(A_);  // kept for derivatives()
      return res;
    }
    if (res.iterations >= cfg_.max_iterations) return res;
    ++res.iterations;
    // The step: undamped Newton unless μ = |det A|^(1/m) is below σ_s (the manipulability rule).
    lu_.compute(A_);
    const double mu = std::pow(std::abs(lu_.determinant()), 1.0 / m);
    JVec dq(n_);
    if (mu >= cfg_.sigma_min) {
      dq = lu_.solve(e_);
    } else {
      const double r = 1.0 - mu / cfg_.sigma_min, lambda2 = cfg_.damping * r * r;
      G_.noalias() = A_ * A_.transpose();
      G_.diagonal().array() += lambda2;
      y_ = G_.ldlt().solve(e_);
      dq.noalias() = A_.transpose() * y_;
    }
    const double big = dq.cwiseAbs().maxCoeff();
    if (big > kMaxStep) dq *= kMaxStep / big;
    q += dq;
  }
}

void InverseKinematics::derivatives(const JVec& q, const TaskPoint& x, JVec& qd, JVec& qdd) {
  // A q' = ẋ_rows, then A q'' = ẍ_rows − (J'q')_rows, with the LU of the converged solve's A.
  select(x.velocity, y_);
  qd = lu_.solve(y_);
  const Vector6d bias = jacobian_dot_qdot(arm_, q, qd, tool_);
  select(x.acceleration - bias, y_);
  qdd = lu_.solve(y_);
}

double InverseKinematics::sigma_min_rows() const {
  const Eigen::JacobiSVD<RowMat> svd(A_);
  return svd.singularValues()(svd.singularValues().size() - 1);
}

double InverseKinematics::sigma_min_rows_if_below(double threshold) const {
  // σ_min = |det A| / ∏_{i<m} σ_i ≥ |det A| / σ_max^(m−1) ≥ |det A| / ‖A‖_F^(m−1).
  const double bound = std::abs(lu_.determinant()) / std::pow(A_.norm(), rows_.count - 1);
  return bound >= threshold ? bound : sigma_min_rows();
}

TaskReference::TaskReference(TaskTrajectory traj, InverseKinematics ik, const JVec& q_start)
    : traj_(std::move(traj)), ik_(std::move(ik)) {
  reset(q_start);
}

void TaskReference::reset(const JVec& q_start) {
  q_ = q_start;
  qd_ = qdd_ = JVec::Zero(q_start.size());
  t_last_ = 0;
  started_ = false;
}

void TaskReference::copy_state_from(const TaskReference& o) {
  point_ = o.point_;
  q_ = o.q_;
  qd_ = o.qd_;
  qdd_ = o.qdd_;
  t_last_ = o.t_last_;
  started_ = o.started_;
}

InverseKinematics::Result TaskReference::solve(double t) {
  traj_.at(t, point_);
  if (started_) {  // the last solution carried to t: a start within O(Δt³) of the new one
    const double dt = t - t_last_;
    q_ += dt * qd_ + (0.5 * dt * dt) * qdd_;
  }
  const InverseKinematics::Result res = ik_.solve(point_.pose, q_);
  if (res.converged) {
    ik_.derivatives(q_, point_, qd_, qdd_);
  } else {
    qd_.setZero();
    qdd_.setZero();
  }
  t_last_ = t;
  started_ = true;
  return res;
}

}  // namespace racsim::model
