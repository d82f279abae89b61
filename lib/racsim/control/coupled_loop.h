#pragma once
// The flexible arm's whole loop, linearized, in discrete time (the design
// report's second check). The link-held flexibility loop (flex_loop.h) can be
// stable while the arm is not: the compensated actuator delivers the link
// torque through a lag, and the link-side gains close a second loop around it.
//
// Linearized at rest at q0 (all n joints, coupled):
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

#include <Eigen/Dense>

#include "racsim/core/types.h"

namespace racsim::control {

struct LinkTask {
  long period = 1;  ///< base ticks
  int delay = 1;    ///< samples
  JMat Kd, Kp;      ///< n x n
};

/// The loop of n joints: every matrix n x n, every vector n entries.
struct CoupledLoopModel {
  JMat M0, D, G;
  JVec N, Ja, Ba, Kc;
  JVec Knt;  ///< K_nt (ua = K_nt N⁻¹ u_ta + uc)
  std::vector<LinkTask> link;
  long flex_period = 1;  ///< base ticks
  int flex_delay = 1;
  JVec Kcv, Kcp, P6;
  double tick = 1e-3;  ///< s
  int dof() const { return static_cast<int>(N.size()); }
};

struct CoupledLoopReport {
  double spectral_radius = 0;  ///< of the hyperperiod map, < 1 for stability
  double hyperperiod = 0;      ///< s
  /// The slowest decay (or fastest growth) as a continuous rate: ln(radius) / hyperperiod, 1/s.
  double rate() const;
  bool stable() const { return spectral_radius < 1.0; }
};

/// The spectral radius of the hyperperiod map, from its eigenvalues after balancing (the map
/// mixes radians and 1e4 N*m: unbalanced, the dominant eigenvalue of a stiff case moves by
/// 1e-2 under a 1e-14 change of the model).
CoupledLoopReport analyze_coupled_loop(const CoupledLoopModel& m);

/// The hyperperiod map itself (the closed loop's state after one hyperperiod, per unit
/// initial state), and the hyperperiod in s.
Eigen::MatrixXd coupled_loop_monodromy(const CoupledLoopModel& m, double* hyperperiod = nullptr);

}  // namespace racsim::control
