#include "racsim/control/blocks.h"

#include <cmath>

namespace racsim::control {

FeedbackFilterBlock::FeedbackFilterBlock(const JVec& K1, const JVec& beta, const JVec& gamma, const JVec& delta,
                                         double T)
    : Block("feedback") {
  // δ finite: K1 δ (s + β)/(s² + (γ + δ) s + γ δ); δ = ∞: K1 (s + β)/(s + γ).
  const int n = static_cast<int>(K1.size());
  JVec n1(n), n0(n), d1(n), d0(n);
  for (int i = 0; i < n; ++i) {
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
  O_ = TustinBiquad<JVec>(n1, n0, d1, d0, [&](int i) { return !std::isinf(delta(i)); }, T);
}

IntegralBlock::IntegralBlock(const JVec& K2, const JVec& P3, double T)
    : Block("integral"), K2_(K2), out_(JVec::Zero(K2.size())), f_(K2, P3, T, JVec::Zero(K2.size())) {}

const JVec& IntegralBlock::update(const Signals& s) {
  const JVec& f = f_.update(s.y);
  out_.resize(f.size());
  for (Eigen::Index i = 0; i < f.size(); ++i) out_(i) = K2_(i) * f(i);
  return out_;
}

void IntegralBlock::channels(ChannelList& out) const {
  // The action K2 f, not f: f is in sqrt(N*m*rad) (K2 in sqrt(N*m/rad)), which UDUNITS cannot
  // write (no fractional powers); the action is a torque. out_ keeps its size (the channel's pointer).
  out.push_back({"controller/integral/u", "N*m", "integral action K2 f, f' + P3 f = K2 y",
                 static_cast<int>(K2_.size()), out_.data(), {}});
}

AdaptiveFeedbackBlock::AdaptiveFeedbackBlock(int j, const JVec& cz, const JVec& bz, const JVec& ch, const JVec& bh,
                                             double T)
    : Block("adaptive_feedback_" + std::to_string(j)),
      z_(cz, bz, T, JVec::Zero(cz.size())),
      h_(ch, bh, T, JVec::Zero(cz.size())) {}

const JVec& AdaptiveFeedbackBlock::update(const Signals& s) {
  const JVec& z = z_.update(s.y);
  const Eigen::Index n = z.size();
  yz_.resize(n);
  for (Eigen::Index i = 0; i < n; ++i) yz_(i) = s.y(i) * z(i);
  const JVec& h = h_.update(yz_);
  out_.resize(n);
  for (Eigen::Index i = 0; i < n; ++i) out_(i) = z(i) * h(i);
  return out_;
}

void AdaptiveFeedbackBlock::channels(ChannelList& out) const {
  const std::string base = "controller/" + name() + "/";
  const int n = static_cast<int>(z_.state().size());
  out.push_back({base + "z", "rad/s", "z = F_check[y] (ch. 4-6: Y_f), F_check taken as a pure number (its DC gain scales y)", n,
                 z_.state().data(), {}});
  out.push_back({base + "h", "N*m*s/rad", "h_hat = F_hat[y z] (ch. 4-6: K3 h); the output is z h_hat", n,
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
      Wk_(W_->dof(), W_->size()),
      sum_(ParamVec::Zero(W_->size())),
      g_(ParamVec::Zero(W_->size())),
      out_(JVec::Zero(W_->dof())) {
  for (std::size_t j = 0; j < filters_.size(); ++j) {
    const std::string suffix = j == 0 ? "" : "_" + std::to_string(j + 1);
    state_names_.push_back("x_bar" + suffix);
    state_names_.push_back("g_prev" + suffix);
  }
  reset();
}

void FeedforwardBlock::visit_state(StateVisitor& v) {
  for (std::size_t j = 0; j < filters_.size(); ++j) filters_[j].visit_state(v, name(), state_names_[2 * j], state_names_[2 * j + 1]);
  // The sum W multiplies follows the estimates (the order of adapt(): the same bits).
  sum_.setZero();
  for (const auto& f : filters_) sum_ += f.state();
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
  a_.resize(s.y.size());
  for (Eigen::Index i = 0; i < s.y.size(); ++i) a_(i) = s.sdd(i) + rho_ * s.y(i);
  W_->evaluate(s.q, s.qd, s.sd, a_, Wk_);
}

void FeedforwardBlock::adapt(const Signals& s) {
  evaluate(s);
  model::regressor_transpose_times(Wk_, s.y, g_);
  sum_.setZero();
  for (auto& f : filters_) sum_ += f.update(g_);
}

const JVec& FeedforwardBlock::update(const Signals& s) {
  if (adapts_here_) adapt(s);  // adaptation with the current sample first
  else evaluate(s);
  if (rho_elsewhere_) W_->evaluate(s.q, s.qd, s.sd, s.sdd, Wk_);  // ρ M̄ y is another block's output
  model::regressor_times(Wk_, sum_, out_);
  return out_;
}

ModelFeedbackBlock::ModelFeedbackBlock(const FeedforwardBlock* ff, std::unique_ptr<model::Regressor> W, double rho)
    : Block("model_feedback"),
      ff_(ff),
      W_(std::move(W)),
      rho_(rho),
      W1_(W_->dof(), W_->size()),
      W0_(W_->dof(), W_->size()),
      zero_(JVec::Zero(W_->dof())) {}

const JVec& ModelFeedbackBlock::update(const Signals& s) {
  // W is linear in (v, a) but for its gravity columns: the difference is M̄(q) ρ y.
  W_->evaluate(s.q, s.qd, zero_, rho_ * s.y, W1_);
  W_->evaluate(s.q, s.qd, zero_, zero_, W0_);
  const model::ParamVec& x = ff_->x_bar();
  out_.setZero(W1_.rows());
  for (int j = 0; j < W1_.cols(); ++j)
    for (int i = 0; i < W1_.rows(); ++i) out_(i) += (W1_(i, j) - W0_(i, j)) * x(j);
  return out_;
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
    out.push_back({"controller/feedforward/x_bar" + suffix, "",
                   "parameter estimate x_bar_" + std::to_string(j + 1) + reg, W_->size(), filters_[j].state().data(),
                   cols});
  }
  if (filters_.size() > 1)
    out.push_back({"controller/feedforward/x_bar_sum", "", "sum of the estimates, the vector W multiplies" + reg,
                   W_->size(), sum_.data(), cols});
}

}  // namespace racsim::control
