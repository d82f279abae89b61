#include "racsim/control/blocks.h"

#include <cmath>

namespace racsim::control {

FeedbackFilterBlock::FeedbackFilterBlock(const Vec2& K1, const Vec2& beta, const Vec2& gamma, const Vec2& delta,
                                         double T)
    : Block("feedback") {
  // δ finite: K1 δ (s + β)/(s² + (γ + δ) s + γ δ); δ = ∞: K1 (s + β)/(s + γ).
  Vec2 n1, n0, d1, d0;
  for (int i = 0; i < kJoints; ++i) {
    if (std::isinf(delta(i))) {
      n1(i) = K1(i);
      n0(i) = K1(i) * beta(i);
      d1(i) = 0;
      d0(i) = gamma(i);
    } else {
      n1(i) = K1(i) * delta(i);
      n0(i) = K1(i) * delta(i) * beta(i);
      d1(i) = gamma(i) + delta(i);
      d0(i) = gamma(i) * delta(i);
    }
  }
  O_ = TustinBiquad<Vec2>(n1, n0, d1, d0, [&](int i) { return !std::isinf(delta(i)); }, T);
}

IntegralBlock::IntegralBlock(const Vec2& K2, const Vec2& P3, double T)
    : Block("integral"), K2_(K2), f_(K2, P3, T, Vec2::Zero()) {}

Vec2 IntegralBlock::update(const Signals& s) { return K2_.cwiseProduct(f_.update(s.y)); }

void IntegralBlock::channels(ChannelList& out) const {
  out.push_back({"controller/integral/f", "sqrt(N*m*rad)*s^-1", "integral state f, f' + P3 f = K2 y",
                 kJoints, f_.state().data(), {}});
}

AdaptiveFeedbackBlock::AdaptiveFeedbackBlock(int j, const Vec2& cz, const Vec2& bz, const Vec2& ch, const Vec2& bh,
                                             double T)
    : Block("adaptive_feedback_" + std::to_string(j)),
      z_(cz, bz, T, Vec2::Zero()),
      h_(ch, bh, T, Vec2::Zero()) {}

Vec2 AdaptiveFeedbackBlock::update(const Signals& s) {
  const Vec2& z = z_.update(s.y);
  const Vec2& h = h_.update(s.y.cwiseProduct(z));
  return z.cwiseProduct(h);
}

void AdaptiveFeedbackBlock::channels(ChannelList& out) const {
  const std::string base = "controller/" + name() + "/";
  out.push_back({base + "z", "rad/s (times the F-check DC gain)", "z = F_check[y] (ch. 4-6: Y_f)", kJoints,
                 z_.state().data(), {}});
  out.push_back({base + "h", "N*m/(rad/s)", "h_hat = F_hat[y z] (ch. 4-6: K3 h); the output is z h_hat", kJoints,
                 h_.state().data(), {}});
}

FeedforwardBlock::FeedforwardBlock(std::unique_ptr<model::Regressor> W, double rho,
                                   std::vector<AdaptationFilter> filters, bool adapts_here, bool rho_elsewhere)
    : Block("feedforward"),
      W_(std::move(W)),
      rho_(rho),
      filters_(std::move(filters)),
      adapts_here_(adapts_here),
      rho_elsewhere_(rho_elsewhere),
      Wk_(kJoints, W_->size()),
      sum_(ParamVec::Zero(W_->size())) {
  reset();
}

void FeedforwardBlock::reset() {
  sum_.setZero();
  for (auto& f : filters_) {
    f.reset();
    sum_ += f.state();
  }
}

void FeedforwardBlock::evaluate(const Signals& s) {
  // Regressor at this sample: v = σ', a = σ'' + ρ y.
  W_->evaluate(s.q, s.qd, s.sd, s.sdd + rho_ * s.y, Wk_);
}

void FeedforwardBlock::adapt(const Signals& s) {
  evaluate(s);
  const ParamVec g = Wk_.transpose() * s.y;
  sum_.setZero();
  for (auto& f : filters_) sum_ += f.update(g);
}

Vec2 FeedforwardBlock::update(const Signals& s) {
  if (adapts_here_) adapt(s);  // adaptation with the current sample first
  else evaluate(s);
  if (rho_elsewhere_) W_->evaluate(s.q, s.qd, s.sd, s.sdd, Wk_);  // ρ M̄ y is another block's output
  return Wk_ * sum_;
}

ModelFeedbackBlock::ModelFeedbackBlock(const FeedforwardBlock* ff, std::unique_ptr<model::Regressor> W, double rho)
    : Block("model_feedback"), ff_(ff), W_(std::move(W)), rho_(rho), W1_(kJoints, W_->size()), W0_(kJoints, W_->size()) {}

Vec2 ModelFeedbackBlock::update(const Signals& s) {
  // W is linear in (v, a) but for its gravity columns: the difference is M̄(q) ρ y.
  W_->evaluate(s.q, s.qd, Vec2::Zero(), rho_ * s.y, W1_);
  W_->evaluate(s.q, s.qd, Vec2::Zero(), Vec2::Zero(), W0_);
  return (W1_ - W0_) * ff_->x_bar();
}

double FeedforwardBlock::estimate_norm2() const {
  double n = 0;
  for (const auto& f : filters_) n += f.state().squaredNorm();
  return n;
}

void FeedforwardBlock::channels(ChannelList& out) const {
  const auto cols = W_->parameter_names();
  const std::string reg = " (regressor " + std::string(W_->name()) + ")";
  for (std::size_t j = 0; j < filters_.size(); ++j) {
    const std::string suffix = j == 0 ? "" : "_" + std::to_string(j + 1);
    out.push_back({"controller/feedforward/x_bar" + suffix, "parameter units (see columns)",
                   "parameter estimate x_bar_" + std::to_string(j + 1) + reg, W_->size(), filters_[j].state().data(),
                   cols});
  }
  if (filters_.size() > 1)
    out.push_back({"controller/feedforward/x_bar_sum", "parameter units (see columns)",
                   "sum of the estimates, the vector W multiplies" + reg, W_->size(), sum_.data(), cols});
}

}  // namespace racsim::control
