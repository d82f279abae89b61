#pragma once
// Diagonal similarity scaling by powers of two (Parlett and Reinsch 1969), as LAPACK's
// xGEBAL without permutations: A becomes D⁻¹ A D with every row and column of one order of
// norm, exactly (powers of two round nothing). A loop's states mix radians, torques of 1e4
// N·m and estimates: unbalanced, the eigenvalues of its maps lose most of their digits.

#include <cmath>

#include <Eigen/Dense>

namespace racsim::control {

/// Balances A in place; returns D's diagonal (an eigenvector v of the result is D v of A's).
inline Eigen::VectorXd balance(Eigen::MatrixXd& A) {
  const Eigen::Index n = A.rows();
  Eigen::VectorXd d = Eigen::VectorXd::Ones(n);
  for (bool done = false; !done;) {
    done = true;
    for (Eigen::Index i = 0; i < n; ++i) {
      double c = 0, r = 0;
      for (Eigen::Index j = 0; j < n; ++j)
        if (j != i) c += std::abs(A(j, i)), r += std::abs(A(i, j));
      if (c == 0 || r == 0) continue;
      const double s = c + r;
      double f = 1;
      for (const double g = r / 2; c < g; c *= 4) f *= 2;
      for (const double g = r * 2; c > g; c /= 4) f /= 2;
      if ((c + r) / f < 0.95 * s) {
        done = false;
        A.row(i) /= f;
        A.col(i) *= f;
        d(i) *= f;
      }
    }
  }
  return d;
}

}  // namespace racsim::control
