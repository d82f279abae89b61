#pragma once
// Measures of stability from the loop's Jacobians (linearize.h):
//
// - the Lyapunov spectrum of the product J_K ⋯ J_1 by Benettin's QR iteration
//   (Q_{i+1} R_i = Φ_i Q_i; λ_j = Σ ln|R_i(j, j)| / T), in 1/s;
// - eigenvalues of a map (a hyperperiod's, a period's) after balancing, with
//   their eigenvectors;
// - where a direction lives: the share of |v|² in each block and joint of the
//   state vector (sim::StateEntry), and in the parameter estimates.
//
// Neutral directions: an adaptation has estimate directions the trajectory does
// not excite, whose exponents sit at 0 (a σ leak makes them −P2). A direction is
// neutral when its exponent is within ±tol of 0 and at least `share` of it lies in
// the estimates; neutral directions are reported apart and neither make nor mask
// a margin.

#include <complex>
#include <string>
#include <vector>

#include <Eigen/Dense>

#include "racsim/sim/loop.h"

namespace racsim::analysis {

/// Where a direction v of the state space lives (shares of |v|², summing to 1).
struct Where {
  double estimate = 0;                                 ///< in parameter estimates
  std::vector<std::pair<std::string, double>> owners;  ///< per block ("plant", "feedforward", "held/feedback"), largest first
  std::vector<double> joints;                          ///< per joint, of the per-joint arrays' share
  std::vector<std::pair<std::string, double>> states;  ///< the largest single states ("plant/qd[2]"), up to 5
  std::string summary() const;                         ///< "plant 62 % (joint 2), held/feedback 30 %"
};
Where where(const Eigen::VectorXd& v2, const std::vector<sim::StateEntry>& layout, int dof);
/// The same for a complex vector (|v_i|²).
Where where(const Eigen::VectorXcd& v, const std::vector<sim::StateEntry>& layout, int dof);

/// Benettin's QR iteration over maps pushed in time order, for the k largest exponents of
/// n (Q is n x k: the k leading directions). Q starts as a fixed pseudo-random orthonormal
/// basis (not the identity: a coordinate the maps annihilate, an overwritten held output,
/// would hold a column at −inf for good and lose the exponent it should have found).
class Benettin {
 public:
  explicit Benettin(int n, int k = -1);
  /// One more map Φ (x ← Φ x) after those before; `seconds` of time it spans.
  void push(const Eigen::MatrixXd& Phi, double seconds);
  /// The same given Φ Q (n x k, Q = directions()) in place of Φ: the large loops' way (Φ Q by
  /// directional differences, Linearization::directional).
  void push_product(const Eigen::MatrixXd& PhiQ, double seconds);
  /// λ_j in 1/s (−inf for a direction the maps annihilate), in the order of the iteration
  /// (largest first, up to the finite window's accuracy).
  Eigen::VectorXd exponents() const;
  /// The orthonormal directions now (column j: the Gram–Schmidt vector of λ_j).
  const Eigen::MatrixXd& directions() const { return Q_; }
  double seconds() const { return T_; }
  /// Marks now as the middle of the window: second_half() gives the exponents since.
  void mark() { mark_sums_ = sums_, mark_T_ = T_; }
  /// λ_j over the time since mark() (its start-up alignment gone): with exponents(), a
  /// measure of their convergence.
  Eigen::VectorXd second_half() const;

 private:
  Eigen::MatrixXd Q_, work_;  // work_: Φ Q
  Eigen::VectorXd sums_, mark_sums_;
  Eigen::HouseholderQR<Eigen::MatrixXd> qr_;
  double T_ = 0, mark_T_ = 0;
};

/// Eigenvalues and eigenvectors of A after balancing (the state mixes rad, N*m and
/// estimates), sorted by modulus, largest first.
struct EigenSystem {
  Eigen::VectorXcd values;
  Eigen::MatrixXcd vectors;
};
EigenSystem eigen_sorted(const Eigen::MatrixXd& A);

}  // namespace racsim::analysis
