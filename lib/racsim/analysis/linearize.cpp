#include "racsim/analysis/linearize.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>
#include <stdexcept>

namespace racsim::analysis {

Linearization::Linearization(const sim::Scenario& s) : nominal_(sim::make_loop(s)), h_(s.integrator.step) {
  probe_ = nominal_->twin();
  const auto periods = nominal_->task_periods();
  if (periods.empty()) throw std::invalid_argument("analysis: the controller has no task");
  base_ = periods[0];
  hyper_ = periods[0];
  for (long p : periods) {
    base_ = std::gcd(base_, p);
    hyper_ = std::lcm(hyper_, p);
  }
  n_end_ = sim::ticks(s.duration, h_);
  const int n = nominal_->size();
  x_.resize(n), xp_.resize(n), yp_.resize(n), ym_.resize(n), y0_.resize(n);
}

bool Linearization::skip(long ticks) {
  const long count = std::min(ticks, n_end_ - n_);
  const bool ok = nominal_->advance(n_, count, true);
  n_ += count;
  steps_ += count;
  return ok;
}

Eigen::VectorXd Linearization::state() {
  nominal_->get(x_.data());
  return x_;
}

Eigen::VectorXd Linearization::propagate(const Eigen::VectorXd& dx, int periods) {
  nominal_->get(x_.data());
  probe_->assign(*nominal_);
  xp_ = x_ + dx;
  probe_->set(xp_.data());
  probe_->advance(n_, base_ * periods, false);
  steps_ += base_ * periods;
  probe_->get(yp_.data());
  return yp_;
}

void Linearization::quotient(double eps, Eigen::Ref<Eigen::VectorXd> out) {
  if (forward) {
    out = (yp_ - y0_) / eps;
    return;
  }
  out = (yp_ - ym_) / (2 * eps);
  // The one-sided quotients differ by O(eps) where F is smooth; by jump / eps across a jump.
  fwd_ = (yp_ - y0_) / eps;
  bwd_ = (y0_ - ym_) / eps;
  // Round-off in a quotient is about u |F| / eps: a column that barely moves F differs by that.
  const double big = std::max(fwd_.norm(), bwd_.norm());
  const double noise = 1e3 * std::numeric_limits<double>::epsilon() * y0_.norm() / eps;
  if ((fwd_ - bwd_).norm() > 0.1 * big + noise) {
    out = fwd_.norm() < bwd_.norm() ? fwd_ : bwd_;
    ++kinks_;
  }
}

void Linearization::directional(const Eigen::MatrixXd& V, long ticks, Eigen::MatrixXd& out) {
  nominal_->get(x_.data());
  out.resize(V.rows(), V.cols());
  auto probe = [&](const Eigen::VectorXd& x, Eigen::VectorXd& y) {
    probe_->assign(*nominal_);
    xp_ = x;
    probe_->set(xp_.data());
    probe_->advance(n_, ticks, false);
    probe_->get(y.data());
  };
  const double d = forward ? 1e-6 : relative_step;
  probe(x_, y0_);
  for (Eigen::Index j = 0; j < V.cols(); ++j) {
    probe(x_ + d * V.col(j), yp_);
    if (!forward) probe(x_ - d * V.col(j), ym_);
    quotient(d, out.col(j));
  }
  steps_ += ((forward ? 1 : 2) * V.cols() + 1) * ticks;
}

Eigen::VectorXd Linearization::rms_scales(long n_from, long n_to) const {
  auto run = nominal_->twin();
  const int n = size();
  Eigen::VectorXd x(n), sum2 = Eigen::VectorXd::Zero(n);
  long count = 0;
  bool alive = run->advance(0, n_from, true);
  for (long t = n_from; alive && t < n_to; t += base_) {
    run->get(x.data());
    sum2 += x.cwiseAbs2();
    ++count;
    alive = run->advance(t, base_, true);
  }
  Eigen::VectorXd rms = count > 0 ? Eigen::VectorXd((sum2 / static_cast<double>(count)).cwiseSqrt()) : Eigen::VectorXd::Ones(n);
  for (const auto& e : layout()) {
    const double big = rms.segment(e.offset, e.size).maxCoeff();
    for (int i = 0; i < e.size; ++i) rms(e.offset + i) = std::max({rms(e.offset + i), 1e-3 * big, 1e-12});
  }
  return rms;
}

Eigen::VectorXd Linearization::scales(const Eigen::VectorXd& x) const {
  Eigen::VectorXd s(x.size());
  for (const auto& e : layout()) {
    const double big = x.segment(e.offset, e.size).cwiseAbs().maxCoeff();
    for (int i = 0; i < e.size; ++i) s(e.offset + i) = std::max({std::abs(x(e.offset + i)), 1e-2 * big, 1e-3});
  }
  return s;
}

bool Linearization::step(Eigen::MatrixXd& J) {
  const int n = size();
  J.resize(n, n);
  nominal_->get(x_.data());
  const Eigen::VectorXd sigma = scales(x_);
  auto probe = [&](int j, double eps, Eigen::VectorXd& y) {
    probe_->assign(*nominal_);
    xp_ = x_;
    if (j >= 0) xp_(j) += eps;
    probe_->set(xp_.data());
    probe_->advance(n_, base_, false);
    probe_->get(y.data());
  };
  probe(-1, 0, y0_);  // F(x) through the same set() as the columns
  for (int j = 0; j < n; ++j) {
    const double eps = (forward ? 1e-6 : relative_step) * sigma(j);
    probe(j, eps, yp_);
    if (!forward) probe(j, -eps, ym_);
    quotient(eps, J.col(j));
  }
  steps_ += ((forward ? 1L : 2L) * n + 1) * base_;
  return skip(base_);
}

}  // namespace racsim::analysis
