// The hand-written floor of `racsim run` on the embedded default scenario (floor_two_link.h):
// the rigid two-link arm (thesis (3.6.1)-(3.6.3)), Dormand–Prince 5(4) at the fixed step
// h = 0.5 ms with FSAL, Slotine–Li's controller (the coupled7 regressor W, the Tustin
// adaptation x̄_k = x̄_{k−1} + (P T/2)(g_k + g_{k−1}), g = Wᵀy, feedback K1 y), both tasks at
// 2 ms with a one-sample delay, m2 doubled at t = 2 s, and the metrics of SPEC 6 at every
// instant. Plain doubles, no racsim code, no Eigen, no allocation.
//
// It computes what racsim computes, in the same order of operations (so the same bits), and
// leaves out only what cannot change a finite result: terms that are exactly 0 (no friction
// tanh, no disturbance, noise of amplitude 0, rho = 0, saturation at infinity, the regressor's
// zero entries), multiplications by 1 and divisions by 1 (the adaptation's leak is 0).
#include "floor_two_link.h"

#include <algorithm>
#include <cmath>

namespace floor2 {

namespace {

// The scenario (scenarios/thesis/ch3_slotine_single_zero.yaml).
constexpr double kM1 = 15.91, kM2 = 11.36, kL1 = 0.432, kL2 = 0.432, kD1 = 10.8, kD2 = 3.2, kG0 = 9.81;
constexpr double kH = 0.0005;            // integrator step, s
constexpr long kTicks = 20000;           // 10 s
constexpr long kEventTick = 4000;        // t = 2 s: m2 *= 2
constexpr long kPeriod = 4;              // both tasks: 2 ms
constexpr double kLambda = 20;           // Λ = 20 I
constexpr double kK1a = 360, kK1b = 105;  // feedback K1
constexpr double kT = 0.002;             // the adaptation's period, s
constexpr double kP = 20;                // adaptation gain P
constexpr double kEmax = 3.141592653589793, kXbarMax = 1e4;  // divergence limits (SPEC 6 defaults)
constexpr double kDriftStart = 10 * (1.0 - 0.25);           // the last quarter of the run

struct Plant {
  double x1, x2, x3, x4, x5, x6, x7;
  explicit Plant(double m2) {
    x1 = kL2 * kL2 * m2;
    x2 = kL1 * kL2 * m2;
    x3 = kL1 * kL1 * (kM1 + m2);
    x4 = kD1;
    x5 = kD2;
    x6 = m2 * kL2 * kG0;
    x7 = (kM1 + m2) * kL1 * kG0;
  }
  // (q1'', q2'') of the state s = (q1, q2, q1', q2') under the input (u1, u2).
  void accel(const double* s, double u1, double u2, double* out) const {
    const double q1 = s[0], q2 = s[1], qd1 = s[2], qd2 = s[3];
    double s1, c1, s2, c2;
    sincos_(q1, s1, c1);
    sincos_(q2, s2, c2);
    const double c12 = c1 * c2 - s1 * s2;
    const double m11 = x1 + 2 * x2 * c2 + x3, m12 = x1 + x2 * c2, m22 = x1;
    const double h = x2 * s2;
    const double g2 = x6 * c12;
    const double rhs1 = u1 + h * qd2 * qd1 + h * (qd1 + qd2) * qd2 - x4 * qd1 - (g2 + x7 * c1);
    const double rhs2 = u2 - h * qd1 * qd1 - x5 * qd2 - g2;
    const double det = m11 * m22 - m12 * m12;
    out[0] = (m22 * rhs1 - m12 * rhs2) / det;
    out[1] = (m11 * rhs2 - m12 * rhs1) / det;
  }
  static void sincos_(double a, double& s, double& c) {
    s = std::sin(a);  // GCC makes the pair one sincos call
    c = std::cos(a);
  }
};

// x' = f(x) for the state (q, q'): k = (q1', q2', q1'', q2'').
inline void deriv(const Plant& p, const double* x, double u1, double u2, double* k) {
  k[0] = x[2];
  k[1] = x[3];
  p.accel(x, u1, u2, k + 2);
}

}  // namespace

Result run() {
  // Dormand–Prince 5(4) (Dormand & Prince 1980), transcribed again on purpose, not taken from
  // sim/integrator.h: the floor shares no code with racsim, and the bit-equal metrics check both.
  constexpr double a21 = 1.0 / 5;
  constexpr double a31 = 3.0 / 40, a32 = 9.0 / 40;
  constexpr double a41 = 44.0 / 45, a42 = -56.0 / 15, a43 = 32.0 / 9;
  constexpr double a51 = 19372.0 / 6561, a52 = -25360.0 / 2187, a53 = 64448.0 / 6561, a54 = -212.0 / 729;
  constexpr double a61 = 9017.0 / 3168, a62 = -355.0 / 33, a63 = 46732.0 / 5247, a64 = 49.0 / 176,
                   a65 = -5103.0 / 18656;
  constexpr double b1 = 35.0 / 384, b3 = 500.0 / 1113, b4 = 125.0 / 192, b5 = -2187.0 / 6784, b6 = 11.0 / 84;
  constexpr double e1 = 71.0 / 57600, e3 = -71.0 / 16695, e4 = 71.0 / 1920, e5 = -17253.0 / 339200,
                   e6 = 22.0 / 525, e7 = -1.0 / 40;
  const double h = kH;
  const double half_cT = kP * (kT / 2);

  Plant plant(kM2);
  double x[4] = {1.0, 1.0, 0.0, 0.0};  // q(0) = r(0), at rest
  double k1[4] = {}, k2[4], k3[4], k4[4], k5[4], k6[4], k7[4], xs[4];
  bool k1_valid = false;

  double xbar[7] = {0, 0, 0, 0, 0, 0, 0}, g_prev[7] = {0, 0, 0, 0, 0, 0, 0};
  double ff_last[2] = {0, 0}, fb_last[2] = {0, 0};  // the outputs of the last sample (one-sample delay)
  double u1 = 0, u2 = 0, xbar_norm = 0;

  // Metrics (sim/metrics.h), settle_time 0.
  double max_e[2] = {0, 0}, sum_e2[2] = {0, 0}, int_e2[2] = {0, 0}, last_e2[2] = {0, 0};
  double max_u[2] = {0, 0}, sum_u2[2] = {0, 0}, int_u2[2] = {0, 0}, last_u2[2] = {0, 0};
  double sum_du2[2] = {0, 0}, last_u[2] = {0, 0};
  double last_t = 0, first_t = 0, peak = 0, max_err = 0;
  double st = 0, sx = 0, stt = 0, stx = 0;
  long n_all = 0, n_d = 0, samples = 0, steps = 0;
  bool diverged = false;

  for (long n = 0;; ++n) {
    const double t = static_cast<double>(n) * h;
    if (n == kEventTick) {
      plant = Plant(kM2 * 2);
      k1_valid = false;
    }
    // The reference r_i = cos(ω_i t), r_i' and r_i''.
    const double th1 = 5 * t, th2 = 3 * t;
    const double cr1 = std::cos(th1), sr1 = std::sin(th1), cr2 = std::cos(th2), sr2 = std::sin(th2);
    const double r1 = cr1, r2 = cr2;
    if (n % kPeriod == 0) {  // both tasks sample
      const long k = n / kPeriod;
      const double q1 = x[0], q2 = x[1], qd1 = x[2], qd2 = x[3];
      // As racsim sums the cosine terms: r = 0 + (a + b cos), r' = 0 − b ω sin, r'' = 0 − b ω² cos.
      const double rd1 = 0.0 - 5.0 * sr1, rd2 = 0.0 - 3.0 * sr2, rdd1 = 0.0 - 25.0 * cr1, rdd2 = 0.0 - 9.0 * cr2;
      const double e_1 = r1 - q1, e_2 = r2 - q2, ed1 = rd1 - qd1, ed2 = rd2 - qd2;
      const double y1 = ed1 + kLambda * e_1, y2 = ed2 + kLambda * e_2;
      const double v1 = rd1 + kLambda * e_1, v2 = rd2 + kLambda * e_2;    // σ'
      const double a1 = rdd1 + kLambda * ed1, a2 = rdd2 + kLambda * ed2;  // σ'' (ρ = 0)
      // W (thesis (3.6.10)-(3.6.11)): rows w0, w1; the other entries are 0.
      const double c2 = std::cos(q2), s2 = std::sin(q2), c12 = std::cos(q1 + q2), c1 = std::cos(q1);
      const double w00 = a1 + a2, w01 = c2 * (2 * a1 + a2) - s2 * (qd2 * v1 + qd1 * v2 + qd2 * v2), w02 = a1,
                   w03 = v1, w05 = 10 * c12, w06 = 20 * c1;
      const double w10 = a1 + a2, w11 = c2 * a1 + s2 * qd1 * v1, w14 = v2, w15 = 10 * c12;
      const double g[7] = {w00 * y1 + w10 * y2, w01 * y1 + w11 * y2, w02 * y1, w03 * y1, w14 * y2,
                           w05 * y1 + w15 * y2, w06 * y1};
      for (int i = 0; i < 7; ++i) {
        xbar[i] = xbar[i] + half_cT * (g[i] + g_prev[i]);
        g_prev[i] = g[i];
      }
      const double ff1 = w00 * xbar[0] + w01 * xbar[1] + w02 * xbar[2] + w03 * xbar[3] + w05 * xbar[5] + w06 * xbar[6];
      const double ff2 = w10 * xbar[0] + w11 * xbar[1] + w14 * xbar[4] + w15 * xbar[5];
      const double fb1 = kK1a * y1, fb2 = kK1b * y2;
      // The held outputs: the last sample's (0 before the first one took effect).
      const double hf1 = k >= 1 ? ff_last[0] : 0.0, hf2 = k >= 1 ? ff_last[1] : 0.0;
      const double hb1 = k >= 1 ? fb_last[0] : 0.0, hb2 = k >= 1 ? fb_last[1] : 0.0;
      ff_last[0] = ff1, ff_last[1] = ff2, fb_last[0] = fb1, fb_last[1] = fb2;
      u1 = hf1 + hb1;
      u2 = hf2 + hb2;
      // ‖x̄‖ in the order of Eigen's SSE2 reduction (two lanes, then the odd one).
      const double sq[7] = {xbar[0] * xbar[0], xbar[1] * xbar[1], xbar[2] * xbar[2], xbar[3] * xbar[3],
                            xbar[4] * xbar[4], xbar[5] * xbar[5], xbar[6] * xbar[6]};
      xbar_norm = std::sqrt(((sq[0] + sq[2]) + sq[4]) + ((sq[1] + sq[3]) + sq[5]) + sq[6]);
      ++samples;
      k1_valid = false;
    }
    // The errors on the true state, the divergence test, the metrics.
    const double e[2] = {r1 - x[0], r2 - x[1]};
    if (!(std::abs(e[0]) <= kEmax && std::abs(e[1]) <= kEmax && xbar_norm <= kXbarMax && std::isfinite(x[2]) &&
          std::isfinite(x[3]))) {
      diverged = true;
      break;
    }
    const double u[2] = {u1, u2};
    ++n_all;
    const double dt = n_all > 1 ? t - last_t : 0.0;
    for (int i = 0; i < 2; ++i) {
      const double e2 = e[i] * e[i];
      max_e[i] = std::max(max_e[i], std::abs(e[i]));
      sum_e2[i] += e2;
      if (n_all > 1) int_e2[i] += 0.5 * (last_e2[i] + e2) * dt;
      last_e2[i] = e2;
      const double u_2 = u[i] * u[i];
      max_u[i] = std::max(max_u[i], std::abs(u[i]));
      sum_u2[i] += u_2;
      if (t > 0) int_u2[i] += last_u2[i] * (t - last_t);
      last_u2[i] = u_2;
      if (n_all > 1) sum_du2[i] += (u[i] - last_u[i]) * (u[i] - last_u[i]);
      last_u[i] = u[i];
    }
    if (n_all == 1) first_t = t;
    last_t = t;
    peak = std::max(peak, xbar_norm);
    if (t >= kDriftStart) {
      const double tt = t - kDriftStart;
      st += tt;
      sx += xbar_norm;
      stt += tt * tt;
      stx += tt * xbar_norm;
      ++n_d;
    }
    if (n == kTicks) break;

    // One Dormand–Prince step of h with the input held.
    if (!k1_valid) deriv(plant, x, u1, u2, k1);
    for (int i = 0; i < 4; ++i) xs[i] = x[i] + h * (a21 * k1[i]);
    deriv(plant, xs, u1, u2, k2);
    for (int i = 0; i < 4; ++i) xs[i] = x[i] + h * (a31 * k1[i] + a32 * k2[i]);
    deriv(plant, xs, u1, u2, k3);
    for (int i = 0; i < 4; ++i) xs[i] = x[i] + h * (a41 * k1[i] + a42 * k2[i] + a43 * k3[i]);
    deriv(plant, xs, u1, u2, k4);
    for (int i = 0; i < 4; ++i) xs[i] = x[i] + h * (a51 * k1[i] + a52 * k2[i] + a53 * k3[i] + a54 * k4[i]);
    deriv(plant, xs, u1, u2, k5);
    for (int i = 0; i < 4; ++i)
      xs[i] = x[i] + h * (a61 * k1[i] + a62 * k2[i] + a63 * k3[i] + a64 * k4[i] + a65 * k5[i]);
    deriv(plant, xs, u1, u2, k6);
    for (int i = 0; i < 4; ++i) x[i] = x[i] + h * (b1 * k1[i] + b3 * k3[i] + b4 * k4[i] + b5 * k5[i] + b6 * k6[i]);
    deriv(plant, x, u1, u2, k7);
    double err = 0;
    for (int i = 0; i < 4; ++i) {
      const double ei = h * (e1 * k1[i] + e3 * k3[i] + e4 * k4[i] + e5 * k5[i] + e6 * k6[i] + e7 * k7[i]);
      err = std::max(err, std::abs(ei));
      k1[i] = k7[i];
    }
    k1_valid = true;
    if (!(err <= max_err)) max_err = err;
    ++steps;
  }

  Result r{};
  for (int i = 0; i < 2; ++i) {
    r.max_abs_e[i] = max_e[i];
    r.rms_e[i] = std::sqrt(sum_e2[i] / static_cast<double>(n_all));
    r.max_abs_u[i] = max_u[i];
    r.rms_u[i] = std::sqrt(sum_u2[i] / static_cast<double>(n_all));
    r.int_e2[i] = int_e2[i];
    r.int_u2[i] = int_u2[i];
    r.hf_u[i] = last_t > first_t ? sum_du2[i] / (last_t - first_t) : 0.0;
  }
  r.peak_xbar_norm = peak;
  r.max_integrator_error = max_err;
  const double nd = static_cast<double>(n_d), den = nd * stt - st * st;
  r.drift = (n_d >= 2 && den > 0) ? (nd * stx - st * sx) / den : 0.0;
  r.saturated = 0;  // saturation at infinity clips nothing
  r.steps = steps;
  r.samples = samples;
  r.diverged = diverged;
  return r;
}

}  // namespace floor2
