#include "racsim/control/task_space.h"

#include <cmath>

namespace racsim::control {

Mat6 twist_rotation(const Eigen::Matrix3d& R) {
  Mat6 Rb = Mat6::Zero();
  Rb.topLeftCorner<3, 3>() = R;
  Rb.bottomRightCorner<3, 3>() = R;
  return Rb;
}

Mat6 task_gain(const Eigen::Matrix3d& R_t, const Vec6& k) {
  // Block by block: R diag(k_lin) Rᵀ and R diag(k_ang) Rᵀ (the off-diagonal blocks are zero).
  Mat6 K = Mat6::Zero();
  K.topLeftCorner<3, 3>() = R_t * k.head<3>().asDiagonal() * R_t.transpose();
  K.bottomRightCorner<3, 3>() = R_t * k.tail<3>().asDiagonal() * R_t.transpose();
  return K;
}

bool is_orthogonal_projection(const Mat6& P, double tol) {
  return (P * P - P).cwiseAbs().maxCoeff() <= tol && (P - P.transpose()).cwiseAbs().maxCoeff() <= tol;
}

DampedPseudoInverse::DampedPseudoInverse(const model::Jacobian& J) : J_(J) {
  Mat6 A = J * J.transpose();
  A.diagonal().array() += 1e-8;
  ldlt_.compute(A);
}

JMat motion_projection(const model::Jacobian& J, const Mat6& S) {
  // P = Jᵀ (J Jᵀ + λ² I)⁻¹ S J, column by column of S J.
  const DampedPseudoInverse pinv(J);
  const Eigen::Matrix<double, 6, Eigen::Dynamic, 0, 6, kMaxJoints> SJ = S * J;
  JMat P(J.cols(), J.cols());
  for (Eigen::Index j = 0; j < J.cols(); ++j) P.col(j) = pinv.apply(SJ.col(j));
  return P;
}

Eigen::Vector3d orientation_error(const Eigen::Matrix3d& R_r, const Eigen::Matrix3d& R) {
  // The rotation vector of E = R_r Rᵀ. Away from θ = π from its skew part: sin θ k̂ = vee(E − Eᵀ)/2,
  // cos θ = (tr E − 1)/2, θ = atan2 (accurate at small angles, where acos is not). Near π the
  // skew part vanishes: the axis from E + I = 2 k̂ k̂ᵀ (1 − cos θ) + ... (its largest column).
  const Eigen::Matrix3d E = R_r * R.transpose();
  const Eigen::Vector3d s(E(2, 1) - E(1, 2), E(0, 2) - E(2, 0), E(1, 0) - E(0, 1));  // 2 sin θ k̂
  const double c = std::max(-1.0, std::min(1.0, (E.trace() - 1.0) / 2.0));
  const double sn = s.norm() / 2;
  const double theta = std::atan2(sn, c);
  if (sn > 1e-6 || c > 0) return sn > 0 ? Eigen::Vector3d(s * (theta / (2 * sn))) : Eigen::Vector3d(s / 2);
  // θ near π: the symmetric part of (E + I)/2 is ((1 + c)/2) I + ((1 − c)/2) k̂ k̂ᵀ → k̂ k̂ᵀ; k̂ from
  // its column of the largest diagonal entry.
  const Eigen::Matrix3d B = ((E + E.transpose()) / 2 + Eigen::Matrix3d::Identity()) / 2;  // the skew part left out
  int i = 0;
  B.diagonal().maxCoeff(&i);
  Eigen::Vector3d k = B.col(i) / std::sqrt(std::max(B(i, i), 1e-300));
  k.normalize();
  if (k.dot(s) < 0) k = -k;  // the sense the skew part still carries
  return theta * k;
}

Vec6 pose_error(const model::Pose& ref, const model::Pose& x) {
  Vec6 e;
  e.head<3>() = ref.p - x.p;
  e.tail<3>() = orientation_error(ref.R, x.R);
  return e;
}

}  // namespace racsim::control
