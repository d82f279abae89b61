// The force laws in the whole loop (docs/force_control.md): the compliant wall, the contact's
// located transitions, the F/T sensor, the scheduler's delay and the force block together, against
// the closed form of analysis/force_loop.h. On a 1-DOF carriage pressed on a spring wall, the
// integral force loop completes at 0.99 of the closed form's critical gain and diverges at 1.01.
// The PUMA's press and circle (scenarios/contact/puma560_hybrid_press_circle.yaml) meets the
// claims of its header: the integral's zero static force error, and contact kept on the circle.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

#include "../support/capture_sink.h"
#include "racsim/analysis/force_loop.h"
#include "racsim/io/scenario_yaml.h"
#include "racsim/core/error.h"
#include "racsim/model/kinematics.h"
#include "racsim/model/serial_arm.h"
#include "racsim/sim/expect.h"
#include "racsim/sim/simulation.h"

namespace racsim::sim {
namespace {

const std::string kSlider = RACSIM_SOURCE_DIR "/scenarios/contact/slider_force_loop.yaml";

Scenario load(std::vector<std::string> sets) {
  io::LoadOptions o;
  o.sets = std::move(sets);
  return io::load_scenario_file(kSlider, o);
}

// A contact scenario with a log row at every instant (the 0.5 ms integrator step), run to completion.
Scenario logged(const char* file, std::vector<std::string> sets) {
  io::LoadOptions o;
  o.sets = std::move(sets);
  o.sets.push_back("logging.period=0.0005");
  return io::load_scenario_file(std::string(RACSIM_SOURCE_DIR "/scenarios/contact/") + file, o);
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
  ASSERT_GT(k.gain, 10.0);  // above the continuous loop's Routh bound b/m = 10 1/s: the hold moves it
  for (const double f : {0.5, 0.99}) {
    const RunResult r = simulate(load({"controller.force.Ki=" + std::to_string(f * k.gain), "expect={}"}), nullptr);
    EXPECT_EQ(r.status, Status::completed) << f << " Ki* = " << f * k.gain << ": " << r.reason;
  }
  const RunResult r = simulate(load({"controller.force.Ki=" + std::to_string(1.01 * k.gain), "expect={}"}), nullptr);
  EXPECT_EQ(r.status, Status::diverged) << "1.01 Ki* = " << 1.01 * k.gain;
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

// The contact metrics (sim/metrics.h) are their definitions evaluated on the log: with a row at
// every integrator instant, the force error |F_d,z + f_z| over the rows in contact while z is a
// force direction (2 s to 5 s), the free directions' error |S (p_r − p)| over every row, the peak
// |f| and the 1 → 0 transitions of plant/in_contact, all recomputed here from the logged channels.
TEST(ForceControl, TheContactMetricsAreTheirDefinitionsOnTheLoggedRows) {
  const Scenario s = logged("puma560_hybrid_press_circle.yaml", {"duration=5.8", "metrics.settle_time=0.25"});
  testing::CaptureSink sink;
  const RunResult r = simulate(s, &sink);
  ASSERT_EQ(r.status, Status::completed) << r.reason;
  ASSERT_TRUE(r.metrics.contact);
  const auto &t = sink["time"], &F = sink["plant/contact_force"], &in = sink["plant/in_contact"];
  const auto &p = sink["plant/tool_p"], &pr = sink["reference/tool_p"];
  ASSERT_EQ(t.size(), static_cast<std::size_t>(std::lround(5.8 / 0.0005)) + 1);  // every instant is a row
  double f_max = 0, f_sum = 0, x_max = 0, x_sum = 0, peak = 0, losses = 0;
  long f_n = 0, x_n = 0;
  for (std::size_t i = 0; i < t.size(); ++i) {
    const double ti = t[i][0];
    peak = std::max(peak, std::sqrt(F[i][0] * F[i][0] + F[i][1] * F[i][1] + F[i][2] * F[i][2]));
    if (i > 0 && in[i - 1][0] > 0 && in[i][0] == 0) ++losses;
    if (ti < 0.25) continue;
    const bool z_force = ti >= 2.0 - 2e-9 && ti < 5.0 - 5e-9;  // the phases' instants (control/task_space.h)
    double e2 = 0;
    for (int k = 0; k < (z_force ? 2 : 3); ++k) e2 += (pr[i][k] - p[i][k]) * (pr[i][k] - p[i][k]);
    x_max = std::max(x_max, std::sqrt(e2)), x_sum += e2, ++x_n;
    if (z_force && in[i][0] > 0) {
      const double e = std::abs(-20.0 + F[i][2]);  // F_d,z − F_a,z with F_a = −f
      f_max = std::max(f_max, e), f_sum += e * e, ++f_n;
    }
  }
  ASSERT_GT(f_n, 4000);
  const auto& m = r.metrics;
  EXPECT_NEAR(m.force_error_max, f_max, 1e-9 * f_max);
  EXPECT_NEAR(m.force_error_rms, std::sqrt(f_sum / static_cast<double>(f_n)), 1e-9 * f_max);
  EXPECT_NEAR(m.free_error_max, x_max, 1e-9 * x_max);
  EXPECT_NEAR(m.free_error_rms, std::sqrt(x_sum / static_cast<double>(x_n)), 1e-9 * x_max);
  EXPECT_NEAR(m.impact_peak, peak, 1e-9 * peak);
  EXPECT_EQ(m.contact_losses, losses);
  EXPECT_EQ(losses, 1);  // the lift-off
  // A run without an environment has no contact metrics in its table.
  io::LoadOptions free;
  free.sets = {"duration=0.2"};
  EXPECT_FALSE(simulate(io::load_scenario_file(RACSIM_SOURCE_DIR "/scenarios/serial/puma560_slotine_li.yaml", free),
                        nullptr).metrics.contact);
}

// The same for a joint reference without a task space (the PUMA pressed by its joint-space law,
// scenarios/contact/puma560_press.yaml): the free error is the whole |p_r − p|, p_r the forward
// kinematics of the logged r; no force direction, so no force error.
TEST(ForceControl, TheContactMetricsOfAJointReferenceAreItsForwardKinematicsError) {
  const Scenario s = logged("puma560_press.yaml", {"duration=2", "metrics.settle_time=0.5"});
  testing::CaptureSink sink;
  const RunResult r = simulate(s, &sink);
  ASSERT_EQ(r.status, Status::completed) << r.reason;
  const model::SerialArm arm(s.plant.arm);
  const model::ToolFrame tool =
      model::tool_frame(*s.plant.arm, "link6", Eigen::Vector3d(0, 0, 0.1), Eigen::Vector3d::Zero());
  const auto &t = sink["time"], &p = sink["plant/tool_p"], &q_ref = sink["reference/r"];
  double x_max = 0, x_sum = 0;
  long n = 0;
  for (std::size_t i = 0; i < t.size(); ++i) {
    if (t[i][0] < 0.5) continue;
    const JVec ref = Eigen::Map<const JVec>(q_ref[i].data(), 6);
    const Eigen::Vector3d e = model::frame_pose(arm, ref, tool).p - Eigen::Vector3d(p[i][0], p[i][1], p[i][2]);
    x_max = std::max(x_max, e.norm()), x_sum += e.squaredNorm(), ++n;
  }
  ASSERT_GT(n, 2000);
  EXPECT_NEAR(r.metrics.free_error_max, x_max, 1e-9 * x_max);
  EXPECT_NEAR(r.metrics.free_error_rms, std::sqrt(x_sum / static_cast<double>(n)), 1e-9 * x_max);
  EXPECT_TRUE(std::isnan(r.metrics.force_error_rms));
  EXPECT_GT(r.metrics.impact_peak, 20.0);  // pressed from 1.175 s
}

TEST(ForceControl, AContactMetricsExpectationNeedsAnEnvironment) {
  io::LoadOptions o;
  o.sets = {"expect={contact_losses: {below: 1}}"};
  try {
    io::load_scenario_file(RACSIM_SOURCE_DIR "/scenarios/serial/puma560_slotine_li.yaml", o);
    FAIL() << "loaded a contact expectation without an environment";
  } catch (const InputError& e) {
    const std::string m = e.what();
    EXPECT_NE(m.find("expect.contact_losses"), std::string::npos) << m;
    EXPECT_NE(m.find("needs an environment"), std::string::npos) << m;
  }
  // With one, the statement is checked: the slider never leaves its wall, and its loop is not exact.
  const RunResult r = simulate(load({}), nullptr);
  EXPECT_TRUE(check_expectations(*load({"expect={contact_losses: {below: 0.5}}"}).expect, r).empty());
  EXPECT_EQ(check_expectations(*load({"expect={force_error_rms: {below: 1e-9}}"}).expect, r).size(), 1u);
}

}  // namespace
}  // namespace racsim::sim
