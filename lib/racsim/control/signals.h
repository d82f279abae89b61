#pragma once
// Controller signals from one measurement (3.4.5), (3.4.7):
//   e = r − q, e' = r' − q', y = e' + Λ e, σ' = r' + Λ e, σ'' = r'' + Λ e'.
// Λ is diagonal (the thesis's K underbar, κ_i its entries). Accelerations are
// never measured.

#include "racsim/core/types.h"
#include "racsim/model/trajectory.h"

namespace racsim::control {

struct Signals {
  double t = 0;    ///< s, sample instant
  Vec2 q, qd;      ///< measured position (rad) and velocity (rad/s)
  Vec2 e, ed, y;   ///< rad, rad/s, rad/s
  Vec2 sd, sdd;    ///< σ' (rad/s), σ'' (rad/s²)
};

inline Signals make_signals(double t, const Vec2& q, const Vec2& qd, const model::Reference& ref,
                            const Vec2& lambda) {
  Signals s;
  s.t = t;
  s.q = q;
  s.qd = qd;
  s.e = ref.r - q;
  s.ed = ref.rd - qd;
  s.y = s.ed + lambda.cwiseProduct(s.e);
  s.sd = ref.rd + lambda.cwiseProduct(s.e);
  s.sdd = ref.rdd + lambda.cwiseProduct(s.ed);
  return s;
}

}  // namespace racsim::control
