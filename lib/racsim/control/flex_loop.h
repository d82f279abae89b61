#pragma once
// The flexibility loop of one joint in discrete time, with the link held
// fixed (the design report's check, issue 5 / (6.5.6)):
//   plant   N Ja v'' + N Ba v' + N⁻¹ Kc v = u      (friction left out: it is a
//           saturating nonlinearity, flat while the actuator moves)
//           sampled exactly with ZOH at T (u held over each period)
//   control w_k = K_cv v'_k + K_cp v_k,  h_k = Tustin[P6/(s + P6)] w,  uc_k = −h_k,
//           applied d samples later (the task's delay) and held.
// Reports the closed loop's spectral radius (stable when < 1) and the
// crossover and phase margin of the sampled open loop
//   L(e^{jωT}) = H2(e^{jωT}) [K_cp G_v + K_cv G_v'](e^{jωT}) e^{−jωTd}.

#include <complex>

namespace racsim::control {

struct FlexLoopReport {
  double spectral_radius = 0;  ///< of the closed loop, < 1 for stability
  std::complex<double> dominant;  ///< the closed-loop eigenvalue of largest modulus (upper half plane)
  double dominant_frequency = 0;  ///< rad/s, |arg dominant| / T (below the Nyquist frequency π/T)
  double crossover = 0;        ///< rad/s, first |L| = 1 (0 if none below Nyquist)
  double phase_margin = 0;     ///< degrees at the crossover (+inf if none)
  bool stable() const { return spectral_radius < 1.0; }
};

FlexLoopReport analyze_flex_loop(double NJa, double NBa, double Kc_over_N, double Kcv, double Kcp, double P6, double T,
                                 int delay);

}  // namespace racsim::control
