#include "racsim/control/force_blocks.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace racsim::control {

namespace {
// The task frame's six directions, for the logged wrenches' columns.
std::vector<std::string> wrench_columns() {
  return {"fx [N]", "fy [N]", "fz [N]", "nx [N*m]", "ny [N*m]", "nz [N*m]"};
}
}  // namespace

TaskFrameBlock::TaskFrameBlock(std::string name, const Eigen::Matrix3d& R_t, const Vec6& motion)
    : Block(std::move(name)), Rb_(twist_rotation(R_t)), s_(motion), F_(Vec6::Zero()) {}

const TaskSignals& TaskFrameBlock::task_of(const Signals& s, bool wrench) const {
  // The scenario's checks make the run fill what these blocks need; reaching here without is a defect.
  if (!s.task || !s.task->has_ref || !s.task->has_measured || (wrench && !s.task->has_wrench))
    throw std::logic_error("block " + name() + ": the run gave no task-space signals" +
                           (wrench ? " or no force/torque sensor" : ""));
  return *s.task;
}

const JVec& TaskFrameBlock::torque(const TaskSignals& ts, const Vec6& F_task) {
  F_ = F_task;
  const Vec6 F = Rb_ * F_task;
  const auto n = ts.J.cols();
  out_.resize(n);
  out_.noalias() = ts.J.transpose() * F;
  return out_;
}

void TaskFrameBlock::errors(const TaskSignals& ts, Vec6& ex, Vec6& ev) const {
  ex.noalias() = Rb_.transpose() * pose_error(ts.ref.pose, ts.measured.pose);
  ev.noalias() = Rb_.transpose() * (ts.ref.velocity - ts.measured.velocity);
}

// ---- task_motion -------------------------------------------------------------------------

TaskMotionBlock::TaskMotionBlock(const Eigen::Matrix3d& R_t, const Vec6& motion, const Vec6& Kp, const Vec6& Kd)
    : TaskFrameBlock("task_motion", R_t, motion), Kp_(Kp), Kd_(Kd) {}

const JVec& TaskMotionBlock::update(const Signals& s) {
  const TaskSignals& ts = task_of(s, false);
  Vec6 ex, ev;
  errors(ts, ex, ev);
  return torque(ts, motion_at(s.t).cwiseProduct(Kp_.cwiseProduct(ex) + Kd_.cwiseProduct(ev)));
}

void TaskMotionBlock::channels(ChannelList& out) const {
  out.push_back({"controller/task_motion/F", "", "task-frame wrench S (Kp e_x + Kd e_v) of the motion directions", 6,
                 F_.data(), wrench_columns()});
}

// ---- force -------------------------------------------------------------------------------

ForceBlock::ForceBlock(const Eigen::Matrix3d& R_t, const Vec6& motion, const Vec6& F_d, const Vec6& Kf,
                       const Vec6& Ki, const Vec6& Kd, const Vec6& windup, double T)
    : TaskFrameBlock("force", R_t, motion), Fd_(F_d), Kf_(Kf), Ki_(Ki), Kd_(Kd), windup_(windup), half_T_(T / 2) {
  reset();
}

void ForceBlock::reset() {
  I_.setZero();
  e_prev_.setZero();
  e_.setZero();
  F_.setZero();
}

const JVec& ForceBlock::update(const Signals& s) {
  const TaskSignals& ts = task_of(s, true);
  // The wrench the tool applies, in the task frame; the error on the force directions only.
  const Vec6 Fa = -(Rb_.transpose() * ts.wrench);
  const Vec6 v = Rb_.transpose() * ts.measured.velocity;
  const double scale = stiffness_ ? stiffness_->reference() / stiffness_->estimate() : 1.0;
  const Vec6& sel = motion_at(s.t);
  Vec6 F;
  for (int i = 0; i < 6; ++i) {
    const double force_dir = 1.0 - sel(i);
    e_(i) = force_dir * (Fd_(i) - Fa(i));
    // A motion direction's integral and memory are 0 (so it starts from rest when the direction
    // turns to force, and a perturbation of it, which nothing would read, does not linger).
    I_(i) = force_dir * std::clamp(I_(i) + half_T_ * (e_(i) + e_prev_(i)), -windup_(i), windup_(i));
    e_prev_(i) = e_(i);
    F(i) = force_dir * (Fd_(i) + scale * (Kf_(i) * e_(i) + Ki_(i) * I_(i)) - Kd_(i) * v(i));
  }
  return torque(ts, F);
}

void ForceBlock::channels(ChannelList& out) const {
  out.push_back({"controller/force/F", "", "task-frame wrench (I - S)(F_d + Kf e_F + Ki int e_F - Kd v) of the force directions",
                 6, F_.data(), wrench_columns()});
  out.push_back({"controller/force/error", "", "force error e_F = F_d - F_applied, task frame (0 in motion directions)",
                 6, e_.data(), wrench_columns()});
}

void ForceBlock::visit_state(StateVisitor& v) {
  v(name(), "integral", I_.data(), 6, StateKind::other);
  v(name(), "error_prev", e_prev_.data(), 6, StateKind::other);
}

// ---- stiffness_estimate ------------------------------------------------------------------

StiffnessEstimateBlock::StiffnessEstimateBlock(const Eigen::Matrix3d& R_t, int direction, double K_ref, double K0,
                                               double forgetting, double F_min)
    : Block("stiffness_estimate"), R_(R_t), i_(direction), K_ref_(K_ref), K0_(K0), rho_(forgetting), F_min_(F_min) {
  reset();
}

void StiffnessEstimateBlock::reset() {
  // θ = (F at x_c, K), φ = (1, x − x_c): the prior's standard deviations are 100 N for the offset
  // and K0 itself for K (per unit of the residual's noise, 1 N): weak beside a few samples in contact.
  theta_ = Eigen::Vector2d(0, K0_);
  P_ = Eigen::Vector2d(1e4, K0_ * K0_).asDiagonal();
  x_c_ = in_contact_ = 0;
  K_log_ = estimate();
}

double StiffnessEstimateBlock::estimate() const { return std::clamp(theta_(1), K_ref_ / 100, 100 * K_ref_); }

const JVec& StiffnessEstimateBlock::update(const Signals& s) {
  zero_.setZero(s.y.size());
  if (!s.task || !s.task->has_wrench || !s.task->has_measured) return zero_;
  const double Fa = -(R_.col(i_).dot(s.task->wrench.head<3>()));  // the applied force along the axis
  const double x = R_.col(i_).dot(s.task->measured.pose.p);
  if (std::abs(Fa) < F_min_) return zero_;  // not in contact: nothing to learn from
  if (in_contact_ == 0) x_c_ = x, in_contact_ = 1;
  const Eigen::Vector2d phi(1, x - x_c_);
  const Eigen::Vector2d Pphi = P_ * phi;
  const Eigen::Vector2d k = Pphi / (rho_ + phi.dot(Pphi));
  theta_ += k * (Fa - phi.dot(theta_));
  P_ = (P_ - k * Pphi.transpose()) / rho_;
  K_log_ = estimate();
  return zero_;
}

void StiffnessEstimateBlock::channels(ChannelList& out) const {
  out.push_back({"controller/stiffness_estimate/K_hat", "N/m", "estimate of the environment's stiffness (clamped)", 1,
                 &K_log_, {}});
}

void StiffnessEstimateBlock::visit_state(StateVisitor& v) {
  v(name(), "theta", theta_.data(), 2, StateKind::estimate);
  v(name(), "P", P_.data(), 4, StateKind::other);
  v(name(), "x_c", &x_c_, 1, StateKind::other);
  v(name(), "in_contact", &in_contact_, 1, StateKind::other);
}

// ---- impedance ---------------------------------------------------------------------------

ImpedanceBlock::ImpedanceBlock(const Eigen::Matrix3d& R_t, const Vec6& K, const Vec6& D, const Vec6& F_d)
    : TaskFrameBlock("impedance", R_t, Vec6::Ones()), K_(K), D_(D), Fd_(F_d) {}

const JVec& ImpedanceBlock::update(const Signals& s) {
  const TaskSignals& ts = task_of(s, false);
  Vec6 ex, ev;
  errors(ts, ex, ev);
  return torque(ts, K_.cwiseProduct(ex) + D_.cwiseProduct(ev) + Fd_);
}

void ImpedanceBlock::channels(ChannelList& out) const {
  out.push_back({"controller/impedance/F", "", "task-frame wrench K e_x + D e_v + F_d", 6, F_.data(), wrench_columns()});
}

// ---- admittance --------------------------------------------------------------------------

namespace {
// The offset's filters per direction: Δx = H[e_F], Δx' = s H[e_F], H = 1/(M s² + D s + K) as
// (n1 s + n0)/(s² + d1 s + d0) when M > 0, else (n1 s + n0)/(s + d0) with 1/D.
TustinBiquad<Vec6> offset_filter(const Vec6& M, const Vec6& D, const Vec6& K, bool velocity, double T) {
  Vec6 n1, n0, d1, d0;
  for (int i = 0; i < 6; ++i) {
    const double lead = M(i) > 0 ? M(i) : D(i);
    n1(i) = velocity ? 1 / lead : 0;
    n0(i) = velocity ? 0 : 1 / lead;
    d1(i) = M(i) > 0 ? D(i) / M(i) : 0;
    d0(i) = K(i) / lead;
  }
  return TustinBiquad<Vec6>(n1, n0, d1, d0, [&](int i) { return M(i) > 0; }, T);
}
}  // namespace

AdmittanceBlock::AdmittanceBlock(const Eigen::Matrix3d& R_t, const Vec6& M, const Vec6& D, const Vec6& K,
                                 const Vec6& F_d, const JVec& K1, const JVec& lambda, double T)
    : TaskFrameBlock("admittance", R_t, Vec6::Ones()),
      Fd_(F_d),
      K1_(K1),
      lambda_(lambda),
      x_(offset_filter(M, D, K, false, T)),
      v_(offset_filter(M, D, K, true, T)) {
  reset();
}

void AdmittanceBlock::reset() {
  x_.reset();
  v_.reset();
  dx_.setZero();
  e_.setZero();
}

const JVec& AdmittanceBlock::update(const Signals& s) {
  const TaskSignals& ts = task_of(s, true);
  e_ = Fd_ + Rb_.transpose() * ts.wrench;  // F_d − F_a, F_a = −R̄ᵀ w
  dx_ = x_.update(e_);
  const Vec6& dv = v_.update(e_);
  // Δq, Δq' by damped least squares (task_space.h), whatever n.
  const DampedPseudoInverse pinv(ts.J);
  const JVec dq = pinv.apply(Rb_ * dx_), dqd = pinv.apply(Rb_ * Vec6(dv));
  const auto n = ts.J.cols();
  out_.resize(n);
  for (Eigen::Index i = 0; i < n; ++i) out_(i) = K1_(i) * (s.y(i) + dqd(i) + lambda_(i) * dq(i));
  return out_;
}

void AdmittanceBlock::channels(ChannelList& out) const {
  out.push_back({"controller/admittance/dx", "", "offset of the reference, task frame (M dx'' + D dx' + K dx = e_F)", 6,
                 dx_.data(), {"x [m]", "y [m]", "z [m]", "rx [rad]", "ry [rad]", "rz [rad]"}});
  out.push_back({"controller/admittance/error", "", "force error e_F = F_d - F_applied, task frame", 6, e_.data(),
                 wrench_columns()});
}

void AdmittanceBlock::visit_state(StateVisitor& v) {
  x_.visit_state(v, name(), StateKind::other, "dx.");
  v_.visit_state(v, name(), StateKind::other, "dv.");
}

}  // namespace racsim::control
