#pragma once
// Run metrics (SPEC 6), accumulated at every integrator step instant from the
// true state (never the measured one):
//   max |e_i|, RMS e_i     over t ≥ settle_time, per joint
//   max |u_i|              applied input (after saturation), whole run, per joint
//   RMS u_i                applied input, whole run, per joint (over the instants)
//   ∫ e_i² dt              over t ≥ settle_time, per joint: the trapezoid rule between
//                          instants (e is continuous)
//   ∫ u_i² dt              whole run, per joint: exact for the applied input, which is
//                          held between instants (Σ u_k² (t_{k+1} − t_k))
//                          (the thesis's quadratic index ∫ (eᵀQe + uᵀRu) dt for diagonal
//                          Q, R is Σ_i Q_i ∫ e_i² dt + R_i ∫ u_i² dt: design/objective.h)
//   peak ‖x̄‖               all estimates, whole run
//   max integrator error   largest local error estimate of a step (rk45)
//   drift                  least-squares slope of ‖x̄‖ (1/s) over the last
//                          drift_window fraction of the planned duration
//   saturated              fraction of the instants at which saturation clipped
//                          some input component, whole run
//   hf_u_i                 the input's high-frequency power, whole run, per joint:
//                          Σ_k (u_i(t_k) − u_i(t_{k−1}))² / (t_K − t_0), the power of its first
//                          difference (a high-pass filter, gain 4 sin²(ω Δt / 2)): the
//                          sample-rate chatter of a burst passes, a smooth input's increments
//                          (u' Δt) nearly vanish. The input is held, so instants between
//                          control updates add nothing (the same with any integrator step).
// and, for a plant with an environment (docs/contact.md), the contact's, from the true contact
// wrench and the true tool frame at the same instants:
//   force_error_max/_rms   |(I − S) (F_d − F_a)| over the force directions of the task frame (N:
//                          its force part), F_a the force the tool applies, at the instants in
//                          contact with some force direction selected, t ≥ settle_time (NaN: none)
//   free_error_max/_rms    |S (p_r − p)| over the motion directions' translations (m), p_r the
//                          reference's tool origin, t ≥ settle_time (S = I without a selection)
//   impact_peak            largest |f| of the contact, whole run (N)
//   contact_losses         transitions from contact to free, whole run
// S is the selection of the instant's phase (controller.task_space), F_d the force law's.

#include <algorithm>
#include <cmath>
#include <limits>
#include <string>

#include "racsim/core/types.h"

namespace racsim::sim {

/// The shape of a metrics table: the per-joint metrics' width, and whether the contact's metrics
/// are in it (a plant with an environment). An int is a shape without them.
struct MetricShape {
  int joints = 2;
  bool contact = false;
  MetricShape(int j = 2, bool c = false) : joints(j), contact(c) {}  // NOLINT(google-explicit-constructor)
  bool operator==(const MetricShape& o) const { return joints == o.joints && contact == o.contact; }
  bool operator!=(const MetricShape& o) const { return !(*this == o); }
};

struct Metrics {
  Metrics() : Metrics(0) {}
  explicit Metrics(const MetricShape& s) : Metrics(s.joints, s.contact) {}
  explicit Metrics(int joints, bool with_contact = false)
      : dof(joints),
        max_abs_e(JVec::Zero(joints)),
        rms_e(JVec::Zero(joints)),
        max_abs_u(JVec::Zero(joints)),
        rms_u(JVec::Zero(joints)),
        int_e2(JVec::Zero(joints)),
        int_u2(JVec::Zero(joints)),
        hf_u(JVec::Zero(joints)),
        contact(with_contact) {}
  int dof;          ///< entries of the per-joint metrics
  JVec max_abs_e;   ///< rad
  JVec rms_e;       ///< rad
  JVec max_abs_u;   ///< N·m
  double peak_xbar_norm = 0;
  double max_integrator_error = 0;
  double drift = 0;  ///< ‖x̄‖ per second
  double saturated = 0;  ///< fraction of instants with an input clipped
  JVec rms_u;       ///< N·m
  JVec int_e2;      ///< rad²·s
  JVec int_u2;      ///< (N·m)²·s
  JVec hf_u;        ///< (N·m)²/s
  // The contact's (a plant with an environment: `contact`), in the table after the others.
  bool contact = false;
  double force_error_max = NAN;  ///< N
  double force_error_rms = NAN;  ///< N
  double free_error_max = NAN;   ///< m
  double free_error_rms = NAN;   ///< m
  double impact_peak = 0;        ///< N
  double contact_losses = 0;     ///< 1
};

/// The contact metrics' names, in their table order.
inline constexpr const char* kContactMetrics[] = {"force_error_max", "force_error_rms", "free_error_max",
                                                  "free_error_rms", "impact_peak", "contact_losses"};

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
  f("rms_u", m.dof, true, "N*m", m.rms_u.data());
  f("int_e2", m.dof, true, "rad^2*s", m.int_e2.data());
  f("int_u2", m.dof, true, "(N*m)^2*s", m.int_u2.data());
  f("hf_u", m.dof, true, "(N*m)^2/s", m.hf_u.data());
  if (!m.contact) return;
  f("force_error_max", 1, false, "N", &m.force_error_max);
  f("force_error_rms", 1, false, "N", &m.force_error_rms);
  f("free_error_max", 1, false, "m", &m.free_error_max);
  f("free_error_rms", 1, false, "m", &m.free_error_rms);
  f("impact_peak", 1, false, "N", &m.impact_peak);
  f("contact_losses", 1, false, "1", &m.contact_losses);
}

/// A metric's name for people (CF's long_name of the variable it is written as: the run file's
/// /metrics/<name>, the sweep's /runs/<name>); docs/output.md gives the whole definitions.
inline std::string metric_long_name(const std::string& name) {
  static const std::pair<const char*, const char*> kNames[] = {
      {"max_abs_e", "max |e| over t >= metrics.settle_time"},
      {"rms_e", "RMS of e over t >= metrics.settle_time"},
      {"max_abs_u", "max |u| applied"},
      {"peak_xbar_norm", "peak norm of the estimates' numbers"},
      {"max_integrator_error", "largest local error estimate of an integrator step"},
      {"drift", "least-squares slope of the estimates' norm over the drift window"},
      {"saturated", "fraction of instants at which saturation clipped the input"},
      {"rms_u", "RMS of u applied"},
      {"int_e2", "integral of e^2 over t >= metrics.settle_time"},
      {"int_u2", "integral of u^2 over t >= metrics.settle_time"},
      {"hf_u", "high-frequency power of the input: sum of (u_k - u_k-1)^2 per second"},
      {"force_error_max", "max |force error| in the force directions, in contact, t >= metrics.settle_time"},
      {"force_error_rms", "RMS of |force error| in the force directions, in contact, t >= metrics.settle_time"},
      {"free_error_max", "max |position error| in the motion directions, t >= metrics.settle_time"},
      {"free_error_rms", "RMS of |position error| in the motion directions, t >= metrics.settle_time"},
      {"impact_peak", "largest contact force"},
      {"contact_losses", "transitions from contact to free"},
  };
  for (const auto& [n, text] : kNames)
    if (name == n) return text;
  return name;
}

/// A metric's unit for a plant whose errors are in e_unit and inputs in u_unit (the units
/// for_each_metric gives are an arm's: rad and N*m; the mass-spring-damper's are m and N).
inline std::string metric_unit(const char* arm_unit, const std::string& e_unit, const std::string& u_unit) {
  const std::string u = arm_unit;
  auto squared = [](const std::string& x) {  // "rad" -> "rad^2", "N*m" -> "(N*m)^2"
    return x.find_first_of("*/ ") == std::string::npos ? x + "^2" : "(" + x + ")^2";
  };
  if (u == "rad^2*s") return squared(e_unit) + "*s";
  if (u == "(N*m)^2*s") return squared(u_unit) + "*s";
  if (u == "(N*m)^2/s") return squared(u_unit) + "/s";
  return u == "rad" ? e_unit : u == "N*m" ? u_unit : u;
}

/// How many numbers the metrics of n joints take (the sweep's pipe and CSV), with the contact's.
inline int metric_values(int joints, bool contact = false) { return 7 * joints + 4 + (contact ? 6 : 0); }

/// Accumulates the metrics of `joints` joints; V is the run's per-joint vector type
/// (fixed-size for a plant whose joint count is known at compile time).
template <class V = JVec>
class MetricsAccumulator {
 public:
  MetricsAccumulator(int joints, double settle_time, double drift_start)
      : n_(joints), settle_(settle_time), drift_start_(drift_start) {
    max_e_ = sum_e2_ = max_u_ = sum_u2_ = int_e2_ = int_u2_ = last_e2_ = last_u2_ = sum_du2_ = last_u_ = V::Zero(joints);
  }
  void add(double t, const V& e, const V& u, double xbar_norm, bool clipped) {
    ++n_all_;
    n_clipped_ += clipped;
    const int n = V::RowsAtCompileTime == Eigen::Dynamic ? n_ : V::RowsAtCompileTime;
    const double dt = n_all_ > 1 ? t - last_t_ : 0.0;  // since the previous instant
    if (t >= settle_) {
      const bool first = n_e_ == 0;  // the integral of e² starts at the first instant after settle_time
      for (int i = 0; i < n; ++i) {
        const double e2 = e(i) * e(i);
        max_e_(i) = std::max(max_e_(i), std::abs(e(i)));
        sum_e2_(i) += e2;
        if (!first) int_e2_(i) += 0.5 * (last_e2_(i) + e2) * dt;
        last_e2_(i) = e2;
      }
      ++n_e_;
    }
    for (int i = 0; i < n; ++i) {
      const double u2 = u(i) * u(i);
      max_u_(i) = std::max(max_u_(i), std::abs(u(i)));
      sum_u2_(i) += u2;
      if (t > settle_)  // the previous input, held until now, over t >= settle_time (the window of int_e2)
        int_u2_(i) += last_u2_(i) * (t - std::max(last_t_, settle_));
      last_u2_(i) = u2;
      if (n_all_ > 1) sum_du2_(i) += (u(i) - last_u_(i)) * (u(i) - last_u_(i));
      last_u_(i) = u(i);
    }
    if (n_all_ == 1) first_t_ = t;
    last_t_ = t;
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
    if (n_all_ > 0) m.rms_u = (sum_u2_ / static_cast<double>(n_all_)).cwiseSqrt();
    m.int_e2 = int_e2_;
    m.int_u2 = int_u2_;
    if (last_t_ > first_t_) m.hf_u = sum_du2_ / (last_t_ - first_t_);
    const double n = static_cast<double>(n_d_);
    const double den = n * stt_ - st_ * st_;
    m.drift = (n_d_ >= 2 && den > 0) ? (n * stx_ - st_ * sx_) / den : 0.0;
    return m;
  }

 private:
  int n_;
  double settle_, drift_start_;
  V max_e_, sum_e2_, max_u_, sum_u2_;
  V int_e2_, int_u2_, last_e2_, last_u2_;  // ∫ e² dt, ∫ u² dt and the last instant's e², u²
  V sum_du2_, last_u_;                      // Σ (u_k − u_{k−1})² and the last instant's u
  double last_t_ = 0, first_t_ = 0;
  double peak_ = 0, max_err_ = 0;
  long n_e_ = 0, n_all_ = 0, n_clipped_ = 0;
  // Σ for the least-squares slope of ‖x̄‖(t).
  double st_ = 0, sx_ = 0, stt_ = 0, stx_ = 0;
  long n_d_ = 0;
};

}  // namespace racsim::sim
