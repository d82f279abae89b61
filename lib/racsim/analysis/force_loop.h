#pragma once
// The force loop of one direction against a compliant surface, in closed form (docs/contact.md):
// a mass m with damping b pressed on a spring-damper (K_e, B_e), its contact force
// F = K_e x + B_e x' measured at the controller's samples and fed to the force block's integral
// action (control/force_blocks.h) with the sampled-data semantics of SPEC 8:
//
//   plant      m x'' + (b + B_e) x' + K_e x = u,   G(s) = F/u = (B_e s + K_e)/(m s² + (b + B_e) s + K_e)
//   hold       u held over each period T (zero-order hold): G(z) = C (zI − Φ)⁻¹ Γ, Φ = e^{AT}, Γ = ∫₀ᵀ e^{Aτ} dτ B
//   control    u_k = F_d + Kf e_k + Ki I_k,  I_k = I_{k−1} + (T/2)(e_k + e_{k−1}),  e_k = F_d − F_k
//   delay      the output of sample k applied d periods later (task delay_samples + the sensor's)
//   sensor     F_k read through the F/T sensor's first-order low-pass at T (sim/ft_sensor.h), if any:
//              H(z) = β (z + 1)/(z − α), α = (1 − ω_c T/2)/(1 + ω_c T/2), β = (ω_c T/2)/(1 + ω_c T/2)
//
// The loop gain is L(z) = Ki (T/2) (z + 1)/(z − 1) z^{−d} H(z) G(z) (H = 1 without a filter).
// Stable for small Ki (the loop's only open-loop pole on the unit circle is the integrator's, which
// a small gain pulls inside), it loses
// stability at the least gain that puts L(e^{jωT}) on −1: over the phase crossovers ω (arg L = −π
// mod 2π) below the Nyquist frequency, Ki* = min 1/|L(e^{jωT})|_{Ki=1}, the gain margin.
// Φ and Γ are written in closed form (under-, critically and over-damped alike, through complex
// arithmetic), so nothing here simulates.

#include <complex>

namespace racsim::analysis {

struct ForceLoop {
  double m = 1;    ///< kg: the mass the force direction moves (an arm's: its task-space inertia)
  double b = 0;    ///< N·s/m: the arm's own damping in that direction
  double K_e = 0;  ///< N/m: the surface's stiffness (> 0)
  double B_e = 0;  ///< N·s/m: the surface's damping
  double T = 0;    ///< s: the force loop's period (> 0)
  int delay = 1;   ///< samples between a sample and the period its output is applied in
  double cutoff = 0;  ///< Hz: the sensor's low-pass at T (0: none), below 1/(2T)
};

/// G(z) of the loop's plant at the complex z (zero-order hold at T).
std::complex<double> force_plant_zoh(const ForceLoop& f, std::complex<double> z);
/// A critical gain (Ki* in 1/s, Kf* in 1) and the frequency ω* (rad/s) at which the loop oscillates
/// there; +inf when the phase never reaches −π below the Nyquist frequency.
struct CriticalGain {
  double gain = 0;
  double omega = 0;
};
/// With a proportional gain Kf beside the integral (u = F_d + Kf e + Ki I, the force block's Kf):
/// the least Ki at which 1 + Kf P + Ki Q has a root on the unit circle, P = z^{−d} H G and
/// Q = (T/2)(z + 1)/(z − 1) P; 0 when Kf alone already destabilizes the loop.
CriticalGain critical_force_integral_gain(const ForceLoop& f, double Kf = 0);
/// Kf* beside a fixed integral gain Ki (Ki = 0: the proportional loop alone, the gain margin of P):
/// the least Kf at which 1 + Kf P + Ki Q has a root on the unit circle; 0 when Ki alone already
/// destabilizes the loop.
CriticalGain critical_force_proportional_gain(const ForceLoop& f, double Ki = 0);

}  // namespace racsim::analysis
