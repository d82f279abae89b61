#pragma once
// First-order filter c/(s + b), per component, discretized with Tustin's rule
// s ≈ (2/T)(z − 1)/(z + 1) (3.6.12) at the owning task's period T (SPEC 8):
//
//   x_k = ((1 − bT/2) x_{k−1} + (cT/2)(u_k + u_{k−1})) / (1 + bT/2)
//
// started at rest: u_{−1} = 0, x_{−1} = x0. b = 0 is the trapezoid integrator.

#include <string>
#include <string_view>

#include <Eigen/Dense>

#include "racsim/core/state_visitor.h"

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

  /// One sample: consumes u_k, returns x_k (written per component: a few joints).
  const Vec& update(const Vec& u) {
    for (Eigen::Index i = 0; i < x_.size(); ++i) {
      x_(i) = a_(i) * x_(i) + g_(i) * (u(i) + u_prev_(i));
      u_prev_(i) = u(i);
    }
    return x_;
  }

  const Vec& state() const { return x_; }
  /// The filter as if it had been fed u for ever (its DC steady state, x = (c/b) u,
  /// previous input u); needs b > 0 in every component.
  void settle_at(const Vec& u) {
    x_ = (2 * g_.cwiseProduct(u)).cwiseQuotient(Vec::Ones(a_.size()) - a_);
    u_prev_ = u;
  }
  void reset() {
    x_ = x0_;
    u_prev_.setZero();
  }
  /// Its state: x_{k-1} (as `field`) and u_{k-1} (as `field`_in).
  /// `input_too`: its last input is of the same kind (an adaptation's memory), else per joint or other.
  void visit_state(StateVisitor& v, std::string_view owner, std::string_view field, std::string_view field_in,
                   StateKind kind = StateKind::joints, bool input_too = false) {
    v(owner, field, x_.data(), static_cast<int>(x_.size()), kind);
    v(owner, field_in, u_prev_.data(), static_cast<int>(u_prev_.size()), kind == StateKind::joints || input_too ? kind : StateKind::other);
  }

 private:
  Vec a_, g_;      // pole factor (1 − bT/2)/(1 + bT/2), input factor (cT/2)/(1 + bT/2)
  Vec x0_, x_, u_prev_;
};

}  // namespace racsim::control

namespace racsim::control {

/// Second-order (or first-order) transfer function per component, by Tustin
/// at period T, started at rest (previous inputs and outputs 0):
///
///   y_k = (B0 u_k + B1 u_{k−1} + B2 u_{k−2} − A1 y_{k−1} − A2 y_{k−2}) / A0
///
/// from H(s) = (n1 s + n0)/(s² + d1 s + d0) with s = K (z − 1)/(z + 1), K = 2/T:
///   B = (n1 K + n0, 2 n0, n0 − n1 K),  A = (K² + d1 K + d0, 2 d0 − 2 K², K² − d1 K + d0);
/// or from H(s) = (n1 s + n0)/(s + d0):
///   B = (n1 K + n0, n0 − n1 K, 0),     A = (K + d0, d0 − K, 0).
template <class Vec>
class TustinBiquad {
 public:
  TustinBiquad() = default;
  /// Coefficients per component i: `second(i)` selects the second-order form.
  template <class Second>
  TustinBiquad(const Vec& n1, const Vec& n0, const Vec& d1, const Vec& d0, const Second& second, double T)
      : B0_(n1.size()), B1_(n1.size()), B2_(n1.size()), A1_(n1.size()), A2_(n1.size()) {
    const double K = 2 / T;
    for (int i = 0; i < n1.size(); ++i) {
      double A0;
      if (second(i)) {
        A0 = K * K + d1(i) * K + d0(i);
        B0_(i) = n1(i) * K + n0(i);
        B1_(i) = 2 * n0(i);
        B2_(i) = n0(i) - n1(i) * K;
        A1_(i) = 2 * d0(i) - 2 * K * K;
        A2_(i) = K * K - d1(i) * K + d0(i);
      } else {
        A0 = K + d0(i);
        B0_(i) = n1(i) * K + n0(i);
        B1_(i) = n0(i) - n1(i) * K;
        B2_(i) = 0;
        A1_(i) = d0(i) - K;
        A2_(i) = 0;
      }
      B0_(i) /= A0, B1_(i) /= A0, B2_(i) /= A0, A1_(i) /= A0, A2_(i) /= A0;
    }
    reset();
  }

  const Vec& update(const Vec& u) {
    const Vec y = B0_.cwiseProduct(u) + B1_.cwiseProduct(u1_) + B2_.cwiseProduct(u2_) - A1_.cwiseProduct(y1_) -
                  A2_.cwiseProduct(y2_);
    u2_ = u1_;
    u1_ = u;
    y2_ = y1_;
    y1_ = y;
    return y1_;
  }
  const Vec& output() const { return y1_; }
  void reset() {
    u1_ = u2_ = y1_ = y2_ = Vec::Zero(B0_.size());
  }
  /// Its state: the last two inputs and outputs (as `prefix`u_1, ...; per joint unless told).
  void visit_state(StateVisitor& v, std::string_view owner, StateKind kind = StateKind::joints,
                   const std::string& prefix = "") {
    const int n = static_cast<int>(u1_.size());
    v(owner, prefix + "u_1", u1_.data(), n, kind);
    v(owner, prefix + "u_2", u2_.data(), n, kind);
    v(owner, prefix + "y_1", y1_.data(), n, kind);
    v(owner, prefix + "y_2", y2_.data(), n, kind);
  }

 private:
  Vec B0_, B1_, B2_, A1_, A2_;  // normalized by A0
  Vec u1_, u2_, y1_, y2_;
};

}  // namespace racsim::control
