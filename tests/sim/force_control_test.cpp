// The force laws in the whole loop (docs/force_control.md): the compliant wall, the contact's
// located transitions, the F/T sensor, the scheduler's delay and the force block together, against
// the closed form of analysis/force_loop.h. On a 1-DOF carriage pressed on a spring wall, the
// integral force loop completes at 0.99 of the closed form's critical gain and diverges at 1.01.
// The PUMA's press and circle (scenarios/contact/puma560_hybrid_press_circle.yaml) meets the
// claims of its header: the integral's zero static force error, and contact kept on the circle.
#include <gtest/gtest.h>

#include <string>
#include <vector>

#include "../support/capture_sink.h"
#include "racsim/analysis/force_loop.h"
#include "racsim/io/scenario_yaml.h"
#include "racsim/sim/simulation.h"

namespace racsim::sim {
namespace {

const std::string kSlider = RACSIM_SOURCE_DIR "/scenarios/contact/slider_force_loop.yaml";

Scenario load(std::vector<std::string> sets) {
  io::LoadOptions o;
  o.sets = std::move(sets);
  return io::load_scenario_file(kSlider, o);
}

TEST(ForceControl, IntegralForceLoopsCriticalGainIsTheClosedFormsOnASpringWall) {
  // The scenario's data: m = 2 kg, b = 20 N*s/m (slider.urdf), K_e = 1e5 N/m, B_e = 0, T = 2 ms,
  // one sample of delay (the task's; the sensor delivers at once). Read back from the scenario so
  // that the closed form and the run cannot drift apart.
  const Scenario s = load({});
  ASSERT_TRUE(s.environment && s.ft_sensor && s.controller.force);
  const auto& wall = s.environment->plane;
  ASSERT_TRUE(wall.has_value());
  const auto& task = *s.controller.tasks.find("feedback");
  const analysis::ForceLoop loop{2.0, 20.0, wall->K_e, wall->B_e, task.period,
                                 task.delay_samples + s.ft_sensor->delay_samples};
  const analysis::CriticalGain k = analysis::critical_force_integral_gain(loop);
  ASSERT_GT(k.Ki, 10.0);  // above the continuous loop's Routh bound b/m = 10 1/s: the hold moves it
  for (const double f : {0.5, 0.99}) {
    const RunResult r = simulate(load({"controller.force.Ki=" + std::to_string(f * k.Ki), "expect={}"}), nullptr);
    EXPECT_EQ(r.status, Status::completed) << f << " Ki* = " << f * k.Ki << ": " << r.reason;
  }
  const RunResult r = simulate(load({"controller.force.Ki=" + std::to_string(1.01 * k.Ki), "expect={}"}), nullptr);
  EXPECT_EQ(r.status, Status::diverged) << "1.01 Ki* = " << 1.01 * k.Ki;
}

TEST(ForceControl, ThePumasPressHoldsTwentyNewtonsAndKeepsContactOnTheCircle) {
  io::LoadOptions o;
  const Scenario s = io::load_scenario_file(RACSIM_SOURCE_DIR "/scenarios/contact/puma560_hybrid_press_circle.yaml", o);
  testing::CaptureSink sink;
  const RunResult r = simulate(s, &sink);
  ASSERT_EQ(r.status, Status::completed) << r.reason;
  const auto& t = sink["time"];
  const auto& F = sink["plant/contact_force"];
  const auto& contact = sink["plant/in_contact"];
  double sum = 0;
  int n = 0, losses_before_lift = 0, losses = 0;
  double touch = -1;
  for (std::size_t i = 0; i < t.size(); ++i) {
    if (touch < 0 && contact[i][0] > 0) touch = t[i][0];
    if (t[i][0] >= 2.5 && t[i][0] < 3.0) sum += F[i][2], ++n;  // the static press, before the circle
    if (i > 0 && contact[i - 1][0] > 0 && contact[i][0] == 0) {
      ++losses;
      if (t[i][0] < 5.0) ++losses_before_lift;
    }
  }
  ASSERT_GT(n, 100);
  EXPECT_GT(touch, 2.0);  // z turns to force control at 2 s, 1 mm above the table
  EXPECT_LT(touch, 2.1);  // and descends on its damping at 20 N / Kd = 5 cm/s
  EXPECT_NEAR(sum / n, 20.0, 1.0);
  EXPECT_EQ(losses_before_lift, 0);
  EXPECT_EQ(losses, 1);  // the lift-off
}

}  // namespace
}  // namespace racsim::sim
