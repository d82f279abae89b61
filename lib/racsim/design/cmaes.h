#pragma once
// CMA-ES (covariance matrix adaptation evolution strategy, Hansen's (μ/μ_w, λ)
// form with rank-one and rank-μ updates and cumulative step-size adaptation;
// constants of N. Hansen, "The CMA Evolution Strategy: A Tutorial", 2016,
// table 1) on the unit cube [0, 1]^d, in ask/tell form: ask() gives the λ
// points of a generation, which can be evaluated in parallel, tell() takes
// their ranking (best first) and updates the distribution.
//
// Only the ranking is used: a penalty for infeasible points needs no constant,
// and the search is invariant to monotone transformations of the index.
//
// Bounds: a sample outside the cube is drawn again (up to 100 times), then
// clipped; the update uses the point evaluated.
//
// Reproducible: the samples come from racsim's noise stream (sim/noise.h,
// exact arithmetic only), seeded once; the same rankings give the same points.

#include <cstdint>
#include <vector>

#include <Eigen/Dense>

#include "racsim/sim/noise.h"

namespace racsim::design {

class Cmaes {
 public:
  /// d = mean.size() dimensions; sigma0 in units of the cube; lambda <= 0: 4 + ⌊3 ln d⌋.
  Cmaes(const Eigen::VectorXd& mean, double sigma0, int lambda, std::uint64_t seed);

  int lambda() const { return lambda_; }
  int generation() const { return generation_; }
  /// The λ points of the next generation, each in [0, 1]^d.
  const std::vector<Eigen::VectorXd>& ask();
  /// Their ranking: indices into ask()'s points, best first (all λ of them).
  void tell(const std::vector<int>& ranking);

  const Eigen::VectorXd& mean() const { return mean_; }
  double sigma() const { return sigma_; }
  /// σ times the largest standard deviation of the search distribution (units of the cube).
  double max_std() const;

 private:
  void update_eigen();

  int d_, lambda_, mu_;
  Eigen::VectorXd weights_;
  double mu_eff_, c_sigma_, d_sigma_, c_c_, c_1_, c_mu_, chi_n_;
  Eigen::VectorXd mean_, p_sigma_, p_c_;
  Eigen::MatrixXd C_, B_;
  Eigen::VectorXd D_;  // sqrt of C's eigenvalues
  double sigma_;
  int generation_ = 0;
  sim::NoiseStream rng_;
  std::vector<Eigen::VectorXd> points_;
};

}  // namespace racsim::design
