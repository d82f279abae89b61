#pragma once
// The adaptation filters x̄_j' + p2_j x̄_j = P1_j W^T y (4.4.13), per parameter,
// by Tustin at period T with a leak that may change from sample to sample:
//
//   x̄_k = ((1 − b_k T/2) x̄_{k−1} + (c T/2)(g_k + g_{k−1})) / (1 + b_k T/2),  g = W^T y
//
// b_k = P2 (law sigma), or the switched leaks of (4.4.19)/(4.4.20) evaluated
// on x̄_{k−1}. Started at rest: g_{−1} = 0, x̄_{−1} = x0.

#include <string_view>

#include "racsim/core/state_visitor.h"
#include "racsim/model/regressor.h"

namespace racsim::control {

enum class AdaptationLaw { sigma, deadzone_abs, deadzone_pos };

class AdaptationFilter {
 public:
  using ParamVec = model::ParamVec;
  AdaptationFilter(AdaptationLaw law, const ParamVec& P1, const ParamVec& P2, const ParamVec& x_star,
                   const ParamVec& p5, double T, const ParamVec& x0);

  /// One sample with g_k = W_k^T y_k; returns x̄_k.
  const ParamVec& update(const ParamVec& g);
  const ParamVec& state() const { return x_; }
  void reset();
  /// Its state: x̄_{k-1} (as `field`) and g_{k-1} (as `field_in`).
  void visit_state(StateVisitor& v, std::string_view owner, std::string_view field, std::string_view field_in) {
    v(owner, field, x_.data(), static_cast<int>(x_.size()), StateKind::estimate);
    v(owner, field_in, g_prev_.data(), static_cast<int>(g_prev_.size()), StateKind::estimate);  // the adaptation's own
  }

  /// The leak p2 the law gives for estimate x (per parameter).
  ParamVec leak(const ParamVec& x) const;

 private:
  double leak_of(int i, double x) const;
  AdaptationLaw law_;
  ParamVec half_cT_, P2_, x_star_, p5_;
  double half_T_;
  ParamVec x0_, x_, g_prev_;
  bool no_leak_;  // law sigma with P2 = 0: the pure integrator
};

}  // namespace racsim::control
