#include "racsim/analysis/linearize.h"

#include <algorithm>
#include <cmath>
#include <functional>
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

namespace {
// ‖a ∘ w‖: a difference of quotients weighed row by row in scaled units (rows of rad beside rows
// of N*m: a jump in q' must not hide under a torque row's size).
double weighed(const Eigen::VectorXd& a, const Eigen::VectorXd& w) { return a.cwiseProduct(w).norm(); }
}  // namespace

bool Linearization::agree(const Eigen::VectorXd& a, const Eigen::VectorXd& b, const Eigen::VectorXd& w, double eps) const {
  // Round-off in a quotient is about u |F_i| / eps per row.
  const double noise = 1e3 * std::numeric_limits<double>::epsilon() * weighed(y0_.cwiseAbs(), w) / eps;
  return weighed(a - b, w) <= 0.1 * std::max(weighed(a, w), weighed(b, w)) + noise;
}

void Linearization::reference(const std::function<void(double, Eigen::VectorXd&)>& at) {
  at(0, y0_);  // F(x) through the same set() as the columns
  if (!forward) w_ = scales(y0_).cwiseInverse();  // the jump test's row weights, one per map
}

void Linearization::column(const std::function<void(double, Eigen::VectorXd&)>& at, double eps,
                           Eigen::Ref<Eigen::VectorXd> out) {
  at(eps, yp_);
  if (forward) {
    out = (yp_ - y0_) / eps;
    return;
  }
  at(-eps, ym_);
  out = (yp_ - ym_) / (2 * eps);
  // The one-sided quotients differ by O(eps) where F is smooth, by jump / eps across a jump.
  fwd_ = (yp_ - y0_) / eps;
  bwd_ = (y0_ - ym_) / eps;
  if (agree(fwd_, bwd_, w_, eps)) return;
  // They differ: each side again at half the step. A side that crosses a jump changes its
  // quotient with the step (jump / eps); a smooth side keeps it. The side that agrees with itself
  // is the smooth branch the nominal lies on.
  ++kinks_;
  at(eps / 2, yp_);
  at(-eps / 2, ym_);
  const Eigen::VectorXd fwd2 = (yp_ - y0_) / (eps / 2), bwd2 = (y0_ - ym_) / (eps / 2);
  const bool f_ok = agree(fwd_, fwd2, w_, eps / 2), b_ok = agree(bwd_, bwd2, w_, eps / 2);
  if (f_ok && !b_ok) out = fwd2;
  else if (b_ok && !f_ok) out = bwd2;
  else if (!f_ok && !b_ok) ++unresolved_;  // jumps on both sides within eps: the central secant stays
  // (both sides smooth but different: a kink at x itself, e.g. a saturation's corner: the secant)
}

void Linearization::directional(const Eigen::MatrixXd& V, long ticks, Eigen::MatrixXd& out) {
  nominal_->get(x_.data());
  out.resize(V.rows(), V.cols());
  Eigen::Index j = 0;
  auto at = [&](double s, Eigen::VectorXd& y) {
    probe_->assign(*nominal_);
    xp_ = x_;
    if (s != 0) xp_ += s * V.col(j);
    probe_->set(xp_.data());
    probe_->advance(n_, ticks, false);
    probe_->get(y.data());
    steps_ += ticks;
  };
  reference(at);
  for (j = 0; j < V.cols(); ++j) column(at, forward ? 1e-6 : relative_step, out.col(j));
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
  int j = -1;
  auto at = [&](double s, Eigen::VectorXd& y) {
    probe_->assign(*nominal_);
    xp_ = x_;
    if (j >= 0) xp_(j) += s;
    probe_->set(xp_.data());
    probe_->advance(n_, base_, false);
    probe_->get(y.data());
    steps_ += base_;
  };
  reference(at);
  for (j = 0; j < n; ++j) column(at, (forward ? 1e-6 : relative_step) * sigma(j), J.col(j));
  return skip(base_);
}

}  // namespace racsim::analysis
