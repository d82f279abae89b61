#include "racsim/analysis/force_loop.h"

#include <cmath>
#include <stdexcept>
#include <string>

namespace racsim::analysis {

namespace {
using cd = std::complex<double>;

// Φ = e^{AT} and Γ = A⁻¹(Φ − I)B of A = [0 1; −K/m −c/m], B = [0; 1/m], c = b + B_e:
// with α = c/(2m), ω₀² = K/m, ω_d = √(ω₀² − α²) (imaginary when over-damped),
//   e^{AT} = e^{−αT} [cos ω_dT + α s, s; −ω₀² s, cos ω_dT − α s],  s = sin(ω_d T)/ω_d.
struct Zoh {
  double P[2][2];  // Φ
  double G[2];     // Γ
};
Zoh zoh(const ForceLoop& f) {
  const double c = f.b + f.B_e, alpha = c / (2 * f.m), w02 = f.K_e / f.m, T = f.T;
  const cd wd = std::sqrt(cd(w02 - alpha * alpha));
  // sin(ω_d T)/ω_d → T as ω_d → 0 (critically damped): its series below a tiny |ω_d T|.
  const cd x = wd * T;
  const cd s = std::abs(x) < 1e-4 ? T * (1.0 - x * x / 6.0) : std::sin(x) / wd;
  const double co = std::cos(x).real(), sn = s.real(), e = std::exp(-alpha * T);
  Zoh z;
  z.P[0][0] = e * (co + alpha * sn);
  z.P[0][1] = e * sn;
  z.P[1][0] = -e * w02 * sn;
  z.P[1][1] = e * (co - alpha * sn);
  // A⁻¹ = [−c/K −m/K; 1 0]; (Φ − I)B = [Φ01; Φ11 − 1]/m.
  const double u0 = z.P[0][1] / f.m, u1 = (z.P[1][1] - 1) / f.m;
  z.G[0] = -(c / f.K_e) * u0 - (f.m / f.K_e) * u1;
  z.G[1] = u0;
  return z;
}

// G(z) = C (zI − Φ)⁻¹ Γ with C = [K_e, B_e]: the adjugate of the 2 x 2 over its determinant.
cd plant(const ForceLoop& f, const Zoh& h, cd z) {
  const cd det = (z - h.P[0][0]) * (z - h.P[1][1]) - h.P[0][1] * h.P[1][0];
  const cd x0 = ((z - h.P[1][1]) * h.G[0] + h.P[0][1] * h.G[1]) / det;
  const cd x1 = (h.P[1][0] * h.G[0] + (z - h.P[0][0]) * h.G[1]) / det;
  return f.K_e * x0 + f.B_e * x1;
}
// The sensor's Tustin low-pass H(z) (1 without one).
cd sensor(const ForceLoop& f, cd z) {
  if (f.cutoff == 0) return 1.0;
  const double wT2 = M_PI * f.cutoff * f.T, alpha = (1 - wT2) / (1 + wT2), beta = wT2 / (1 + wT2);
  return beta * (z + 1.0) / (z - alpha);
}
// The proportional path's loop per unit gain, P(z) = z^{−d} H(z) G(z), and the integral's,
// Q(z) = (T/2) (z + 1)/(z − 1) P(z).
cd proportional_path(const ForceLoop& f, const Zoh& h, cd z) { return std::pow(z, -f.delay) * sensor(f, z) * plant(f, h, z); }
cd integral_path(const ForceLoop& f, const Zoh& h, cd z) {
  return (f.T / 2) * (z + 1.0) / (z - 1.0) * proportional_path(f, h, z);
}

// The gain margin of a loop l(ω) per unit gain on the upper unit circle z = e^{jωT}: a closed-loop
// pole reaches the circle where 1 + k l = 0, i.e. where l is real and negative, at k = 1/|l|. The
// loop is stable for small k, so the critical gain is the least such k over (0, the Nyquist
// frequency]. The phase of l is unwrapped from ω → 0 on a log-spaced grid and every crossing of an
// odd multiple of π refined by bisection (the first crossing is not always the least gain: a
// low-pass can sink the resonance's crossing below a later one).
template <class Loop>
CriticalGain gain_margin(const ForceLoop& f, Loop&& l) {
  const int N = 200000;
  const double w_nyq = M_PI / f.T;
  auto phase_at = [&](double w) { return std::arg(l(w)); };
  auto band = [](double u) { return std::floor((u + M_PI) / (2 * M_PI)); };  // between odd multiples of π
  CriticalGain best{HUGE_VAL, 0.0};
  double w_prev = w_nyq * 1e-6, ph_prev = phase_at(w_prev), unwrapped_prev = ph_prev;
  for (int i = 1; i <= N; ++i) {
    const double w = w_nyq * std::pow(1e-6, 1.0 - static_cast<double>(i) / N) * (1 - 1e-9);  // log-spaced
    const double ph = phase_at(w);
    double d = ph - ph_prev;
    while (d > M_PI) d -= 2 * M_PI;
    while (d < -M_PI) d += 2 * M_PI;
    const double unwrapped = unwrapped_prev + d;
    if (band(unwrapped) != band(unwrapped_prev)) {
      // The odd multiple of π crossed, and a bisection on the unwrapped phase between w_prev and w.
      const bool falling = unwrapped < unwrapped_prev;
      const double target = (falling ? band(unwrapped_prev) : band(unwrapped)) * 2 * M_PI - M_PI;
      double lo = w_prev, hi = w;
      const double base = unwrapped_prev - ph_prev;  // the wrap offset at lo
      for (int k = 0; k < 200 && hi - lo > 1e-15 * hi; ++k) {
        const double mid = (lo + hi) / 2;
        double pm = phase_at(mid) + base;
        if (pm - unwrapped_prev > M_PI) pm -= 2 * M_PI;  // stay on lo's branch
        if (pm - unwrapped_prev < -M_PI) pm += 2 * M_PI;
        ((falling ? pm > target : pm < target) ? lo : hi) = mid;
      }
      const double ws = (lo + hi) / 2, k = 1.0 / std::abs(l(ws));
      if (k < best.gain) best = {k, ws};
    }
    w_prev = w, ph_prev = ph, unwrapped_prev = unwrapped;
  }
  return best;
}

void check(const ForceLoop& f) {
  if (!(f.m > 0 && f.K_e > 0 && f.T > 0 && f.b >= 0 && f.B_e >= 0 && f.delay >= 0))
    throw std::invalid_argument("force loop: needs m, K_e, T > 0, b, B_e >= 0 and delay >= 0");
  if (!(f.cutoff >= 0 && 2 * f.cutoff * f.T < 1))
    throw std::invalid_argument("force loop: needs the sensor's cutoff >= 0 and below 1/(2T)");
}
}  // namespace

std::complex<double> force_plant_zoh(const ForceLoop& f, std::complex<double> z) {
  check(f);
  return plant(f, zoh(f), z);
}

namespace {
enum class Path { proportional, integral };
cd path_at(const ForceLoop& f, const Zoh& h, Path p, cd z) {
  return p == Path::integral ? integral_path(f, h, z) : proportional_path(f, h, z);
}
// The critical gain k of the path `own` beside the other at its fixed gain g: 1 + k Own + g Other = 0
// on the unit circle, the gain margin of Own/(1 + g Other), provided the other loop alone is stable
// (else no k is: 0). With g = 0 the margin of Own itself (from ω → 0 the integral path's phase is
// the integrator's −π/2, H(1) G(1) = 1).
CriticalGain critical_gain(const ForceLoop& f, Path own, double g, const char* g_name) {
  check(f);
  if (!(g >= 0 && std::isfinite(g))) throw std::invalid_argument(std::string("force loop: needs ") + g_name + " >= 0");
  const Path other = own == Path::integral ? Path::proportional : Path::integral;
  if (g > 0 && !(g < critical_gain(f, other, 0, "").gain)) return {0.0, 0.0};
  const Zoh h = zoh(f);
  return gain_margin(f, [&](double w) {
    const cd z = std::polar(1.0, w * f.T);
    return path_at(f, h, own, z) / (1.0 + g * path_at(f, h, other, z));
  });
}
}  // namespace

CriticalGain critical_force_integral_gain(const ForceLoop& f, double Kf) {
  return critical_gain(f, Path::integral, Kf, "Kf");
}

CriticalGain critical_force_proportional_gain(const ForceLoop& f, double Ki) {
  return critical_gain(f, Path::proportional, Ki, "Ki");
}

}  // namespace racsim::analysis
