// The chapter 2 loop end to end: the sampled plant obeys its exact ZOH model;
// both MRAC designs drive the model-following error toward zero; the STR
// trades error for input as λ grows; bad combinations are bad input.
#include <gtest/gtest.h>

#include "../support/capture_sink.h"
#include "racsim/core/error.h"
#include "racsim/io/scenario_yaml.h"
#include "racsim/model/msd.h"
#include "racsim/sim/simulation.h"

namespace racsim::sim {
namespace {

Scenario load(const std::string& name, const std::vector<std::string>& sets = {}) {
  io::LoadOptions o;
  o.sets = sets;
  return io::load_scenario_file(RACSIM_SOURCE_DIR "/scenarios/thesis/" + name + ".yaml", o);
}

TEST(Siso, SampledPlantObeysItsExactZohEquivalent) {
  // y_i = α1 y_{i−1} + α2 y_{i−2} + α3 u_{i−1} + α4 u_{i−2} on racsim's own sampled run.
  const Scenario s = load("ch2_str", {"logging.period=0.01"});
  testing::CaptureSink sink;
  simulate(s, &sink);
  const auto a = model::zoh_arma(1.0, 0.5, 2.0, 0.01);
  const auto& y = sink["plant/y"];
  const auto& u = sink["input/u"];
  double worst = 0;
  for (std::size_t i = 2; i < y.size(); ++i) {
    const double pred = a[0] * y[i - 1][0] + a[1] * y[i - 2][0] + a[2] * u[i - 1][0] + a[3] * u[i - 2][0];
    worst = std::max(worst, std::abs(y[i][0] - pred));
  }
  EXPECT_LT(worst, 1e-10);
}

TEST(Siso, BothMracDesignsDriveTheErrorTowardZero) {
  for (const char* d : {"acceleration", "auxiliary"}) {
    SCOPED_TRACE(d);
    const auto early = simulate(load(std::string("ch2_mrac_") + d, {"duration=10", "metrics.settle_time=0"}), nullptr);
    testing::CaptureSink sink;
    const auto late = simulate(load(std::string("ch2_mrac_") + d), &sink);
    ASSERT_EQ(late.status, Status::completed);
    EXPECT_EQ(late.dof, 1);
    EXPECT_LT(late.metrics.max_abs_e(0), early.metrics.max_abs_e(0) / 30);  // measured ~1/60 and ~1/80
    // The estimates approach (m − k_a, d, k) = (0.7, 0.5, 2).
    const auto& est = sink["controller/mrac/estimates"];
    const auto& tru = sink["controller/mrac/true"];
    const double e0 = std::abs(est.front()[2] - tru.front()[2]), e1 = std::abs(est.back()[2] - tru.back()[2]);
    EXPECT_LT(e1, 0.5 * e0);
  }
}

TEST(Siso, StrInputWeightShrinksTheInputAndTooMuchOfItDiverges) {
  // Identifying from the wrong nominal model: a larger λ asks for less input...
  double last_u = HUGE_VAL;
  for (const char* lam : {"0", "1e-10", "1e-9", "1e-8"}) {
    const auto r = simulate(load("ch2_str", {std::string("controller.str.lambda=") + lam, "expect={}"}), nullptr);
    ASSERT_EQ(r.status, Status::completed) << lam;
    EXPECT_LT(r.metrics.max_abs_u(0), last_u) << lam;  // measured 13.3, 10.7, 3.8, 1.4 kN
    last_u = r.metrics.max_abs_u(0);
  }
  // ... and from 1e-7 on the loop diverges during the identification (racsim's finding; docs/siso.md).
  for (const char* lam : {"1e-7", "1e-6"})
    EXPECT_EQ(simulate(load("ch2_str", {std::string("controller.str.lambda=") + lam, "expect={}"}), nullptr).status,
              Status::diverged)
        << lam;
}

TEST(Siso, PlantAndSchemeMustMatch) {
  auto err = [](const std::string& yaml) {
    try {
      io::load_scenario_text(yaml, "s.yaml");
    } catch (const InputError& e) {
      return std::string(e.what());
    }
    return std::string("(no error)");
  };
  EXPECT_NE(err("plant: {type: msd}\n").find("plant type msd takes scheme str or mrac"), std::string::npos);
  EXPECT_NE(err("controller: {scheme: mrac}\n").find("schemes str and mrac are for plant type msd"), std::string::npos);
  EXPECT_NE(err("plant: {type: msd, m1: 3}\ncontroller: {scheme: mrac}\n").find("not a key of plant type msd"),
            std::string::npos);
  EXPECT_NE(err("plant: {m: 3}\n").find("a key of plant type msd"), std::string::npos);
  EXPECT_NE(err("plant: {type: msd}\ncontroller: {scheme: str}\n").find("str.theta0: required"), std::string::npos);
  EXPECT_NE(err("plant: {type: msd}\ncontroller: {scheme: mrac}\nevents: [{t: 1, param: m2, scale: 2}]\n")
                .find("expected one of m, d, k"),
            std::string::npos);
}

}  // namespace
}  // namespace racsim::sim
