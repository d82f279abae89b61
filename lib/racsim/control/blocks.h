#pragma once
// Blocks of the composite control law (SPEC 3). A block runs at its task's
// period T: update() takes one sample of the controller signals and returns
// its torque contribution (N·m). Blocks hold their own discrete-time state;
// they never see the plant.

#include <memory>
#include <string>

#include "racsim/control/signals.h"
#include "racsim/control/tustin.h"
#include "racsim/core/channel.h"
#include "racsim/model/regressor.h"

namespace racsim::control {

class Block {
 public:
  virtual ~Block() = default;
  /// Section name: "feedforward", "feedback", "integral".
  virtual const char* name() const = 0;
  /// One sample: the block's output u_k (N·m) from the signals at t_k.
  virtual Vec2 update(const Signals& s) = 0;
  /// Back to the initial state.
  virtual void reset() = 0;
  /// Internal state to log (pointers stay valid for the block's lifetime).
  virtual void channels(ChannelList& /*out*/) const {}
  /// Squared norm of the block's parameter estimates (0 if it has none).
  virtual double estimate_norm2() const { return 0.0; }
};

/// u = K1 y.
class FeedbackGainBlock final : public Block {
 public:
  explicit FeedbackGainBlock(const Vec2& K1) : K1_(K1) {}
  const char* name() const override { return "feedback"; }
  Vec2 update(const Signals& s) override { return K1_.cwiseProduct(s.y); }
  void reset() override {}

 private:
  Vec2 K1_;
};

/// u = K2 f with f' + P3 f = K2 y (Tustin at T).
class IntegralBlock final : public Block {
 public:
  IntegralBlock(const Vec2& K2, const Vec2& P3, double T);
  const char* name() const override { return "integral"; }
  Vec2 update(const Signals& s) override;
  void reset() override { f_.reset(); }
  void channels(ChannelList& out) const override;

 private:
  Vec2 K2_;
  TustinFilter<Vec2> f_;
};

/// u = W_k x̄_k with W = W(q, q', σ', σ'' + ρ y) and x̄' + P2 x̄ = P W^T y (Tustin at T,
/// x̄_{−1} = x0). The adaptation uses the current sample, then the output uses the
/// updated x̄ (SPEC 8).
class FeedforwardBlock final : public Block {
 public:
  using ParamVec = model::ParamVec;
  FeedforwardBlock(std::unique_ptr<model::Regressor> W, double rho, const ParamVec& P, const ParamVec& P2,
                   const ParamVec& x0, double T);
  const char* name() const override { return "feedforward"; }
  Vec2 update(const Signals& s) override;
  void reset() override { xbar_.reset(); }
  void channels(ChannelList& out) const override;
  double estimate_norm2() const override { return xbar_.state().squaredNorm(); }

  const model::Regressor& regressor() const { return *W_; }
  const ParamVec& x_bar() const { return xbar_.state(); }

 private:
  std::unique_ptr<model::Regressor> W_;
  double rho_;
  TustinFilter<ParamVec> xbar_;
  model::RegressorMat Wk_;  // workspace
};

}  // namespace racsim::control
