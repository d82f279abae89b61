#pragma once
// Blocks of the composite control law (SPEC 3). A block runs at its task's
// period T: update() takes one sample of the controller signals and returns
// its torque contribution (N·m). Blocks hold their own discrete-time state;
// they never see the plant.

#include <memory>
#include <string>
#include <vector>

#include "racsim/control/adaptation.h"
#include "racsim/control/signals.h"
#include "racsim/control/tustin.h"
#include "racsim/core/channel.h"
#include "racsim/model/regressor.h"

namespace racsim::control {

class Block {
 public:
  explicit Block(std::string name) : name_(std::move(name)) {}
  virtual ~Block() = default;
  /// Name in the output: "feedforward", "feedback", "integral", "adaptive_feedback_1", ...
  const std::string& name() const { return name_; }
  /// One sample: the block's output u_k (N·m) from the signals at t_k (valid until the next call).
  virtual const JVec& update(const Signals& s) = 0;
  /// Back to the initial state.
  virtual void reset() = 0;
  /// Internal state to log (pointers stay valid for the block's lifetime).
  virtual void channels(ChannelList& /*out*/) const {}
  /// Squared norm of the block's parameter estimates (0 if it has none).
  virtual double estimate_norm2() const { return 0.0; }
  /// False for blocks that only update state shared with another block.
  virtual bool has_output() const { return true; }
  /// Hands every array of state it keeps from one sample to the next to v (core/state_visitor.h),
  /// always in the same order; a visitor that writes leaves the block as if it had that state.
  virtual void visit_state(StateVisitor& /*v*/) {}

 private:
  std::string name_;
};

/// u = K1 y.
class FeedbackGainBlock final : public Block {
 public:
  explicit FeedbackGainBlock(const JVec& K1) : Block("feedback"), K1_(K1) {}
  const JVec& update(const Signals& s) override {
    out_.resize(K1_.size());
    for (Eigen::Index i = 0; i < K1_.size(); ++i) out_(i) = K1_(i) * s.y(i);
    return out_;
  }
  void reset() override {}

 private:
  JVec K1_, out_;
};

/// u = O(s)[y], O_i = K1_i δ_i (s + β_i)/((s + γ_i)(s + δ_i)) (3.4.26); δ_i = ∞ gives
/// K1_i (s + β_i)/(s + γ_i). Tustin at T.
class FeedbackFilterBlock final : public Block {
 public:
  FeedbackFilterBlock(const JVec& K1, const JVec& beta, const JVec& gamma, const JVec& delta, double T);
  const JVec& update(const Signals& s) override { return O_.update(s.y); }
  void reset() override { O_.reset(); }
  void visit_state(StateVisitor& v) override { O_.visit_state(v, name()); }

 private:
  TustinBiquad<JVec> O_;
};

/// u = K2 f with f' + P3 f = K2 y (Tustin at T).
class IntegralBlock final : public Block {
 public:
  IntegralBlock(const JVec& K2, const JVec& P3, double T);
  const JVec& update(const Signals& s) override;
  void reset() override {
    f_.reset();
    out_.setZero();
  }
  void channels(ChannelList& out) const override;
  void visit_state(StateVisitor& v) override { f_.visit_state(v, name(), "f", "f.y_prev"); }

 private:
  JVec K2_, out_;
  TustinFilter<JVec> f_;
};

/// Adaptive feedback block j: z_k = F̌[y]_k first, then ĥ_k = F̂[y ∘ z]_k,
/// output z_k ∘ ĥ_k (SPEC 8), with F̌ = cz/(s + bz), F̂ = ch/(s + bh) per joint
/// (ch. 3: cz = ǎ b̌, bz = b̌, ch = â b̂, bh = b̂; ch. 4-6: cz = bz = P_f, ch = K3², bh = P4).
class AdaptiveFeedbackBlock final : public Block {
 public:
  AdaptiveFeedbackBlock(int j, const JVec& cz, const JVec& bz, const JVec& ch, const JVec& bh, double T);
  const JVec& update(const Signals& s) override;
  void reset() override {
    z_.reset();
    h_.reset();
  }
  void channels(ChannelList& out) const override;
  void visit_state(StateVisitor& v) override {
    z_.visit_state(v, name(), "z", "z.y_prev");
    h_.visit_state(v, name(), "h", "h.yz_prev");
  }

 private:
  TustinFilter<JVec> z_, h_;
  JVec yz_, out_;
};

/// u = W_k Σ_j x̄_j,k with W = W(q, q', σ', σ'' + ρ y). The adaptation filters
/// x̄_j (adaptation.h; x̄_1(0) = x0, the others 0) update with the current
/// sample, then the output uses the updated estimates (SPEC 8) — here, or on
/// another task's samples through an AdaptationBlock.
class FeedforwardBlock final : public Block {
 public:
  using ParamVec = model::ParamVec;
  /// rho_elsewhere: the ρ M̄ y part is output by a ModelFeedbackBlock, so this
  /// block outputs W(q, q', σ', σ'') x̄ (the adaptation still uses ρ).
  FeedforwardBlock(std::unique_ptr<model::Regressor> W, double rho, std::vector<AdaptationFilter> filters,
                   bool adapts_here, bool rho_elsewhere = false);
  const JVec& update(const Signals& s) override;
  void reset() override;
  void channels(ChannelList& out) const override;
  double estimate_norm2() const override;
  void visit_state(StateVisitor& v) override;

  /// Updates every x̄_j from the sample s (W evaluated at s).
  void adapt(const Signals& s);
  const model::Regressor& regressor() const { return *W_; }
  /// x̄_1, or Σ_j x̄_j: the estimate W multiplies.
  const ParamVec& x_bar() const { return sum_; }

 private:
  void evaluate(const Signals& s);
  std::unique_ptr<model::Regressor> W_;
  double rho_;
  std::vector<AdaptationFilter> filters_;
  std::vector<std::string> state_names_;  // x_bar, g_prev, x_bar_2, g_prev_2, ... (visit_state)
  bool adapts_here_, rho_elsewhere_;
  model::RegressorMat Wk_;  // workspace
  ParamVec sum_, g_;
  JVec a_, out_;
};

/// u = M̄ ρ y = [W(q, q', 0, ρ y) − W(q, q', 0, 0)] x̄ with the estimates of a
/// FeedforwardBlock: the "feedback compensator whose gain is M̄" (3.5 remark 2)
/// at this task's rate, when the feedforward runs slower.
class ModelFeedbackBlock final : public Block {
 public:
  ModelFeedbackBlock(const FeedforwardBlock* ff, std::unique_ptr<model::Regressor> W, double rho);
  const JVec& update(const Signals& s) override;
  void reset() override {}

 private:
  const FeedforwardBlock* ff_;
  std::unique_ptr<model::Regressor> W_;
  double rho_;
  model::RegressorMat W1_, W0_;
  JVec zero_, out_;
};

/// Updates a FeedforwardBlock's estimates at this task's period (SPEC 8's
/// "adaptation at a different rate"); no output of its own.
class AdaptationBlock final : public Block {
 public:
  explicit AdaptationBlock(FeedforwardBlock* ff) : Block("adaptation"), ff_(ff) {}
  const JVec& update(const Signals& s) override {
    ff_->adapt(s);
    zero_.setZero(s.y.size());
    return zero_;
  }
  void reset() override {}
  bool has_output() const override { return false; }

 private:
  FeedforwardBlock* ff_;
  JVec zero_;
};

}  // namespace racsim::control
