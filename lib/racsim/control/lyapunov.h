#pragma once
// The Lyapunov equation Aᵀ P + P A = −Q (2.3.2), (2.3.19), solved for P as the
// linear system (I ⊗ Aᵀ + Aᵀ ⊗ I) vec(P) = −vec(Q). For a Hurwitz A and Q > 0,
// P is symmetric positive definite.

#include <Eigen/Dense>

namespace racsim::control {

Eigen::MatrixXd solve_lyapunov(const Eigen::MatrixXd& A, const Eigen::MatrixXd& Q);

}  // namespace racsim::control
