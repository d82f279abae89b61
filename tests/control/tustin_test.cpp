// Tustin filter c/(s + b) against analytic responses.
#include <gtest/gtest.h>

#include <cmath>
#include <complex>

#include "racsim/control/tustin.h"
#include "racsim/core/types.h"

namespace racsim::control {
namespace {

using V1 = Eigen::Matrix<double, 1, 1>;
V1 v1(double x) { return V1::Constant(x); }

TEST(Tustin, IntegratorOfARampIsExact) {
  // b = 0: trapezoid rule, exact for a linear input: x(t) = x0 + c t²/2 for u = t.
  const double T = 0.002, c = 3.0, x0 = 0.7;
  TustinFilter<V1> f(v1(c), v1(0), T, v1(x0));
  for (int k = 0; k <= 500; ++k) {
    const double t = k * T;
    const double x = f.update(v1(t))(0);
    EXPECT_NEAR(x, x0 + c * t * t / 2, 1e-12) << k;
  }
}

TEST(Tustin, StartsAtRestWithTheFirstSampleHalfWeighted) {
  // x_0 = ((1 − bT/2) x0 + cT/2 u_0)/(1 + bT/2): previous input 0 (SPEC 8).
  const double T = 0.01, b = 4, c = 2;
  TustinFilter<V1> f(v1(c), v1(b), T, v1(1.5));
  EXPECT_DOUBLE_EQ(f.update(v1(10))(0), ((1 - b * T / 2) * 1.5 + c * T / 2 * 10) / (1 + b * T / 2));
}

TEST(Tustin, SettledFilterStaysAtItsDcResponse) {
  // After settle_at(u) the filter is where feeding u for ever leaves it: x = (c/b) u, unchanged by
  // further samples of u (prestart of the flexibility compensator's H2).
  const double T = 0.001, b = 300, c = 300;
  TustinFilter<V1> f(v1(c), v1(b), T, v1(0));
  f.settle_at(v1(-3.5));
  for (int k = 0; k < 5; ++k) EXPECT_NEAR(f.update(v1(-3.5))(0), -3.5, 1e-13) << k;
  // ... and from there it responds to a step like the filter started at rest, shifted.
  TustinFilter<V1> rest(v1(c), v1(b), T, v1(0));
  f.settle_at(v1(2));
  rest.update(v1(0));
  for (int k = 0; k < 20; ++k) EXPECT_NEAR(f.update(v1(5))(0) - 2, rest.update(v1(3))(0), 1e-12) << k;
}

TEST(Tustin, SinusoidalSteadyStateIsTheWarpedFrequencyResponse) {
  // Tustin maps z = e^{jωT} to s = j(2/T) tan(ωT/2): the discrete steady state
  // equals the continuous response c/(s + b) at the warped frequency, exactly.
  const double T = 0.01, b = 20, c = 50, w = 30;
  TustinFilter<V1> f(v1(c), v1(b), T, v1(0));
  const std::complex<double> H = c / (std::complex<double>(b, 2 / T * std::tan(w * T / 2)));
  double max_err = 0;
  for (int k = 0; k < 4000; ++k) {
    const double t = k * T;
    const double x = f.update(v1(std::sin(w * t)))(0);
    if (k > 3000) max_err = std::max(max_err, std::abs(x - std::abs(H) * std::sin(w * t + std::arg(H))));
  }
  EXPECT_LT(max_err, 1e-10);
}

TEST(Tustin, StepResponseConvergesToTheContinuousOneAtSecondOrder) {
  // x' = −b x + c u, u = 1 for t > 0: x = (c/b)(1 − e^{−bt}). Error O(T²) in T
  // once the start-up half sample is past (compare at t = 1 s).
  const double b = 5, c = 2;
  auto err = [&](double T) {
    TustinFilter<V1> f(v1(c), v1(b), T, v1(0));
    f.update(v1(0));  // u_0 = 0 at t = 0
    double x = 0;
    const int n = static_cast<int>(std::lround(1.0 / T));
    for (int k = 1; k <= n; ++k) x = f.update(v1(1))(0);
    // Continuous reference with the same input: 1 from t = T/2 on (the trapezoid
    // rule sees the step between samples 0 and 1 as a ramp, centred at T/2).
    return std::abs(x - (c / b) * (1 - std::exp(-b * (1.0 - T / 2))));
  };
  const double e1 = err(0.01), e2 = err(0.005);
  EXPECT_NEAR(std::log2(e1 / e2), 2.0, 0.15);
}

TEST(Tustin, VectorComponentsAreIndependent) {
  TustinFilter<Vec2> f(Vec2(1, 2), Vec2(0, 3), 0.1, Vec2(0, 1));
  const Vec2 x = f.update(Vec2(1, 1));
  TustinFilter<V1> a(v1(1), v1(0), 0.1, v1(0)), b(v1(2), v1(3), 0.1, v1(1));
  EXPECT_DOUBLE_EQ(x(0), a.update(v1(1))(0));
  EXPECT_DOUBLE_EQ(x(1), b.update(v1(1))(0));
  f.reset();
  EXPECT_EQ(f.state(), Vec2(0, 1));
}

}  // namespace
}  // namespace racsim::control
