#pragma once
// Task-space geometry of the laws that act in the tool's frame (force_blocks.h, docs/contact.md):
// the task frame, the selection matrices of its motion and force directions, and pose errors.
//
// Conventions (model/kinematics.h): twists (v; ω) and wrenches (f; n) are stacked linear part first,
// in base coordinates at the tool frame's origin. The task frame is a fixed set of axes R_t (base
// coordinates); its six directions are x, y, z (translations) and rx, ry, rz (rotations) along
// its axes. A gain "per direction" is a diagonal matrix in the task frame, K = R̄ diag(k) R̄ᵀ with
// R̄ = blkdiag(R_t, R_t), in base coordinates.
//
// Selection (Raibert and Craig 1981): S = R̄ diag(s) R̄ᵀ with s_i = 1 for a motion direction and 0
// for a force direction; the force directions' selection is I − S. Both are orthogonal projections
// (S² = S = Sᵀ) that sum to I and annihilate each other.

#include <algorithm>
#include <utility>
#include <vector>

#include <Eigen/Dense>

#include "racsim/model/kinematics.h"

namespace racsim::control {

using Vec6 = model::Vector6d;
using Mat6 = Eigen::Matrix<double, 6, 6>;

/// R̄ = blkdiag(R, R): a twist or wrench from the axes R to the base's.
Mat6 twist_rotation(const Eigen::Matrix3d& R);
/// R̄ diag(k) R̄ᵀ: the diagonal k of the task frame R_t in base coordinates.
Mat6 task_gain(const Eigen::Matrix3d& R_t, const Vec6& k);
/// The motion selection S of the task frame R_t, s_i ∈ {0, 1} (1: motion direction).
inline Mat6 selection(const Eigen::Matrix3d& R_t, const Vec6& s) { return task_gain(R_t, s); }
/// True when P is an orthogonal projection: ‖P² − P‖ and ‖P − Pᵀ‖ (max norm) within tol.
bool is_orthogonal_projection(const Mat6& P, double tol = 1e-12);

/// Damped least squares on J (6 x n, any n): J⁺ w = Jᵀ (J Jᵀ + λ² I)⁻¹ w with λ = 1e-4, defined at
/// singularities and for n < 6. Factor once per J, then apply to several w.
class DampedPseudoInverse {
 public:
  explicit DampedPseudoInverse(const model::Jacobian& J);
  /// J⁺ w (n entries).
  JVec apply(const Vec6& w) const { return J_.transpose() * ldlt_.solve(w); }

 private:
  const model::Jacobian& J_;
  Eigen::LDLT<Mat6> ldlt_;
};

/// The selection of time t among phases (t_i, selection_i) in time order, `first` before them: the
/// last phase begun by t (a sample at t_i is in phase i, to the round-off of t = n h).
template <class S>
const S& selection_at(const std::vector<std::pair<double, S>>& phases, const S& first, double t) {
  const S* s = &first;
  for (const auto& [ti, si] : phases)
    if (t >= ti - 1e-9 * std::max(1.0, ti)) s = &si;
  return *s;
}

/// The joint-space projection onto the motion directions, P = J⁺ S J (n x n), J⁺ = Jᵀ (J Jᵀ + λ² I)⁻¹
/// with λ = 1e-4 (damped least squares: defined for any n and at singularities). For an invertible
/// square J, P = J⁻¹ S J: a projection (P² = P) with J P = S J. With fewer than six joints, P e is
/// the joint vector whose tool motion is closest to S J e (least squares): a projection only when
/// S maps J's range into itself.
JMat motion_projection(const model::Jacobian& J, const Mat6& S);

/// The orientation error of R against R_r: the rotation vector θ k̂ of R_r Rᵀ (base coordinates,
/// 0 ≤ θ ≤ π), the rotation that takes R to R_r. Small errors: ≈ ½ Σ_i r_i × r_ri (the columns).
Eigen::Vector3d orientation_error(const Eigen::Matrix3d& R_r, const Eigen::Matrix3d& R);
/// (p_r − p; orientation_error(R_r, R)): m and rad.
Vec6 pose_error(const model::Pose& ref, const model::Pose& x);

}  // namespace racsim::control
