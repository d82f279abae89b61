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

// The time-domain run: v at every 1 ms sample over `samples` from v(0) = 0.01, link held, thesis
// actuator (N Ja = 0.5, N Ba = 2, N⁻¹ Kc = 1); stops early when it has grown past 1e6.
std::vector<double> trajectory(double Kcv, double Kcp, double P6, int delay, int samples);

// |v| after 2 s (HUGE_VAL when it blew up).
double simulate(double Kcv, double Kcp, double P6, int delay) {
  const auto v = trajectory(Kcv, Kcp, P6, delay, 2000);
  return v.size() < 2000 ? HUGE_VAL : std::abs(v.back());
}

std::vector<double> trajectory(double Kcv, double Kcp, double P6, int delay, int samples) {
  using S = Eigen::Vector2d;
  const double a = 0.5, b = 2, c = 1, T = 0.001;
  S x(0.01, 0);
  TustinFilter<Eigen::Matrix<double, 1, 1>> h2(Eigen::Matrix<double, 1, 1>::Constant(P6),
                                               Eigen::Matrix<double, 1, 1>::Constant(P6), T,
                                               Eigen::Matrix<double, 1, 1>::Zero());
  std::deque<double> line(static_cast<std::size_t>(delay), 0.0);
  sim::Stepper<S> st(sim::Method::rk45);
  std::vector<double> out;
  for (int k = 0; k < samples; ++k) {
    const double uc = -h2.update(Eigen::Matrix<double, 1, 1>::Constant(Kcv * x(1) + Kcp * x(0)))(0);
    line.push_back(uc);
    const double u = line.front();
    line.pop_front();
    st.invalidate();
    for (int j = 0; j < 10; ++j)
      st.step([&](double, const S& s) { return S(s(1), (u - b * s(1) - c * s(0)) / a); }, 0, x, T / 10);
    if (!std::isfinite(x(0)) || std::abs(x(0)) > 1e6) return out;
    out.push_back(x(0));
  }
  return out;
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

TEST(FlexLoop, DominantEigenvalueIsTheTimeDomainsGrowthAndFrequency) {
  // The thesis's case A compensator: the growing oscillation of the run has the dominant
  // eigenvalue's modulus per sample and its frequency (from the zero crossings).
  const auto r = analyze_flex_loop(0.5, 2, 1, 500, 15000, 300, 0.001, 1);
  const auto v = trajectory(500, 15000, 300, 1, 300);  // 0.01 * 1.056^300 = 1.3e5: still below the cut
  ASSERT_EQ(v.size(), 300u);
  std::vector<double> crossings;  // sample times of sign changes, interpolated
  for (std::size_t k = 100; k + 1 < v.size(); ++k)
    if ((v[k] < 0) != (v[k + 1] < 0)) crossings.push_back(k + v[k] / (v[k] - v[k + 1]));
  ASSERT_GE(crossings.size(), 10u);
  const double half_period = (crossings.back() - crossings.front()) / (crossings.size() - 1) * 1e-3;
  EXPECT_NEAR(M_PI / half_period, r.dominant_frequency, 0.02 * r.dominant_frequency);
  // Growth over 100 samples of the envelope (peaks) against radius^100.
  auto peak = [&](std::size_t from) {
    double m = 0;
    for (std::size_t k = from; k < from + 20; ++k) m = std::max(m, std::abs(v[k]));
    return m;
  };
  EXPECT_NEAR(std::log(peak(270) / peak(170)) / 100, std::log(r.spectral_radius), 0.05 * std::log(r.spectral_radius));
}

}  // namespace
}  // namespace racsim::control
