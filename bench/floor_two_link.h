#pragma once
// The floor of the two-link default run (bench/floor_two_link.cpp): the embedded default scenario
// (thesis ch. 3, Slotine–Li, single timing, scenarios/thesis/ch3_slotine_single_zero.yaml)
// written out by hand, with no racsim code and no Eigen: what the run costs with nothing but
// its arithmetic. bench/bench_floor.cpp checks that its metrics are racsim's, bit for bit.

namespace floor2 {

/// The metrics of SPEC 6, in racsim's table order (sim/metrics.h), and the run's counts.
struct Result {
  double max_abs_e[2], rms_e[2], max_abs_u[2];
  double peak_xbar_norm, max_integrator_error, drift, saturated;
  double rms_u[2], int_e2[2], int_u2[2], hf_u[2];
  long steps, samples;
  bool diverged;
};

/// One 10-s run of the default scenario.
Result run();

}  // namespace floor2
