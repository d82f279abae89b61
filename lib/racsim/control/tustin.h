#pragma once
// First-order filter c/(s + b), per component, discretized with Tustin's rule
// s ≈ (2/T)(z − 1)/(z + 1) (3.6.12) at the owning task's period T (SPEC 8):
//
//   x_k = ((1 − bT/2) x_{k−1} + (cT/2)(u_k + u_{k−1})) / (1 + bT/2)
//
// started at rest: u_{−1} = 0, x_{−1} = x0. b = 0 is the trapezoid integrator.

#include <Eigen/Dense>

namespace racsim::control {

template <class Vec>
class TustinFilter {
 public:
  TustinFilter() = default;
  /// c, b: gains per component (same size); T: period in s; x0: initial state.
  TustinFilter(const Vec& c, const Vec& b, double T, const Vec& x0)
      : x0_(x0), x_(x0), u_prev_(Vec::Zero(x0.size())) {
    const Vec half_bT = b * (T / 2);
    a_ = (Vec::Ones(b.size()) - half_bT).cwiseQuotient(Vec::Ones(b.size()) + half_bT);
    g_ = (c * (T / 2)).cwiseQuotient(Vec::Ones(b.size()) + half_bT);
  }

  /// One sample: consumes u_k, returns x_k.
  const Vec& update(const Vec& u) {
    x_ = a_.cwiseProduct(x_) + g_.cwiseProduct(u + u_prev_);
    u_prev_ = u;
    return x_;
  }

  const Vec& state() const { return x_; }
  void reset() {
    x_ = x0_;
    u_prev_.setZero();
  }

 private:
  Vec a_, g_;      // pole factor (1 − bT/2)/(1 + bT/2), input factor (cT/2)/(1 + bT/2)
  Vec x0_, x_, u_prev_;
};

}  // namespace racsim::control
