#pragma once
// The flexible arm's whole loop, linearized, in discrete time (the design
// report's second check). The link-held flexibility loop (flex_loop.h) can be
// stable while the arm is not: the compensated actuator delivers the link
// torque through a lag, and the link-side gains close a second loop around it.
//
// Linearized at rest at q0 (both joints, coupled):
//   M0 ql'' + D ql' + G ql = Kc v,      G = dg/dq (q0),  v = N⁻¹ qa − ql
//   Ja qa'' + Ba qa' + N⁻¹ Kc v = ua    (friction left out: flat while the actuators move)
//   ua = K_nt N⁻¹ Σ held link-side outputs + held uc
// Link-side tasks, each u = Kd e' + Kp e on e = −ql (the reference is an input
// and leaves stability alone; adaptive estimates frozen, adaptive feedback
// blocks left out); the flexibility task uc = −H2 (K_cv v' + K_cp v) by Tustin.
// Every task samples at its instants, its output acts `delay` samples later and
// is held (SPEC 8). The plant is sampled exactly (ZOH) at the base tick; the
// closed loop over one hyperperiod (the tasks' common period) is a linear map
// whose spectral radius decides stability.

#include <vector>

#include "racsim/core/types.h"

namespace racsim::control {

struct LinkTask {
  long period = 1;  ///< base ticks
  int delay = 1;    ///< samples
  Mat2 Kd = Mat2::Zero(), Kp = Mat2::Zero();
};

struct CoupledLoopModel {
  Mat2 M0 = Mat2::Identity(), D = Mat2::Zero(), G = Mat2::Zero();
  Vec2 N = Vec2::Ones(), Ja = Vec2::Ones(), Ba = Vec2::Zero(), Kc = Vec2::Ones();
  Vec2 Knt = Vec2::Ones();  ///< K_nt (ua = K_nt N⁻¹ u_ta + uc)
  std::vector<LinkTask> link;
  long flex_period = 1;  ///< base ticks
  int flex_delay = 1;
  Vec2 Kcv = Vec2::Zero(), Kcp = Vec2::Zero(), P6 = Vec2::Ones();
  double tick = 1e-3;  ///< s
};

struct CoupledLoopReport {
  double spectral_radius = 0;  ///< of the hyperperiod map, < 1 for stability
  double hyperperiod = 0;      ///< s
  /// The slowest decay (or fastest growth) as a continuous rate: ln(radius) / hyperperiod, 1/s.
  double rate() const;
  bool stable() const { return spectral_radius < 1.0; }
};

CoupledLoopReport analyze_coupled_loop(const CoupledLoopModel& m);

}  // namespace racsim::control
