#pragma once
// Fixed-step explicit integrators for x' = f(t, x) with the input held over
// the step (the controller never runs inside a step).
//
//   rk4   classic 4th-order Runge–Kutta, 4 evaluations per step
//   rk45_adaptive  Dormand–Prince 5(4) with error control inside each step:
//         sub-steps chosen so that every component's local error estimate
//         stays below atol + rtol |x_i|, landing exactly on t + h (for stiff
//         corners such as the flexible arm's friction, time constant ~2 µs).
//         The step's reported error is the largest accepted sub-step's.
//   rk45  Dormand–Prince 5(4): the 5th-order solution is propagated; the
//         embedded 4th-order one gives the local error estimate
//         err = ‖x5 − x4‖∞ (same units as the state), reported per step.
//         FSAL: the last stage is the next step's first when nothing changed
//         at the instant in between (call invalidate() when the input or the
//         plant parameters change).
//
// Coefficients: Dormand & Prince, J. Comp. Appl. Math. 6 (1980) 19–26.
//
// Event location (step_located, docs/contact.md): for a right-hand side that switches where a
// function s(x) changes sign (a contact: s > 0 free, s ≤ 0 touching), each piece of a step is
// integrated with the side of its start held (hold(true) free, hold(false) touching: the
// right-hand side of that side, smoothly extended past s = 0, so that no stage sees the switch);
// a step whose end lies on the other side of s = 0 is redone in pieces: the crossing's fraction
// θ of the step is found by the Illinois method (regula falsi that halves the stale end's
// value), each trial a single step of θ h from the step's start; the step then goes on from the
// crossing (just past it) with the other side held, to t + h, where further crossings are
// located the same way. Each piece is one step of the method on a smooth right-hand side, so the
// order of the method holds across the switch. The step still ends exactly at t + h: the
// instants (SPEC 8) never move. The side is released at the step's end.

#include <algorithm>
#include <cmath>
#include <string>

namespace racsim::sim {

enum class Method { rk4, rk45, rk45_adaptive };

inline Method method_from_name(const std::string& n) {
  return n == "rk4" ? Method::rk4 : n == "rk45_adaptive" ? Method::rk45_adaptive : Method::rk45;
}
inline const char* method_name(Method m) {
  return m == Method::rk4 ? "rk4" : m == Method::rk45_adaptive ? "rk45_adaptive" : "rk45";
}

template <class State>
class Stepper {
 public:
  explicit Stepper(Method m, double rtol = 1e-8, double atol = 1e-10) : method_(m), rtol_(rtol), atol_(atol) {}
  /// Sub-steps taken by rk45_adaptive so far (1 per step for the fixed methods).
  long substeps() const { return substeps_; }

  /// Force the next step to evaluate its first stage afresh.
  void invalidate() { k1_valid_ = false; }
  /// The right-hand side changed by a known amount at the state of the next first stage (an
  /// input change on a plant affine in its input): g(k1) adds it to the stage kept (FSAL).
  template <class G>
  void adjust_first_stage(G&& g) {
    if (k1_valid_) g(k1_);
  }

  /// Advances x from t to t + h as step() does, locating the crossings of s(x) = 0 inside it (the
  /// header); hold(1) holds the free side, hold(0) the other, hold(−1) releases it. rk45_adaptive
  /// is not split: its error control takes the switch (docs/contact.md).
  template <class F, class S, class Hold>
  double step_located(F&& f, S&& s, Hold&& hold, double t, State& x, double h) {
    if (method_ == Method::rk45_adaptive) return step_adaptive(f, t, x, h);
    struct Release {  // the side is held inside this step only
      Hold& hold;
      ~Release() { hold(-1); }
    } release{hold};
    double err = 0, tau = t;
    const double t_end = t + h;
    for (int crossing = 0;; ++crossing) {
      const double H = crossing == 0 ? h : t_end - tau;  // h itself while nothing crossed: step()'s bits
      const State x0 = x;
      const bool free0 = s(x0) > 0;
      hold(free0 ? 1 : 0);
      if (method_ == Method::rk45 && !k1_valid_) {
        k1_ = f(tau, x0);
        k1_valid_ = true;
      }
      const State k10 = k1_;
      const bool k1v = k1_valid_;
      const double e_full = fixed_step(f, tau, x, H);
      double sb = s(x);
      if ((sb > 0) == free0 || crossing >= kMaxCrossings) return std::max(err, e_full);
      // The bracket [a, b] of the step's fraction: a on the start's side, b past the crossing.
      double a = 0, b = 1, sa = s(x0);
      State xb = x;
      double err_b = e_full;
      int stale = 0;  // the end that moved last: 1 b, −1 a (Illinois halves the other's value)
      for (int it = 0; it < 60 && b - a > 4e-16; ++it) {
        double c = b - sb * (b - a) / (sb - sa);
        if (!(c > a && c < b)) c = (a + b) / 2;
        State xc = x0;
        k1_ = k10;
        k1_valid_ = k1v;
        const double ec = fixed_step(f, tau, xc, c * H);
        const double sc = s(xc);
        if ((sc > 0) == free0) {
          a = c, sa = sc;
          if (stale < 0) sb /= 2;
          stale = -1;
        } else {
          b = c, sb = sc, xb = xc, err_b = ec;
          if (stale > 0) sa /= 2;
          stale = 1;
          if (sc == 0) break;
        }
      }
      // The step to the crossing is the trial that ended at b; the step goes on from there.
      x = xb;
      err = std::max(err, err_b);
      tau += b * H;
      k1_valid_ = false;  // the stage kept may be another trial's
      ++crossings_;
      if (!(tau < t_end)) return err;
    }
  }
  /// Crossings step_located found so far.
  long crossings() const { return crossings_; }

  /// Advances x from t to t + h. Returns the local error estimate (0 for rk4).
  template <class F>
  double step(F&& f, double t, State& x, double h) {
    if (method_ == Method::rk45_adaptive) return step_adaptive(f, t, x, h);
    ++substeps_;
    return method_ == Method::rk4 ? step_rk4(f, t, x, h) : step_dp45(f, t, x, h);
  }

 private:
  static constexpr int kMaxCrossings = 16;  // per step: more are left to the error of the last piece

  template <class F>
  double fixed_step(F& f, double t, State& x, double h) {
    ++substeps_;
    return method_ == Method::rk4 ? step_rk4(f, t, x, h) : step_dp45(f, t, x, h);
  }

  template <class F>
  double step_rk4(F& f, double t, State& x, double h) {
    const State k1 = f(t, x);
    const State k2 = f(t + h / 2, State(x + (h / 2) * k1));
    const State k3 = f(t + h / 2, State(x + (h / 2) * k2));
    const State k4 = f(t + h, State(x + h * k3));
    x += (h / 6) * (k1 + 2 * k2 + 2 * k3 + k4);
    return 0.0;
  }

  template <class F>
  double step_dp45(F& f, double t, State& x, double h) {
    constexpr double a21 = 1.0 / 5;
    constexpr double a31 = 3.0 / 40, a32 = 9.0 / 40;
    constexpr double a41 = 44.0 / 45, a42 = -56.0 / 15, a43 = 32.0 / 9;
    constexpr double a51 = 19372.0 / 6561, a52 = -25360.0 / 2187, a53 = 64448.0 / 6561, a54 = -212.0 / 729;
    constexpr double a61 = 9017.0 / 3168, a62 = -355.0 / 33, a63 = 46732.0 / 5247, a64 = 49.0 / 176,
                     a65 = -5103.0 / 18656;
    constexpr double b1 = 35.0 / 384, b3 = 500.0 / 1113, b4 = 125.0 / 192, b5 = -2187.0 / 6784, b6 = 11.0 / 84;
    // e_i = b_i − b*_i (5th minus embedded 4th order weights).
    constexpr double e1 = 71.0 / 57600, e3 = -71.0 / 16695, e4 = 71.0 / 1920, e5 = -17253.0 / 339200,
                     e6 = 22.0 / 525, e7 = -1.0 / 40;
    if (h != stage_h_) {  // the stages' time offsets, once per step size (no divisions per step)
      stage_h_ = h;
      c2h_ = h / 5, c3h_ = 3 * h / 10, c4h_ = 4 * h / 5, c5h_ = 8 * h / 9;
    }
    if (!k1_valid_) k1_ = f(t, x);
    const State& k1 = k1_;
    const State k2 = f(t + c2h_, State(x + h * (a21 * k1)));
    const State k3 = f(t + c3h_, State(x + h * (a31 * k1 + a32 * k2)));
    const State k4 = f(t + c4h_, State(x + h * (a41 * k1 + a42 * k2 + a43 * k3)));
    const State k5 = f(t + c5h_, State(x + h * (a51 * k1 + a52 * k2 + a53 * k3 + a54 * k4)));
    const State k6 = f(t + h, State(x + h * (a61 * k1 + a62 * k2 + a63 * k3 + a64 * k4 + a65 * k5)));
    const State x5 = x + h * (b1 * k1 + b3 * k3 + b4 * k4 + b5 * k5 + b6 * k6);
    const State k7 = f(t + h, x5);
    const State err = h * (e1 * k1 + e3 * k3 + e4 * k4 + e5 * k5 + e6 * k6 + e7 * k7);
    last_err_ = err;
    x = x5;
    k1_ = k7;
    k1_valid_ = true;
    return err.cwiseAbs().maxCoeff();
  }

  // Sub-steps from t to exactly t + H with step-size control (the last
  // accepted size carries over to the next call).
  template <class F>
  double step_adaptive(F& f, double t, State& x, double H) {
    const double t_end = t + H;
    double worst = 0;
    double tau = t;
    if (!(h_ > 0) || h_ > H) h_ = H;
    double forced = 0;  // > 0: the error control gave up in this step
    for (int guard = 0; tau < t_end && guard < 100000000; ++guard) {
      // A discontinuous right-hand side (Coulomb friction sticking) can make the error control
      // chatter at the smallest step: after 10^4 tries in one step, the rest goes in 100 parts.
      if (guard == 10000) forced = (t_end - tau) / 100;
      double h = std::min(forced > 0 ? forced : h_, t_end - tau);
      const bool last = h >= t_end - tau;
      State trial = x;
      const bool keep_k1 = k1_valid_;
      const State k1_saved = k1_;
      const double est = step_dp45_raw(f, tau, trial, h);
      // Scaled error: max_i |e_i| / (atol + rtol |x_i|).
      const double ratio = err_ratio_;
      if (ratio <= 1.0 || h <= 1e-15 * (1 + std::abs(tau)) || forced > 0) {
        x = trial;
        tau = last ? t_end : tau + h;
        worst = std::max(worst, est);
        ++substeps_;
        const double grow = ratio > 0 ? 0.9 * std::pow(ratio, -0.2) : 5.0;
        if (!last) h_ = h * std::min(5.0, std::max(0.2, grow));
        else h_ = std::max(h_, h * std::min(5.0, std::max(0.2, grow)));
      } else {
        k1_ = k1_saved;
        k1_valid_ = keep_k1;
        h_ = h * std::max(0.1, 0.9 * std::pow(ratio, -0.2));
      }
    }
    return worst;
  }

  template <class F>
  double step_dp45_raw(F& f, double t, State& x, double h) {
    const State x0 = x;
    const double est = step_dp45(f, t, x, h);
    err_ratio_ = 0;
    for (int i = 0; i < x.size(); ++i) {
      const double scale = atol_ + rtol_ * std::max(std::abs(x0(i)), std::abs(x(i)));
      err_ratio_ = std::max(err_ratio_, std::abs(last_err_(i)) / scale);
    }
    return est;
  }

  Method method_;
  double rtol_, atol_;
  State k1_;
  State last_err_;
  bool k1_valid_ = false;
  double h_ = 0, err_ratio_ = 0;
  double stage_h_ = 0, c2h_ = 0, c3h_ = 0, c4h_ = 0, c5h_ = 0;  // h and h/5, 3h/10, 4h/5, 8h/9
  long substeps_ = 0;
  long crossings_ = 0;
};

}  // namespace racsim::sim
