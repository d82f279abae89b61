#pragma once
// Controller signals from one measurement (3.4.5), (3.4.7):
//   e = r − q, e' = r' − q', y = e' + Λ e, σ' = r' + Λ e, σ'' = r'' + Λ e'.
// Λ is diagonal (the thesis's K underbar, κ_i its entries). Accelerations are
// never measured.

#include "racsim/core/types.h"
#include "racsim/model/trajectory.h"

namespace racsim::control {

struct TaskSignals;  // task_signals.h

struct Signals {
  double t = 0;    ///< s, sample instant
  JVec q, qd;      ///< measured position (rad) and velocity (rad/s)
  JVec e, ed, y;   ///< rad, rad/s, rad/s
  JVec sd, sdd;    ///< σ' (rad/s), σ'' (rad/s²)
  /// The task-space signals of the sample (task_signals.h); null unless the scenario has a
  /// task-space reference or a force/torque sensor.
  const TaskSignals* task = nullptr;
};

/// The signals of one sample into s (its vectors sized once, no copies of the reference): q, qd,
/// r, rd, rdd are vectors of any type with n entries (a run's fixed-size ones).
template <class Q, class R>
void set_signals(Signals& s, double t, const Q& q, const Q& qd, const R& r, const R& rd, const R& rdd,
                 const JVec& lambda) {
  s.t = t;
  s.q = q;
  s.qd = qd;
  const auto n = q.size();
  s.e.resize(n), s.ed.resize(n), s.y.resize(n), s.sd.resize(n), s.sdd.resize(n);
  for (Eigen::Index i = 0; i < n; ++i) {
    s.e(i) = r(i) - q(i);
    s.ed(i) = rd(i) - qd(i);
    s.y(i) = s.ed(i) + lambda(i) * s.e(i);
    s.sd(i) = rd(i) + lambda(i) * s.e(i);
    s.sdd(i) = rdd(i) + lambda(i) * s.ed(i);
  }
}

inline Signals make_signals(double t, const JVec& q, const JVec& qd, const model::Reference& ref,
                            const JVec& lambda) {
  Signals s;
  set_signals(s, t, q, qd, ref.r, ref.rd, ref.rdd, lambda);
  return s;
}

}  // namespace racsim::control
