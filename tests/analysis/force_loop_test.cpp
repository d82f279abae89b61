// The force loop's critical integral gain (analysis/force_loop.h) against an independent
// computation: the sampled-data closed loop written as one linear map of its whole state (the
// plant's x, x', the integral, the last error, the sensor filter, the delay line), with the plant's e^{AT} and its
// held-input response integrated by RK4 in fine steps rather than from the closed form, and the
// map's spectral radius below 1 just under the critical gain and above 1 just over it. Also: the
// continuous-time limit (T → 0 without delay) tends to the Routh bound, and G(1) is the DC gain 1.
#include <gtest/gtest.h>

#include <cmath>
#include <string>

#include <Eigen/Dense>

#include "racsim/analysis/analyze.h"
#include "racsim/analysis/force_loop.h"
#include "racsim/io/scenario_yaml.h"

namespace racsim::analysis {
namespace {

// The loop's map over one period, for the integral gain Ki (state z = [x, x', I_{k-1}, e_{k-1},
// y_{k-1}, F_{k-1}, v_{k-1} .. v_{k-d}], v the controller's output, y the sensor's filtered reading,
// F_d = 0 for the perturbation). The filter is the recursion of sim/ft_sensor.h written out.
Eigen::MatrixXd closed_loop_map(const ForceLoop& f, double Ki, double Kf = 0) {
  // Φ, Γ of the plant by RK4 on x' = A x + B u over T in 2000 steps (u = 0 for Φ's columns, 1 for Γ).
  const double c = f.b + f.B_e;
  auto flow = [&](Eigen::Vector2d x, double u) {
    auto rhs = [&](const Eigen::Vector2d& y) { return Eigen::Vector2d(y(1), (u - c * y(1) - f.K_e * y(0)) / f.m); };
    const int N = 2000;
    const double h = f.T / N;
    for (int i = 0; i < N; ++i) {
      const Eigen::Vector2d k1 = rhs(x), k2 = rhs(x + h / 2 * k1), k3 = rhs(x + h / 2 * k2), k4 = rhs(x + h * k3);
      x += h / 6 * (k1 + 2 * k2 + 2 * k3 + k4);
    }
    return x;
  };
  Eigen::Matrix2d Phi;
  Phi.col(0) = flow(Eigen::Vector2d(1, 0), 0);
  Phi.col(1) = flow(Eigen::Vector2d(0, 1), 0);
  const Eigen::Vector2d Gam = flow(Eigen::Vector2d(0, 0), 1);
  const double wT2 = 2 * M_PI * f.cutoff * f.T / 2, fa = (1 - wT2) / (1 + wT2), fb = wT2 / (1 + wT2);
  const int d = f.delay, n = 6 + d;
  Eigen::MatrixXd M(n, n);
  for (int j = 0; j < n; ++j) {
    Eigen::VectorXd z = Eigen::VectorXd::Zero(n), out(n);
    z(j) = 1;
    const double F = f.K_e * z(0) + f.B_e * z(1);
    const double y = f.cutoff > 0 ? fa * z(4) + fb * (F + z(5)) : F;
    const double e = -y;
    const double I = z(2) + f.T / 2 * (e + z(3));
    const double v = Kf * e + Ki * I;
    const double u = d == 0 ? v : z(6 + d - 1);  // applied now: the output of d samples ago
    out.head<2>() = Phi * z.head<2>() + Gam * u;
    out(2) = I;
    out(3) = e;
    out(4) = y;
    out(5) = F;
    if (d > 0) {
      out(6) = v;
      for (int i = 1; i < d; ++i) out(6 + i) = z(6 + i - 1);
    }
    M.col(j) = out;
  }
  return M;
}

double spectral_radius(const Eigen::MatrixXd& M) { return M.eigenvalues().cwiseAbs().maxCoeff(); }

// The same without the integral's state (index 2), which feeds nothing when Ki = 0 (its eigenvalue
// 1 is then not the loop's).
double spectral_radius_without_integral(const Eigen::MatrixXd& M) {
  const Eigen::Index n = M.rows();
  Eigen::MatrixXd R(n - 1, n - 1);
  for (Eigen::Index i = 0, r = 0; i < n; ++i) {
    if (i == 2) continue;
    for (Eigen::Index j = 0, c = 0; j < n; ++j)
      if (j != 2) R(r, c++) = M(i, j);
    ++r;
  }
  return spectral_radius(R);
}

TEST(ForceLoop, CriticalIntegralGainIsWhereTheSampledLoopLosesStability) {
  const ForceLoop cases[] = {
      {2.0, 20.0, 1e4, 0.0, 0.002, 1},    // under-damped, one-sample delay
      {2.0, 20.0, 1e5, 0.0, 0.002, 1},    // stiffer
      {2.0, 20.0, 1e5, 0.0, 0.001, 2},    // two samples
      {2.0, 400.0, 1e4, 0.0, 0.002, 1},   // over-damped
      {5.0, 10.0, 1e5, 50.0, 0.002, 1},   // a damped surface
      {2.0, 80.0, 1e4, 0.0, 0.001, 0},    // no delay
      {2.0, 20.0, 1e5, 0.0, 0.002, 2, 50.0},   // the sensor's delay and a 50 Hz low-pass
      {2.0, 20.0, 1e4, 0.0, 0.001, 1, 100.0},  // a 100 Hz low-pass
  };
  for (const auto& f : cases) {
    const CriticalGain k = critical_force_integral_gain(f);
    ASSERT_TRUE(std::isfinite(k.gain) && k.gain > 0) << f.K_e;
    EXPECT_LT(spectral_radius(closed_loop_map(f, 0.99 * k.gain)), 1.0) << f.K_e << " " << f.delay << " Ki* " << k.gain;
    EXPECT_GT(spectral_radius(closed_loop_map(f, 1.01 * k.gain)), 1.0) << f.K_e << " " << f.delay << " Ki* " << k.gain;
    // At the critical gain the loop's dominant pole pair sits on the unit circle at e^{±jω*T}.
    const auto ev = closed_loop_map(f, k.gain).eigenvalues();
    double best = HUGE_VAL;
    for (int i = 0; i < ev.size(); ++i) best = std::min(best, std::abs(ev(i) - std::polar(1.0, k.omega * f.T)));
    EXPECT_LT(best, 1e-5) << f.K_e;
  }
}

// The whole loop's analysis (analysis/analyze.h) with the F/T sensor one sample late and through a
// 40 Hz low-pass, on the 1-DOF carriage of scenarios/contact/slider_force_loop.yaml: in contact the
// loop is linear, so every frozen-time spectral radius after the start-up is the map's above, whose
// state holds the sensor's filter and the longer delay; an analysis that left the sensor's state out
// of its state vector would find the bare loop's. At half the critical gain (the carriage stays on
// the wall through the start-up: limits.e_max 1 mm, the press 0.2 mm deep).
TEST(ForceLoop, TheAnalysisOfTheLoopWithItsSensorIsTheClosedLoopMap) {
  io::LoadOptions o;
  o.sets = {"ft_sensor={period: 0.002, delay_samples: 1, cutoff: 40}", "limits.e_max=0.001", "duration=0.5",
            "expect={}"};
  const sim::Scenario base = io::load_scenario_file(RACSIM_SOURCE_DIR "/scenarios/contact/slider_force_loop.yaml", o);
  const auto& task = *base.controller.tasks.find("feedback");
  const auto& wall = *base.environment->plane;
  const ForceLoop loop{2.0, 20.0, wall.K_e, wall.B_e, task.period, task.delay_samples + base.ft_sensor->delay_samples,
                       base.ft_sensor->cutoff};  // m, b of slider.urdf
  const double Ki = 0.5 * critical_force_integral_gain(loop).gain;
  ForceLoop bare = loop;
  bare.delay = task.delay_samples, bare.cutoff = 0;
  const double rho = spectral_radius(closed_loop_map(loop, Ki)), rho_bare = spectral_radius(closed_loop_map(bare, Ki));
  ASSERT_GT(std::abs(rho - rho_bare), 1e-3);  // the sensor's state shows in ρ
  o.sets.push_back("controller.force.Ki=" + std::to_string(Ki));
  const Analysis a = analyze(io::load_scenario_file(RACSIM_SOURCE_DIR "/scenarios/contact/slider_force_loop.yaml", o),
                             AnalyzeOptions{});
  ASSERT_FALSE(a.diverged);
  ASSERT_GT(a.frozen.size(), 100u);
  for (std::size_t i = 10; i < a.frozen.size(); ++i) ASSERT_NEAR(a.frozen[i].rho, rho, 1e-6) << a.frozen[i].t;
}

// The proportional gain (the force block's Kf): its own limit with Ki = 0, and the integral's limit
// with a fixed Kf beside it, against the same independent map.
TEST(ForceLoop, CriticalGainsWithTheProportionalPartAreWhereTheSampledLoopLosesStability) {
  const ForceLoop cases[] = {
      {2.0, 20.0, 1e5, 0.0, 0.002, 1},
      {10.0, 400.0, 1e6, 100.0, 0.001, 1},   // the hybrid PUMA file's assumptions on the stiff table
      {2.0, 20.0, 1e5, 0.0, 0.002, 2, 40.0},
  };
  for (const auto& f : cases) {
    const double Kf = critical_force_proportional_gain(f).gain;
    ASSERT_TRUE(std::isfinite(Kf) && Kf > 0) << f.K_e;
    EXPECT_LT(spectral_radius_without_integral(closed_loop_map(f, 0, 0.99 * Kf)), 1.0) << f.K_e << " Kf* " << Kf;
    EXPECT_GT(spectral_radius_without_integral(closed_loop_map(f, 0, 1.01 * Kf)), 1.0) << f.K_e << " Kf* " << Kf;
    const double Ki = critical_force_integral_gain(f, 0.5 * Kf).gain;
    ASSERT_TRUE(std::isfinite(Ki) && Ki > 0) << f.K_e;
    EXPECT_LT(spectral_radius(closed_loop_map(f, 0.99 * Ki, 0.5 * Kf)), 1.0) << f.K_e << " Ki* " << Ki;
    EXPECT_GT(spectral_radius(closed_loop_map(f, 1.01 * Ki, 0.5 * Kf)), 1.0) << f.K_e << " Ki* " << Ki;
    EXPECT_EQ(critical_force_integral_gain(f, 1.01 * Kf).gain, 0.0);  // past Kf*, no Ki is stable
    // And the other way: Kf's limit beside half the integral's.
    const double Ki0 = critical_force_integral_gain(f).gain;
    const double Kf2 = critical_force_proportional_gain(f, 0.5 * Ki0).gain;
    ASSERT_TRUE(std::isfinite(Kf2) && Kf2 > 0) << f.K_e;
    EXPECT_LT(spectral_radius(closed_loop_map(f, 0.5 * Ki0, 0.99 * Kf2)), 1.0) << f.K_e << " Kf* " << Kf2;
    EXPECT_GT(spectral_radius(closed_loop_map(f, 0.5 * Ki0, 1.01 * Kf2)), 1.0) << f.K_e << " Kf* " << Kf2;
    EXPECT_EQ(critical_force_proportional_gain(f, 1.01 * Ki0).gain, 0.0);
  }
}

TEST(ForceLoop, ContinuousLimitIsTheRouthBound) {
  // m s³ + c s² + K s + Ki K = 0 is stable for Ki < c/m (Routh, B_e = 0): the sampled loop without
  // delay approaches it as T → 0 (its Tustin integrator keeps the integrator's phase exact).
  ForceLoop f{2.0, 40.0, 1e4, 0.0, 1e-6, 0};
  EXPECT_NEAR(critical_force_integral_gain(f).gain, 40.0 / 2.0, 0.01 * 20.0);
  // The held plant's DC gain is the spring's own 1 (F = K_e x = u at rest).
  EXPECT_NEAR(std::abs(force_plant_zoh({2.0, 40.0, 1e4, 0.0, 0.002, 1}, 1.0)), 1.0, 1e-12);
}

TEST(ForceLoop, BadDataIsRefused) {
  EXPECT_THROW(critical_force_integral_gain({0.0, 1.0, 1e4, 0.0, 0.001, 1}), std::invalid_argument);
  EXPECT_THROW(critical_force_integral_gain({1.0, 1.0, -1e4, 0.0, 0.001, 1}), std::invalid_argument);
}

}  // namespace
}  // namespace racsim::analysis
