#include "racsim/control/adaptation.h"

#include <cmath>

namespace racsim::control {

AdaptationFilter::AdaptationFilter(AdaptationLaw law, const ParamVec& P1, const ParamVec& P2, const ParamVec& x_star,
                                   const ParamVec& p5, double T, const ParamVec& x0)
    : law_(law), half_cT_(P1 * (T / 2)), P2_(P2), x_star_(x_star), p5_(p5), half_T_(T / 2), x0_(x0), x_(x0),
      g_prev_(ParamVec::Zero(x0.size())),
      no_leak_(law == AdaptationLaw::sigma && (P2.array() == 0).all()) {}

void AdaptationFilter::reset() {
  x_ = x0_;
  g_prev_.setZero();
}

double AdaptationFilter::leak_of(int i, double x) const {
  switch (law_) {
    case AdaptationLaw::sigma: return P2_(i);
    case AdaptationLaw::deadzone_abs:  // (4.4.19)
      return std::abs(x) < x_star_(i) ? 0.0 : p5_(i) * (std::abs(x) - x_star_(i));
    case AdaptationLaw::deadzone_pos:  // (4.4.20)
      return (x > 0 && x < x_star_(i)) ? 0.0 : p5_(i);
  }
  return 0.0;
}

AdaptationFilter::ParamVec AdaptationFilter::leak(const ParamVec& x) const {
  ParamVec b(x.size());
  for (int i = 0; i < x.size(); ++i) b(i) = leak_of(i, x(i));
  return b;
}

const AdaptationFilter::ParamVec& AdaptationFilter::update(const ParamVec& g) {
  if (no_leak_) {  // b = 0: ((1 − 0) x + c) / (1 + 0) is x + c, the same bits
    for (int i = 0; i < x_.size(); ++i) x_(i) = x_(i) + half_cT_(i) * (g(i) + g_prev_(i));
    g_prev_ = g;
    return x_;
  }
  for (int i = 0; i < x_.size(); ++i) {
    const double hb = leak_of(i, x_(i)) * half_T_;
    x_(i) = ((1 - hb) * x_(i) + half_cT_(i) * (g(i) + g_prev_(i))) / (1 + hb);
  }
  g_prev_ = g;
  return x_;
}

}  // namespace racsim::control
