// Integrators reach their orders (rk4: 4, rk45: 5) on ODEs with known solutions;
// the rk45 error estimate scales as h^5; FSAL reuse changes nothing.
#include <gtest/gtest.h>

#include <cmath>

#include <Eigen/Dense>

#include "racsim/sim/integrator.h"

namespace racsim::sim {
namespace {

using S2 = Eigen::Vector2d;

// y1' = y1 cos t (y1 = exp(sin t)); y2' = −t y2 (y2 = exp(−t²/2)).
S2 f(double t, const S2& y) { return S2(y(0) * std::cos(t), -t * y(1)); }
S2 exact(double t) { return S2(std::exp(std::sin(t)), std::exp(-t * t / 2)); }

double global_error(Method m, double h, double T, double* max_est = nullptr) {
  Stepper<S2> st(m);
  S2 y = exact(0);
  const int n = static_cast<int>(std::lround(T / h));
  double est = 0;
  for (int k = 0; k < n; ++k) est = std::max(est, st.step(f, k * h, y, h));
  if (max_est) *max_est = est;
  return (y - exact(T)).cwiseAbs().maxCoeff();
}

double observed_order(Method m, double h) {
  return std::log2(global_error(m, h, 2.0) / global_error(m, h / 2, 2.0));
}

TEST(Integrator, Rk4IsFourthOrder) {
  EXPECT_NEAR(observed_order(Method::rk4, 0.1), 4.0, 0.2);
  EXPECT_NEAR(observed_order(Method::rk4, 0.05), 4.0, 0.1);
}

TEST(Integrator, Rk45IsFifthOrder) {
  EXPECT_NEAR(observed_order(Method::rk45, 0.2), 5.0, 0.3);
  EXPECT_NEAR(observed_order(Method::rk45, 0.1), 5.0, 0.2);
}

TEST(Integrator, Rk45ErrorEstimateIsLocalFifthOrderAndTracksTheTrueLocalError) {
  double e1 = 0, e2 = 0;
  global_error(Method::rk45, 0.1, 2.0, &e1);
  global_error(Method::rk45, 0.05, 2.0, &e2);
  // The embedded estimate is the local error of the 4th-order solution: O(h^5).
  EXPECT_NEAR(std::log2(e1 / e2), 5.0, 0.4);
  // One step from the exact state: the estimate bounds the 5th-order error and
  // is of the size of the 4th-order one.
  Stepper<S2> st(Method::rk45);
  S2 y = exact(1.0);
  const double est = st.step(f, 1.0, y, 0.1);
  const double err5 = (y - exact(1.1)).cwiseAbs().maxCoeff();
  EXPECT_GT(est, err5);
  EXPECT_LT(est, 1e-4);
  EXPECT_GT(est, 1e-9);
}

TEST(Integrator, FsalReuseGivesTheSameBitsAsFreshEvaluation) {
  Stepper<S2> a(Method::rk45), b(Method::rk45);
  S2 ya = exact(0), yb = exact(0);
  for (int k = 0; k < 50; ++k) {
    a.step(f, k * 0.01, ya, 0.01);
    b.invalidate();
    b.step(f, k * 0.01, yb, 0.01);
  }
  EXPECT_EQ(ya, yb);
}

TEST(Integrator, AdaptiveRk45MeetsItsToleranceAndLandsOnTheStep) {
  for (const double tol : {1e-6, 1e-9}) {
    Stepper<S2> st(Method::rk45_adaptive, tol, tol);
    S2 y = exact(0);
    const double H = 0.5;  // coarse instants: the error control must subdivide them
    for (int k = 0; k < 4; ++k) st.step(f, k * H, y, H);
    EXPECT_LT((y - exact(2.0)).cwiseAbs().maxCoeff(), 50 * tol) << tol;
    EXPECT_GT(st.substeps(), 4) << tol;
  }
  Stepper<S2> loose(Method::rk45_adaptive, 1e-4, 1e-4), tight(Method::rk45_adaptive, 1e-10, 1e-10);
  S2 a = exact(0), b = exact(0);
  loose.step(f, 0, a, 2.0);
  tight.step(f, 0, b, 2.0);
  EXPECT_GT(tight.substeps(), 3 * loose.substeps());
}

TEST(Integrator, AdaptiveRk45FollowsAStiffCornerWhereTheFixedStepBlowsUp) {
  // y' = −λ (y − cos t), λ = 5e5 (the flexible arm's friction: 2 µs): y ≈ cos t + sin t / λ.
  using S1 = Eigen::Matrix<double, 1, 1>;
  const double lam = 5e5;
  auto g = [lam](double t, const S1& y) { return S1::Constant(-lam * (y(0) - std::cos(t))); };
  Stepper<S1> fixed(Method::rk45), adapt(Method::rk45_adaptive, 1e-8, 1e-10);
  S1 yf = S1::Constant(1.0), ya = S1::Constant(1.0);
  for (int k = 0; k < 100; ++k) {
    fixed.step(g, k * 1e-3, yf, 1e-3);
    adapt.step(g, k * 1e-3, ya, 1e-3);
  }
  EXPECT_FALSE(std::abs(yf(0)) < 10);  // unstable: far outside the solution (or non-finite)
  EXPECT_NEAR(ya(0), std::cos(0.1) + std::sin(0.1) / lam, 1e-7);
}

}  // namespace
}  // namespace racsim::sim
