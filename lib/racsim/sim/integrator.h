#pragma once
// Fixed-step explicit integrators for x' = f(t, x) with the input held over
// the step (the controller never runs inside a step).
//
//   rk4   classic 4th-order Runge–Kutta, 4 evaluations per step
//   rk45  Dormand–Prince 5(4): the 5th-order solution is propagated; the
//         embedded 4th-order one gives the local error estimate
//         err = ‖x5 − x4‖∞ (same units as the state), reported per step.
//         FSAL: the last stage is the next step's first when nothing changed
//         at the instant in between (call invalidate() when the input or the
//         plant parameters change).
//
// Coefficients: Dormand & Prince, J. Comp. Appl. Math. 6 (1980) 19–26.

#include <string>

namespace racsim::sim {

enum class Method { rk4, rk45 };

inline Method method_from_name(const std::string& n) { return n == "rk4" ? Method::rk4 : Method::rk45; }
inline const char* method_name(Method m) { return m == Method::rk4 ? "rk4" : "rk45"; }

template <class State>
class Stepper {
 public:
  explicit Stepper(Method m) : method_(m) {}

  /// Force the next step to evaluate its first stage afresh.
  void invalidate() { k1_valid_ = false; }

  /// Advances x from t to t + h. Returns the local error estimate (0 for rk4).
  template <class F>
  double step(F&& f, double t, State& x, double h) {
    return method_ == Method::rk4 ? step_rk4(f, t, x, h) : step_dp45(f, t, x, h);
  }

 private:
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
    if (!k1_valid_) k1_ = f(t, x);
    const State& k1 = k1_;
    const State k2 = f(t + h / 5, State(x + h * (a21 * k1)));
    const State k3 = f(t + 3 * h / 10, State(x + h * (a31 * k1 + a32 * k2)));
    const State k4 = f(t + 4 * h / 5, State(x + h * (a41 * k1 + a42 * k2 + a43 * k3)));
    const State k5 = f(t + 8 * h / 9, State(x + h * (a51 * k1 + a52 * k2 + a53 * k3 + a54 * k4)));
    const State k6 = f(t + h, State(x + h * (a61 * k1 + a62 * k2 + a63 * k3 + a64 * k4 + a65 * k5)));
    const State x5 = x + h * (b1 * k1 + b3 * k3 + b4 * k4 + b5 * k5 + b6 * k6);
    const State k7 = f(t + h, x5);
    const State err = h * (e1 * k1 + e3 * k3 + e4 * k4 + e5 * k5 + e6 * k6 + e7 * k7);
    x = x5;
    k1_ = k7;
    k1_valid_ = true;
    return err.cwiseAbs().maxCoeff();
  }

  Method method_;
  State k1_;
  bool k1_valid_ = false;
};

}  // namespace racsim::sim
