#include "racsim/control/blocks.h"

namespace racsim::control {

IntegralBlock::IntegralBlock(const Vec2& K2, const Vec2& P3, double T)
    : K2_(K2), f_(K2, P3, T, Vec2::Zero()) {}

Vec2 IntegralBlock::update(const Signals& s) { return K2_.cwiseProduct(f_.update(s.y)); }

void IntegralBlock::channels(ChannelList& out) const {
  out.push_back({"controller/integral/f", "sqrt(N*m*rad)*s^-1", "integral state f, f' + P3 f = K2 y",
                 kJoints, f_.state().data(), {}});
}

FeedforwardBlock::FeedforwardBlock(std::unique_ptr<model::Regressor> W, double rho, const ParamVec& P,
                                   const ParamVec& P2, const ParamVec& x0, double T)
    : W_(std::move(W)), rho_(rho), xbar_(P, P2, T, x0), Wk_(kJoints, W_->size()) {}

Vec2 FeedforwardBlock::update(const Signals& s) {
  // Regressor at this sample: v = σ', a = σ'' + ρ y.
  W_->evaluate(s.q, s.qd, s.sd, s.sdd + rho_ * s.y, Wk_);
  // Adaptation with the current sample, then the output with the updated estimate.
  const ParamVec& xb = xbar_.update(Wk_.transpose() * s.y);
  return Wk_ * xb;
}

void FeedforwardBlock::channels(ChannelList& out) const {
  out.push_back({"controller/feedforward/x_bar", "parameter units (see columns)",
                 "parameter estimate x̄ (regressor " + std::string(W_->name()) + ")", W_->size(),
                 xbar_.state().data(), W_->parameter_names()});
}

}  // namespace racsim::control
