#pragma once
// Blocks of the laws that act in the tool's frame (docs/contact.md): hybrid position/force control
// in the manner of Raibert and Craig, and impedance control, in the Jacobian-transpose form. They
// read the sample's task-space signals (task_signals.h: the reference, the measured tool frame, J,
// the force/torque sensor's wrench) and output joint torques u = Jᵀ F for a wrench F at the tool
// (base coordinates). Gains are diagonal in the task frame (task_space.h).
//
//   task_motion  F = S (Kp e_x + Kd e_v)                          motion directions
//   force        F = (I − S)(F_d + Kf e_F + Ki ∫ e_F dt − Kd v)   force directions
//   impedance    F = K e_x + D e_v + F_d                          every direction
//   admittance   M Δx'' + D Δx' + K Δx = e_F moves the joint reference by Δq = J⁺ Δx; the
//                block's own joint position loop u = K1 (y + Δq' + Λ Δq) tracks it
//
// with e_x the pose error (reference − measured: m, rad), e_v = twist_ref − twist (m/s, rad/s),
// v the measured twist (the force directions' active damping), and e_F = F_d − F_a, F_a = −w the wrench the tool applies to the environment (w: the
// environment's on the tool, as the sensor delivers it). F_d is the wrench to apply, in the task
// frame. ∫ is the trapezoid rule at the task's period, started at 0, on the force directions only.
// Gravity is not in these blocks: a feedforward block compensates it (feedforward.compensate:
// [gravity]), adaptively or not.

#include <algorithm>
#include <string>
#include <utility>
#include <vector>

#include "racsim/control/blocks.h"
#include "racsim/control/task_signals.h"
#include "racsim/control/task_space.h"

namespace racsim::control {

/// Shared by the task-space blocks: the task frame, the selection, u = Jᵀ R̄ F_task.
class TaskFrameBlock : public Block {
 public:
  TaskFrameBlock(std::string name, const Eigen::Matrix3d& R_t, const Vec6& motion);
  /// The selection diagonal s (1: motion, 0: force) in the task frame, before any phase.
  const Vec6& motion() const { return s_; }
  /// The selection from time t_i on (in time order): s_i.
  void set_phases(std::vector<std::pair<double, Vec6>> phases) { phases_ = std::move(phases); }

 protected:
  /// The selection at the sample instant t.
  const Vec6& motion_at(double t) const { return selection_at(phases_, s_, t); }
  /// The task signals of s, which this block needs (std::logic_error when the run gave none).
  const TaskSignals& task_of(const Signals& s, bool wrench) const;
  /// u = Jᵀ R̄ F for the task-frame wrench F (into out_, n joints).
  const JVec& torque(const TaskSignals& ts, const Vec6& F_task);
  /// The pose and twist errors in the task frame.
  void errors(const TaskSignals& ts, Vec6& ex, Vec6& ev) const;

  Mat6 Rb_;     // blkdiag(R_t, R_t)
  Vec6 s_;      // selection diagonal
  std::vector<std::pair<double, Vec6>> phases_;
  Vec6 F_;      // the last task-frame wrench command (logged)
  JVec out_;
};

/// F = S (Kp e_x + Kd e_v): the motion directions' PD.
class TaskMotionBlock final : public TaskFrameBlock {
 public:
  TaskMotionBlock(const Eigen::Matrix3d& R_t, const Vec6& motion, const Vec6& Kp, const Vec6& Kd);
  const JVec& update(const Signals& s) override;
  void reset() override { F_.setZero(); }
  void channels(ChannelList& out) const override;

 private:
  Vec6 Kp_, Kd_;
};

/// The environment's stiffness along one force direction i of the task frame, by recursive least
/// squares with forgetting ρ on the applied force against the tool's position along that axis,
/// F_a = θ0 + K (x − x_c) (x_c the position at the first sample in contact, |F_a| ≥ F_min; only
/// such samples update): K̂ = θ1, clamped to [K_ref/100, 100 K_ref]. No output of its own: a
/// ForceBlock reads K̂ and scales its Kf and Ki by K_ref / K̂, so the loop gain Ki K_e stays the
/// one designed for K_ref (the adaptive hybrid law's third block; docs/force_control.md).
class StiffnessEstimateBlock final : public Block {
 public:
  StiffnessEstimateBlock(const Eigen::Matrix3d& R_t, int direction, double K_ref, double K0, double forgetting,
                         double F_min);
  const JVec& update(const Signals& s) override;
  void reset() override;
  bool has_output() const override { return false; }
  void channels(ChannelList& out) const override;
  void visit_state(StateVisitor& v) override;
  /// K̂ (N/m), clamped; and K_ref.
  double estimate() const;
  double reference() const { return K_ref_; }

 private:
  Eigen::Matrix3d R_;
  int i_;
  double K_ref_, K0_, rho_, F_min_;
  Eigen::Vector2d theta_;
  Eigen::Matrix2d P_;
  double x_c_ = 0, in_contact_ = 0, K_log_ = 0;  // x_c, whether set (1/0), K̂ as logged
  JVec zero_;
};

/// F = (I − S)(F_d + Kf e_F + Ki ∫ e_F − Kd v): the force directions' PI with the wrench's
/// feedforward and active damping.
/// |∫ e_F| is clamped to windup per direction (N·s, N·m·s; ∞: none). With a stiffness estimate,
/// Kf and Ki are scaled by K_ref / K̂ at each sample.
class ForceBlock final : public TaskFrameBlock {
 public:
  ForceBlock(const Eigen::Matrix3d& R_t, const Vec6& motion, const Vec6& F_d, const Vec6& Kf, const Vec6& Ki,
             const Vec6& Kd, const Vec6& windup, double T);
  const JVec& update(const Signals& s) override;
  void reset() override;
  void channels(ChannelList& out) const override;
  void visit_state(StateVisitor& v) override;
  /// Scale Kf and Ki by this estimator's K_ref / K̂ (it runs first, on the same or another task).
  void set_stiffness_estimate(const StiffnessEstimateBlock* k) { stiffness_ = k; }

 private:
  const StiffnessEstimateBlock* stiffness_ = nullptr;
  Vec6 Fd_, Kf_, Ki_, Kd_, windup_;
  double half_T_;
  Vec6 I_, e_prev_, e_;  // ∫ e_F, the last sample's e_F (trapezoid), this sample's (logged)
};

/// F = K e_x + D e_v + F_d in every direction: a spring and damper between the reference and the
/// tool, with the arm's own inertia (no force feedback).
class ImpedanceBlock final : public TaskFrameBlock {
 public:
  ImpedanceBlock(const Eigen::Matrix3d& R_t, const Vec6& K, const Vec6& D, const Vec6& F_d);
  const JVec& update(const Signals& s) override;
  void reset() override { F_.setZero(); }
  void channels(ChannelList& out) const override;

 private:
  Vec6 K_, D_, Fd_;
};

/// Admittance control: an outer loop that moves the joint position loop's reference. Per direction
/// of the task frame, the offset Δx of the reference obeys M Δx'' + D Δx' + K Δx = e_F (Tustin at
/// the task's period, started at rest; M = 0: first order), e_F = F_d − F_a; the joints' offset is
/// Δq = J⁺ R̄ Δx, Δq' = J⁺ R̄ Δx' (J⁺ = Jᵀ (J Jᵀ + λ² I)⁻¹, damped least squares, λ = 1e-4, J at the
/// measured q), and the position loop is the PD u = K1 ∘ (y + Δq' + Λ Δq): K1 y with the reference
/// r + Δq.
class AdmittanceBlock final : public TaskFrameBlock {
 public:
  AdmittanceBlock(const Eigen::Matrix3d& R_t, const Vec6& M, const Vec6& D, const Vec6& K, const Vec6& F_d,
                  const JVec& K1, const JVec& lambda, double T);
  const JVec& update(const Signals& s) override;
  void reset() override;
  void channels(ChannelList& out) const override;
  void visit_state(StateVisitor& v) override;

 private:
  Vec6 Fd_;
  JVec K1_, lambda_;
  TustinBiquad<Vec6> x_, v_;  // Δx and Δx' from e_F
  Vec6 dx_, e_;                // the last offset, task frame (logged), and force error
};

}  // namespace racsim::control
