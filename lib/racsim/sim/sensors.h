#pragma once
// The sensors of every plant (SPEC 2, 8): a measured angle or rate is the true
// value plus one draw of the run's seeded noise (uniform on [−a, a), or Gaussian
// with standard deviation a; `noise.q` for angles, `noise.qd` for rates),
// rounded to the sensor resolution (`noise.quantization`). One draw per signal
// per measurement, in the order the run measures its signals: that order fixes
// which draw each signal gets. With every amplitude 0 (noise off) nothing is drawn: no draw
// could reach a measurement (v + 0·draw is v; a measured −0 would have read +0).

#include <cmath>

#include "racsim/core/types.h"
#include "racsim/sim/noise.h"
#include "racsim/sim/scenario.h"

namespace racsim::sim {

/// A measured value v rounded to the sensor resolution res (0 = none), after the noise.
inline double quantize(double v, double res) { return res > 0 ? res * std::round(v / res) : v; }

class Sensors {
 public:
  /// The sensors of `joints` joints (amplitudes and resolutions per joint).
  Sensors(const NoiseConfig& n, int joints)
      : noise_(n.seed),
        gaussian_(n.type == "gaussian"),
        a_q_(n.q.expand<JVec>(joints)),
        a_qd_(n.qd.expand<JVec>(joints)),
        res_q_(n.quantization.q.expand<JVec>(joints)),
        res_qd_(n.quantization.qd.expand<JVec>(joints)),
        quiet_((a_q_.array() == 0).all() && (a_qd_.array() == 0).all()) {}

  /// Joint i's measured angle (rad) and rate (rad/s) from the true v; the
  /// actuator sensors of the flexible arm and the SISO plant's (m, m/s) use the same.
  double angle(double v, int i) { return quantize(quiet_ ? v : v + a_q_(i) * draw(), res_q_(i)); }
  double rate(double v, int i) { return quantize(quiet_ ? v : v + a_qd_(i) * draw(), res_qd_(i)); }
  /// A rate with the rate noise and no resolution (the SISO plant's acceleration).
  double unquantized_rate(double v, int i) { return quiet_ ? v : v + a_qd_(i) * draw(); }

 private:
  double draw() { return gaussian_ ? noise_.gaussian(1.0) : noise_.uniform(1.0); }

  NoiseStream noise_;
  bool gaussian_;
  JVec a_q_, a_qd_, res_q_, res_qd_;
  bool quiet_;  // every amplitude 0: no draws
};

}  // namespace racsim::sim
