// The flexibility loop's discrete-time verdict agrees with a direct time-domain
// run of the same loop (racsim's integrator, the sampled compensator with its
// delay): a loop called unstable grows, one called stable decays.
#include <gtest/gtest.h>

#include <deque>

#include "racsim/control/flex_loop.h"
#include "racsim/control/tustin.h"
#include "racsim/sim/integrator.h"

namespace racsim::control {
namespace {

// |v| after 2 s from v(0) = 0.01, link held, thesis actuator (N Ja = 0.5, N Ba = 2, N⁻¹ Kc = 1).
double simulate(double Kcv, double Kcp, double P6, int delay) {
  using S = Eigen::Vector2d;
  const double a = 0.5, b = 2, c = 1, T = 0.001;
  S x(0.01, 0);
  TustinFilter<Eigen::Matrix<double, 1, 1>> h2(Eigen::Matrix<double, 1, 1>::Constant(P6),
                                               Eigen::Matrix<double, 1, 1>::Constant(P6), T,
                                               Eigen::Matrix<double, 1, 1>::Zero());
  std::deque<double> line(static_cast<std::size_t>(delay), 0.0);
  sim::Stepper<S> st(sim::Method::rk45);
  for (int k = 0; k < 2000; ++k) {
    const double uc = -h2.update(Eigen::Matrix<double, 1, 1>::Constant(Kcv * x(1) + Kcp * x(0)))(0);
    line.push_back(uc);
    const double u = line.front();
    line.pop_front();
    st.invalidate();
    for (int j = 0; j < 10; ++j)
      st.step([&](double, const S& s) { return S(s(1), (u - b * s(1) - c * s(0)) / a); }, 0, x, T / 10);
    if (!std::isfinite(x(0)) || std::abs(x(0)) > 1e6) return HUGE_VAL;
  }
  return std::abs(x(0)) + std::abs(x(1)) * T;
}

TEST(FlexLoop, VerdictAgreesWithTheTimeDomain) {
  struct G {
    double Kcv, Kcp, P6;
    int d;
  };
  int stable = 0, unstable = 0;
  for (const G g : {G{500, 15000, 300, 1}, G{500, 15000, 300, 0}, G{50, 1500, 300, 1}, G{500, 15000, 3000, 1},
                    G{1000, 30000, 300, 1}, G{10, 300, 300, 2}}) {
    const auto r = analyze_flex_loop(0.5, 2, 1, g.Kcv, g.Kcp, g.P6, 0.001, g.d);
    const double end = simulate(g.Kcv, g.Kcp, g.P6, g.d);
    if (r.stable()) {
      EXPECT_LT(end, 0.01) << g.Kcv << " " << g.d;  // decayed from 0.01
      ++stable;
    } else {
      EXPECT_GT(end, 1.0) << g.Kcv << " " << g.d;  // grew
      ++unstable;
    }
  }
  EXPECT_GT(stable, 0);
  EXPECT_GT(unstable, 0);
  // The thesis's case A compensator with its one-sample delay: unstable; without the delay: stable.
  EXPECT_FALSE(analyze_flex_loop(0.5, 2, 1, 500, 15000, 300, 0.001, 1).stable());
  EXPECT_TRUE(analyze_flex_loop(0.5, 2, 1, 500, 15000, 300, 0.001, 0).stable());
  EXPECT_LT(analyze_flex_loop(0.5, 2, 1, 500, 15000, 300, 0.001, 1).phase_margin, 0);
}

}  // namespace
}  // namespace racsim::control
