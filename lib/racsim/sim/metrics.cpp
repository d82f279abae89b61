#include "racsim/sim/metrics.h"

#include <cmath>

namespace racsim::sim {

void MetricsAccumulator::add(double t, const Vec2& e, const Vec2& u, double xbar_norm, bool clipped) {
  ++n_all_;
  n_clipped_ += clipped;
  if (t >= settle_) {
    m_.max_abs_e = m_.max_abs_e.cwiseMax(e.cwiseAbs());
    sum_e2_ += e.cwiseAbs2();
    ++n_e_;
  }
  m_.max_abs_u = m_.max_abs_u.cwiseMax(u.cwiseAbs());
  m_.peak_xbar_norm = std::max(m_.peak_xbar_norm, xbar_norm);
  if (t >= drift_start_) {
    const double tt = t - drift_start_;  // centred for conditioning
    st_ += tt;
    sx_ += xbar_norm;
    stt_ += tt * tt;
    stx_ += tt * xbar_norm;
    ++n_d_;
  }
}

void MetricsAccumulator::add_integrator_error(double err) {
  if (!(err <= m_.max_integrator_error)) m_.max_integrator_error = err;  // NaN propagates
}

Metrics MetricsAccumulator::result() const {
  Metrics m = m_;
  if (n_all_ > 0) m.saturated = static_cast<double>(n_clipped_) / static_cast<double>(n_all_);
  if (n_e_ > 0) m.rms_e = (sum_e2_ / static_cast<double>(n_e_)).cwiseSqrt();
  const double n = static_cast<double>(n_d_);
  const double den = n * stt_ - st_ * st_;
  m.drift = (n_d_ >= 2 && den > 0) ? (n * stx_ - st_ * sx_) / den : 0.0;
  return m;
}

}  // namespace racsim::sim
