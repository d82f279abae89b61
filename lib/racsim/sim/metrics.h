#pragma once
// Run metrics (SPEC 6), accumulated at every integrator step instant from the
// true state (never the measured one):
//   max |e_i|, RMS e_i     over t ≥ settle_time, per joint
//   max |u_i|              applied input (after saturation), whole run, per joint
//   peak ‖x̄‖               all estimates, whole run
//   max integrator error   largest local error estimate of a step (rk45)
//   drift                  least-squares slope of ‖x̄‖ (1/s) over the last
//                          drift_window fraction of the planned duration
//   saturated              fraction of the instants at which saturation clipped
//                          some input component, whole run

#include <algorithm>
#include <cmath>
#include <limits>
#include <string>

#include "racsim/core/types.h"

namespace racsim::sim {

struct Metrics {
  Metrics() : Metrics(0) {}
  explicit Metrics(int joints)
      : dof(joints), max_abs_e(JVec::Zero(joints)), rms_e(JVec::Zero(joints)), max_abs_u(JVec::Zero(joints)) {}
  int dof;          ///< entries of the per-joint metrics
  JVec max_abs_e;   ///< rad
  JVec rms_e;       ///< rad
  JVec max_abs_u;   ///< N·m
  double peak_xbar_norm = 0;
  double max_integrator_error = 0;
  double drift = 0;  ///< ‖x̄‖ per second
  double saturated = 0;  ///< fraction of instants with an input clipped
};

/// Every metric in its table order (the sweep's CSV columns, its HDF5 datasets,
/// the --json summary, a run file's attributes): f(name, width, per_joint, units,
/// values) with width = the number of joints for a per-joint metric (values =
/// its entries) and 1 for a scalar. M is Metrics or const Metrics.
template <class M, class F>
void for_each_metric(M& m, F&& f) {
  f("max_abs_e", m.dof, true, "rad", m.max_abs_e.data());
  f("rms_e", m.dof, true, "rad", m.rms_e.data());
  f("max_abs_u", m.dof, true, "N*m", m.max_abs_u.data());
  // Units are parsable unit strings (UDUNITS, pint). ‖x̄‖ is the norm of the estimates' numbers,
  // each in its parameter's unit (a pure number, "1"), the integrator error likewise of the
  // state's numbers; saturated is a fraction of instants (docs/output.md).
  f("peak_xbar_norm", 1, false, "1", &m.peak_xbar_norm);
  f("max_integrator_error", 1, false, "1", &m.max_integrator_error);
  f("drift", 1, false, "1/s", &m.drift);
  f("saturated", 1, false, "1", &m.saturated);
}

/// A metric's unit for a plant whose errors are in e_unit and inputs in u_unit (the units
/// for_each_metric gives are an arm's: rad and N*m; the mass-spring-damper's are m and N).
inline std::string metric_unit(const char* arm_unit, const std::string& e_unit, const std::string& u_unit) {
  const std::string u = arm_unit;
  return u == "rad" ? e_unit : u == "N*m" ? u_unit : u;
}

/// How many numbers the metrics of n joints take (the sweep's pipe and CSV).
inline int metric_values(int joints) { return 3 * joints + 4; }

/// Accumulates the metrics of `joints` joints; V is the run's per-joint vector type
/// (fixed-size for a plant whose joint count is known at compile time).
template <class V = JVec>
class MetricsAccumulator {
 public:
  MetricsAccumulator(int joints, double settle_time, double drift_start)
      : n_(joints), settle_(settle_time), drift_start_(drift_start) {
    max_e_ = sum_e2_ = max_u_ = V::Zero(joints);
  }
  void add(double t, const V& e, const V& u, double xbar_norm, bool clipped) {
    ++n_all_;
    n_clipped_ += clipped;
    const int n = V::RowsAtCompileTime == Eigen::Dynamic ? n_ : V::RowsAtCompileTime;
    if (t >= settle_) {
      for (int i = 0; i < n; ++i) {
        max_e_(i) = std::max(max_e_(i), std::abs(e(i)));
        sum_e2_(i) += e(i) * e(i);
      }
      ++n_e_;
    }
    for (int i = 0; i < n; ++i) max_u_(i) = std::max(max_u_(i), std::abs(u(i)));
    peak_ = std::max(peak_, xbar_norm);
    if (t >= drift_start_) {
      const double tt = t - drift_start_;  // centred for conditioning
      st_ += tt;
      sx_ += xbar_norm;
      stt_ += tt * tt;
      stx_ += tt * xbar_norm;
      ++n_d_;
    }
  }
  void add_integrator_error(double err) {
    if (!(err <= max_err_)) max_err_ = err;  // NaN propagates
  }
  Metrics result() const {
    Metrics m(n_);
    m.max_abs_e = max_e_;
    m.max_abs_u = max_u_;
    m.peak_xbar_norm = peak_;
    m.max_integrator_error = max_err_;
    if (n_all_ > 0) m.saturated = static_cast<double>(n_clipped_) / static_cast<double>(n_all_);
    if (n_e_ > 0) m.rms_e = (sum_e2_ / static_cast<double>(n_e_)).cwiseSqrt();
    const double n = static_cast<double>(n_d_);
    const double den = n * stt_ - st_ * st_;
    m.drift = (n_d_ >= 2 && den > 0) ? (n * stx_ - st_ * sx_) / den : 0.0;
    return m;
  }

 private:
  int n_;
  double settle_, drift_start_;
  V max_e_, sum_e2_, max_u_;
  double peak_ = 0, max_err_ = 0;
  long n_e_ = 0, n_all_ = 0, n_clipped_ = 0;
  // Σ for the least-squares slope of ‖x̄‖(t).
  double st_ = 0, sx_ = 0, stt_ = 0, stx_ = 0;
  long n_d_ = 0;
};

}  // namespace racsim::sim
