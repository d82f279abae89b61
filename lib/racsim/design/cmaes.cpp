#include "racsim/design/cmaes.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace racsim::design {

Cmaes::Cmaes(const Eigen::VectorXd& mean, double sigma0, int lambda, std::uint64_t seed)
    : d_(static_cast<int>(mean.size())), mean_(mean), sigma_(sigma0), rng_(seed) {
  if (d_ < 1) throw std::invalid_argument("Cmaes: no dimension");
  const double d = d_;
  lambda_ = lambda > 0 ? lambda : 4 + static_cast<int>(std::floor(3 * std::log(d)));
  if (lambda_ < 2) lambda_ = 2;
  mu_ = lambda_ / 2;
  weights_.resize(mu_);
  for (int i = 0; i < mu_; ++i) weights_(i) = std::log(mu_ + 0.5) - std::log(i + 1.0);
  weights_ /= weights_.sum();
  mu_eff_ = 1 / weights_.squaredNorm();
  c_sigma_ = (mu_eff_ + 2) / (d + mu_eff_ + 5);
  d_sigma_ = 1 + 2 * std::max(0.0, std::sqrt((mu_eff_ - 1) / (d + 1)) - 1) + c_sigma_;
  c_c_ = (4 + mu_eff_ / d) / (d + 4 + 2 * mu_eff_ / d);
  c_1_ = 2 / ((d + 1.3) * (d + 1.3) + mu_eff_);
  c_mu_ = std::min(1 - c_1_, 2 * (mu_eff_ - 2 + 1 / mu_eff_) / ((d + 2) * (d + 2) + mu_eff_));
  chi_n_ = std::sqrt(d) * (1 - 1 / (4 * d) + 1 / (21 * d * d));
  p_sigma_ = p_c_ = Eigen::VectorXd::Zero(d_);
  C_ = B_ = Eigen::MatrixXd::Identity(d_, d_);
  D_ = Eigen::VectorXd::Ones(d_);
}

const std::vector<Eigen::VectorXd>& Cmaes::ask() {
  points_.assign(static_cast<std::size_t>(lambda_), Eigen::VectorXd());
  for (auto& x : points_) {
    Eigen::VectorXd z(d_);
    for (int attempt = 0;; ++attempt) {
      for (int i = 0; i < d_; ++i) z(i) = rng_.gaussian(1.0);
      x = mean_ + sigma_ * (B_ * D_.cwiseProduct(z));
      const bool inside = (x.array() >= 0).all() && (x.array() <= 1).all();
      if (inside) break;
      if (attempt == 99) {
        x = x.cwiseMax(0.0).cwiseMin(1.0);
        break;
      }
    }
  }
  return points_;
}

void Cmaes::tell(const std::vector<int>& ranking) {
  if (static_cast<int>(ranking.size()) != lambda_ || points_.empty())
    throw std::invalid_argument("Cmaes::tell: expected the ranking of the asked points");
  const Eigen::VectorXd old = mean_;
  Eigen::MatrixXd Y(d_, mu_);  // the selected steps (x − m_old)/σ
  for (int i = 0; i < mu_; ++i) Y.col(i) = (points_[static_cast<std::size_t>(ranking[static_cast<std::size_t>(i)])] - old) / sigma_;
  const Eigen::VectorXd yw = Y * weights_;
  mean_ = old + sigma_ * yw;
  // C^(-1/2) yw = B D^-1 Bᵀ yw
  const Eigen::VectorXd c_inv_half_yw = B_ * (B_.transpose() * yw).cwiseQuotient(D_);
  p_sigma_ = (1 - c_sigma_) * p_sigma_ + std::sqrt(c_sigma_ * (2 - c_sigma_) * mu_eff_) * c_inv_half_yw;
  ++generation_;
  const double ps_norm = p_sigma_.norm();
  const bool h_sigma =
      ps_norm / std::sqrt(1 - std::pow(1 - c_sigma_, 2.0 * generation_)) < (1.4 + 2 / (d_ + 1.0)) * chi_n_;
  p_c_ = (1 - c_c_) * p_c_ + (h_sigma ? std::sqrt(c_c_ * (2 - c_c_) * mu_eff_) : 0.0) * yw;
  const double delta_h = h_sigma ? 0.0 : c_c_ * (2 - c_c_);
  Eigen::MatrixXd rank_mu = Eigen::MatrixXd::Zero(d_, d_);
  for (int i = 0; i < mu_; ++i) rank_mu += weights_(i) * Y.col(i) * Y.col(i).transpose();
  C_ = (1 - c_1_ - c_mu_) * C_ + c_1_ * (p_c_ * p_c_.transpose() + delta_h * C_) + c_mu_ * rank_mu;
  sigma_ *= std::exp(c_sigma_ / d_sigma_ * (ps_norm / chi_n_ - 1));
  sigma_ = std::min(sigma_, 1.0);  // the cube is the whole domain: larger steps only resample
  update_eigen();
}

void Cmaes::update_eigen() {
  const Eigen::MatrixXd sym = 0.5 * (C_ + C_.transpose());
  Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> es(sym);
  B_ = es.eigenvectors();
  D_ = es.eigenvalues().cwiseMax(1e-20).cwiseSqrt();
  C_ = sym;
}

double Cmaes::max_std() const { return sigma_ * D_.maxCoeff(); }

}  // namespace racsim::design
