#pragma once
// Run metrics (SPEC 6), accumulated at every integrator step instant from the
// true state (never the measured one):
//   max |e_i|, RMS e_i     over t ≥ settle_time
//   max |u_i|              applied input (after saturation), whole run
//   peak ‖x̄‖               all estimates, whole run
//   max integrator error   largest local error estimate of a step (rk45)
//   drift                  least-squares slope of ‖x̄‖ (1/s) over the last
//                          drift_window fraction of the planned duration
//   saturated              fraction of the instants at which saturation clipped
//                          some input component, whole run

#include <limits>

#include "racsim/core/types.h"

namespace racsim::sim {

struct Metrics {
  Vec2 max_abs_e = Vec2::Zero();  ///< rad
  Vec2 rms_e = Vec2::Zero();      ///< rad
  Vec2 max_abs_u = Vec2::Zero();  ///< N·m
  double peak_xbar_norm = 0;
  double max_integrator_error = 0;
  double drift = 0;  ///< ‖x̄‖ per second
  double saturated = 0;  ///< fraction of instants with an input clipped
};

/// Every metric in its table order (the sweep's CSV columns, its HDF5 datasets,
/// the --json summary, a run file's attributes): f(name, width, units, values)
/// with width 2 for a per-joint metric (values = its 2 entries) and 1 for a
/// scalar. M is Metrics or const Metrics.
template <class M, class F>
void for_each_metric(M& m, F&& f) {
  f("max_abs_e", 2, "rad", m.max_abs_e.data());
  f("rms_e", 2, "rad", m.rms_e.data());
  f("max_abs_u", 2, "N*m", m.max_abs_u.data());
  f("peak_xbar_norm", 1, "parameter units", &m.peak_xbar_norm);
  f("max_integrator_error", 1, "rad, rad/s", &m.max_integrator_error);
  f("drift", 1, "|x_bar| per s", &m.drift);
  f("saturated", 1, "fraction of instants with an input clipped", &m.saturated);
}

class MetricsAccumulator {
 public:
  MetricsAccumulator(double settle_time, double drift_start) : settle_(settle_time), drift_start_(drift_start) {}
  void add(double t, const Vec2& e, const Vec2& u, double xbar_norm, bool clipped);
  void add_integrator_error(double err);
  Metrics result() const;

 private:
  double settle_, drift_start_;
  Metrics m_;
  Vec2 sum_e2_ = Vec2::Zero();
  long n_e_ = 0, n_all_ = 0, n_clipped_ = 0;
  // Σ for the least-squares slope of ‖x̄‖(t).
  double st_ = 0, sx_ = 0, stt_ = 0, stx_ = 0;
  long n_d_ = 0;
};

}  // namespace racsim::sim
