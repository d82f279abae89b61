// End-to-end runs against independent facts: an exact ZOH discretization of a
// linear arm under sampled PD with delay; event instants; Slotine–Li tracking
// with exact estimates; adaptation moving toward the true parameters; divergence.
#include <gtest/gtest.h>

#include <unsupported/Eigen/MatrixFunctions>

#include "../support/capture_sink.h"
#include "racsim/sim/simulation.h"

namespace racsim::sim {
namespace {

using model::CosineTerm;

Scenario thesis_ch3(const char* x0) {
  Scenario s;
  s.duration = 4;
  s.trajectory[0].cos = {CosineTerm{0, 1, 5, 0}};
  s.trajectory[1].cos = {CosineTerm{0, 1, 3, 0}};
  s.controller = control::ControllerConfig::preset("slotine_li");
  s.controller.feedforward->x0.kind = std::string(x0) == "true" ? control::InitialEstimate::Kind::true_values
                                                                : control::InitialEstimate::Kind::zero;
  return s;
}

// Linear plant: x2 = x6 = x7 = 0 gives constant M, C = 0, g = 0: M q'' + D q' = u.
Scenario linear_pd(int delay) {
  Scenario s;
  s.duration = 1.0;
  s.plant.x = std::vector<double>{0.5, 0, 1.5, 2.0, 1.0, 0, 0};
  s.initial.q = std::vector<double>{0.1, -0.05};
  s.controller = control::ControllerConfig::preset("pd");
  s.controller.lambda = Diag(5.0);
  s.controller.tasks["feedback"] = control::TaskConfig{0.01, delay};
  s.controller.feedback->K1 = Diag(std::vector<double>{50, 20});
  s.logging.period = 0.01;
  resolve(s);
  return s;
}

class LinearPd : public ::testing::TestWithParam<int> {};

TEST_P(LinearPd, SampledDataRunEqualsTheExactZohDiscretization) {
  const int delay = GetParam();
  const Scenario s = linear_pd(delay);
  testing::CaptureSink sink;
  const RunResult r = simulate(s, &sink);
  ASSERT_EQ(r.status, Status::completed);

  // Exact discretization over T = 10 ms: ξ' = A ξ + B u, ξ = (q, q').
  Mat2 M, D;
  M << 0.5 + 1.5, 0.5, 0.5, 0.5;
  D << 2.0, 0, 0, 1.0;
  Eigen::Matrix4d A = Eigen::Matrix4d::Zero();
  A.topRightCorner<2, 2>() = Mat2::Identity();
  A.bottomRightCorner<2, 2>() = -M.inverse() * D;
  Eigen::Matrix<double, 6, 6> aug = Eigen::Matrix<double, 6, 6>::Zero();
  aug.topLeftCorner<4, 4>() = A * 0.01;
  aug.block<2, 2>(2, 4) = M.inverse() * 0.01;
  const Eigen::Matrix<double, 6, 6> E = aug.exp();
  const Eigen::Matrix4d Phi = E.topLeftCorner<4, 4>();
  const Eigen::Matrix<double, 4, 2> Gamma = E.topRightCorner<4, 2>();
  // u_k = K1 y_{k−d}, y = −q' − Λ q (r = 0), 0 before the first output.
  Eigen::Vector4d xi(0.1, -0.05, 0, 0);
  std::vector<Vec2> outputs;
  const auto& q = sink["plant/q"];
  const auto& u = sink["input/u"];
  ASSERT_EQ(q.size(), 101u);
  for (int k = 0; k <= 100; ++k) {
    EXPECT_NEAR(q[k][0], xi(0), 1e-11) << "k = " << k;
    EXPECT_NEAR(q[k][1], xi(1), 1e-11) << "k = " << k;
    const Vec2 y = -xi.tail<2>() - 5 * xi.head<2>();
    outputs.push_back(Vec2(50 * y(0), 20 * y(1)));
    const Vec2 held = k >= delay ? outputs[k - delay] : Vec2::Zero();
    EXPECT_NEAR(u[k][0], held(0), 1e-9) << "k = " << k;
    xi = Phi * xi + Gamma * held;
  }
}

INSTANTIATE_TEST_SUITE_P(Delays, LinearPd, ::testing::Values(0, 1, 2));

TEST(Simulation, EventActsFromItsInstantBeforeThatSample) {
  Scenario s = thesis_ch3("zero");
  s.duration = 2.1;
  s.events.push_back(EventConfig{2.0, "m2", std::nullopt, 2.0, std::nullopt});
  resolve(s);
  testing::CaptureSink sink;
  simulate(s, &sink);
  const auto& t = sink["time"];
  const auto& x = sink["plant/x"];
  for (std::size_t i = 0; i < t.size(); ++i) {
    const double m2 = x[i][0] / (0.432 * 0.432);
    EXPECT_NEAR(m2, t[i][0] < 2.0 - 1e-9 ? 11.36 : 22.72, 1e-9) << "t = " << t[i][0];
  }
  EXPECT_NEAR(t.back()[0], 2.1, 1e-12);
}

TEST(Simulation, SlotineLiWithExactEstimatesTracksWithinAMilliradian) {
  Scenario s = thesis_ch3("true");
  s.metrics.settle_time = 0.1;
  resolve(s);
  const RunResult r = simulate(s, nullptr);
  ASSERT_EQ(r.status, Status::completed);
  EXPECT_LT(r.metrics.max_abs_e(0), 1e-3);
  EXPECT_LT(r.metrics.max_abs_e(1), 1e-3);
  EXPECT_GT(r.metrics.max_abs_u(0), 10);  // it is really working against gravity and inertia
}

TEST(Simulation, AdaptationFromZeroMovesTowardTheTrueParameters) {
  Scenario s = thesis_ch3("zero");
  s.duration = 10;
  s.logging.period = 0.1;
  resolve(s);
  testing::CaptureSink sink;
  simulate(s, &sink);
  const auto& xb = sink["controller/feedforward/x_bar"];
  const auto& xt = sink["controller/feedforward/x_true"];
  auto dist = [&](std::size_t i) {
    double d = 0;
    for (std::size_t j = 0; j < 7; ++j) d += (xb[i][j] - xt[i][j]) * (xb[i][j] - xt[i][j]);
    return std::sqrt(d);
  };
  EXPECT_LT(dist(xb.size() - 1), 0.5 * dist(0));
}

TEST(Simulation, UnstableGainDivergesAsAResult) {
  Scenario s = thesis_ch3("zero");
  s.controller.adaptation->P = Diag(1e6);
  resolve(s);
  testing::CaptureSink sink;
  const RunResult r = simulate(s, &sink);
  EXPECT_EQ(r.status, Status::diverged);
  EXPECT_GT(r.diverged_time, 0.0);
  EXPECT_LT(r.diverged_time, s.duration);
  EXPECT_FALSE(r.reason.empty());
  EXPECT_NEAR(sink["time"].back()[0], r.diverged_time, 1e-12);  // the last row is the divergence instant
}

TEST(Simulation, NoiseIsReproducibleAndSeedDependent) {
  auto run = [](std::uint64_t seed) {
    Scenario s = thesis_ch3("true");
    s.duration = 1;
    s.noise.q = Diag(5e-4);
    s.noise.qd = Diag(5e-4);
    s.noise.seed = seed;
    resolve(s);
    return simulate(s, nullptr).metrics.max_abs_e;
  };
  EXPECT_EQ(run(3), run(3));
  EXPECT_NE(run(3), run(4));
}

TEST(Simulation, SaturationClipsTheAppliedInput) {
  Scenario s = thesis_ch3("zero");
  s.duration = 1;
  s.saturation = Diag(std::vector<double>{100, 50});
  resolve(s);
  testing::CaptureSink sink;
  const RunResult r = simulate(s, &sink);
  EXPECT_LE(r.metrics.max_abs_u(0), 100);
  EXPECT_LE(r.metrics.max_abs_u(1), 50);
  double clipped = 0;
  for (const auto& row : sink["input/saturated"]) clipped += row[0] + row[1];
  EXPECT_GT(clipped, 0);
  // The metric is the fraction of instants with some component clipped: with a row at every
  // integrator step the log shows the same instants.
  Scenario every = s;
  every.logging.period = every.integrator.step;
  testing::CaptureSink all;
  const RunResult re = simulate(every, &all);
  std::size_t rows_clipped = 0;
  for (const auto& row : all["input/saturated"]) rows_clipped += row[0] + row[1] > 0;
  EXPECT_EQ(all.rows(), static_cast<std::size_t>(re.steps + 1));
  EXPECT_DOUBLE_EQ(re.metrics.saturated, static_cast<double>(rows_clipped) / all.rows());
  EXPECT_GT(re.metrics.saturated, 0);
  EXPECT_LT(re.metrics.saturated, 1);
}

TEST(Simulation, FlexibleCompensatorUnderPrestartActsFromTheFirstInstantOnTheSettledFilter) {
  // At rest the springs hold gravity: v(0) = Kc^-1 g(ql(0)) != 0, v'(0) = 0. With prestart H2 has
  // settled on its input, so the held uc(0) = -K_cp v(0) exactly; without, uc is 0 until the first
  // output takes effect one 1 ms sample later, and then it is H2's first Tustin step from rest.
  Scenario s;
  s.duration = 0.004;
  s.plant.type = "flexible2";
  s.controller = control::ControllerConfig::preset("flexible");
  const double Kcp = s.controller.flexibility->Kcp.values[0], P6 = 300, T = 0.001;
  s.integrator.step = T;
  for (const bool prestart : {true, false}) {
    Scenario c = s;
    c.controller.prestart = prestart;
    resolve(c);
    testing::CaptureSink log;
    simulate(c, &log);
    const auto& v = log["plant/v"];
    const auto& uc = log["input/uc"];
    ASSERT_GT(std::abs(v[0][0]), 0.1);
    for (int j = 0; j < 2; ++j) {
      if (prestart) {
        EXPECT_NEAR(uc[0][j], -Kcp * v[0][j], 1e-9 * Kcp) << j;
      } else {
        EXPECT_EQ(uc[0][j], 0.0) << j;
        const double first = (P6 * T / 2) / (1 + P6 * T / 2) * Kcp * v[0][j];  // x_0 = g u_0 from rest
        EXPECT_NEAR(uc[1][j], -first, 1e-9 * Kcp) << j;
      }
    }
  }
}

TEST(Simulation, MeasurementsAreRoundedToTheSensorResolutionOnEveryPlant) {
  // noise.quantization on the rigid arm, the flexible arm (link and actuator sensors) and the
  // mass-spring-damper: every measured angle and rate a multiple of its resolution, after the noise.
  auto multiples = [](const testing::CaptureSink& log, const std::string& path, double res) {
    int rows = 0;
    for (const auto& row : log[path])
      for (double v : row) {
        EXPECT_NEAR(v / res, std::round(v / res), 1e-6) << path << " " << v;
        ++rows;
      }
    return rows;
  };
  const double rq = 1e-3, rqd = 4e-3;
  auto quantized = [&](Scenario s) {
    s.noise.q = Diag(5e-4);
    s.noise.qd = Diag(5e-4);
    s.noise.quantization.q = Diag(rq);
    s.noise.quantization.qd = Diag(rqd);
    resolve(s);
    testing::CaptureSink log;
    simulate(s, &log);
    return log;
  };
  Scenario arm = thesis_ch3("zero");
  arm.duration = 0.2;
  const auto a = quantized(arm);
  EXPECT_GT(multiples(a, "measurement/q", rq) + multiples(a, "measurement/qd", rqd), 0);
  Scenario flex;
  flex.duration = 0.02;
  flex.plant.type = "flexible2";
  flex.controller = control::ControllerConfig::preset("flexible");
  flex.integrator.step = 0.001;
  const auto f = quantized(flex);
  for (const char* p : {"measurement/q", "measurement/qa"}) EXPECT_GT(multiples(f, p, rq), 0) << p;
  for (const char* p : {"measurement/qd", "measurement/qad"}) EXPECT_GT(multiples(f, p, rqd), 0) << p;
  Scenario msd;
  msd.duration = 0.2;
  msd.plant.type = "msd";
  msd.controller = control::ControllerConfig::preset("mrac");
  msd.trajectory.resize(1);
  msd.trajectory[0].cos = {CosineTerm{0, 0.1, 2, 0}};
  const auto m = quantized(msd);
  EXPECT_GT(multiples(m, "measurement/y", rq), 0);
}

}  // namespace
}  // namespace racsim::sim
