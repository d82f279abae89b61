// Serial arms in the loop (plant types serial, flexible_serial) against
// independent facts: without friction or input the PUMA 560's energy drift
// falls at the integrator's order; the thesis's two-link arm as a serial plant
// gives the closed form's closed-loop run to round-off; the 6-DOF arm runs every
// rigid scheme; payload events act on the named link.
#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <iterator>

#include "../support/capture_sink.h"
#include "racsim/io/scenario_yaml.h"
#include "racsim/model/inverse_kinematics.h"
#include "racsim/model/kinematics.h"
#include "racsim/model/task_trajectory.h"
#include "racsim/model/serial_arm.h"
#include "racsim/sim/flex_report.h"
#include "racsim/sim/integrator.h"
#include "racsim/sim/loop.h"
#include "racsim/sim/simulation.h"

namespace racsim::sim {
namespace {

const std::string kSerial = RACSIM_SOURCE_DIR "/scenarios/serial/";
const std::string kThesis = RACSIM_SOURCE_DIR "/scenarios/thesis/";

Scenario load(const std::string& file, std::vector<std::string> sets = {}) {
  io::LoadOptions o;
  o.sets = std::move(sets);
  return io::load_scenario_file(file, o);
}

// |E(T) − E(0)| of the free PUMA (no friction, no input, rotor inertias kept) from a moving start.
double energy_drift(Method method, double h) {
  Scenario s = load(kSerial + "puma560_slotine_li.yaml", {"plant.drives={Jm: [200e-6, 200e-6, 200e-6, 33e-6, 33e-6, 33e-6], G: [-62.6111, 107.815, -53.7063, 76.0364, 71.923, 76.686]}"});
  const model::SerialArm arm(s.plant.arm);
  model::SerialArm::State x(12);
  x << 0.1, 0.7, 2.9, -0.4, 0.9, 0.2, 3.0, -2.4, 3.6, 6.0, -4.5, 9.0;
  const JVec u = JVec::Zero(6);
  auto energy = [&](const model::SerialArm::State& z) { return arm.energy(z.head(6), z.tail(6)); };
  const double e0 = energy(x);
  Stepper<model::SerialArm::State> st(method);
  auto f = [&](double t, const model::SerialArm::State& z) { return arm.derivatives(t, z, u); };
  const long steps = std::lround(1.0 / h);
  for (long k = 0; k < steps; ++k) st.step(f, static_cast<double>(k) * h, x, h);
  return std::abs(energy(x) - e0);
}

TEST(SerialSimulation, EnergyDriftFallsAtTheIntegratorsOrder) {
  // Dormand–Prince propagates its 5th-order solution, RK4 is 4th order: halving h divides the
  // drift by about 2^5 and 2^4.
  for (const auto& [method, order] : {std::pair{Method::rk45, 5.0}, std::pair{Method::rk4, 4.0}}) {
    const double d1 = energy_drift(method, 0.02), d2 = energy_drift(method, 0.01), d3 = energy_drift(method, 0.005);
    const double p1 = std::log2(d1 / d2), p2 = std::log2(d2 / d3);
    EXPECT_GT(d1, 1e-9) << method_name(method);  // measurable at the coarsest step
    EXPECT_NEAR(p1, order, 0.6) << method_name(method) << ": drifts " << d1 << ", " << d2 << ", " << d3;
    EXPECT_NEAR(p2, order, 0.6) << method_name(method) << ": drifts " << d1 << ", " << d2 << ", " << d3;
  }
}

// Channel ch of two runs agrees to tol (1 + its largest magnitude), row by row, in the first `cols` columns.
void expect_same_channel(testing::CaptureSink& a, testing::CaptureSink& b, const char* ch, double tol,
                         std::size_t cols) {
  const auto& x = a[ch];
  const auto& y = b[ch];
  ASSERT_EQ(x.size(), y.size()) << ch;
  double worst = 0, scale = 0;
  for (std::size_t i = 0; i < x.size(); ++i)
    for (std::size_t j = 0; j < cols; ++j)
      worst = std::max(worst, std::abs(x[i][j] - y[i][j])), scale = std::max(scale, std::abs(x[i][j]));
  EXPECT_LT(worst, tol * (1 + scale)) << ch;
}

TEST(SerialSimulation, TheTwoLinkSerialPlantRunsAsTheClosedForm) {
  // The same controller on both: Slotine–Li with the true estimates held (P = 0), so W x̄ is the
  // exact M a + C v + D v + g for either regressor; and PD. The runs agree to round-off.
  const std::vector<std::pair<std::vector<std::string>, std::vector<std::string>>> cases = {
      {{"controller.adaptation.P=0", "controller.feedforward.x0=true"},
       {"controller.adaptation.P=0", "controller.feedforward.x0=true"}},
      {{"controller={scheme: pd, lambda: 20, feedback: {K1: [600, 225]}}"},
       {"controller={scheme: pd, lambda: 20, feedback: {K1: [600, 225]}}"}}};
  for (const auto& [closed_sets, serial_sets] : cases) {
    const Scenario closed = load(kThesis + "ch3_slotine_single_zero.yaml", closed_sets);
    const Scenario serial = load(kSerial + "two_link_thesis_slotine_li.yaml", serial_sets);
    testing::CaptureSink a, b;
    const RunResult ra = simulate(closed, &a), rb = simulate(serial, &b);
    ASSERT_EQ(ra.status, Status::completed);
    ASSERT_EQ(rb.status, Status::completed);
    for (const char* ch : {"plant/q", "plant/qd", "input/u"}) expect_same_channel(a, b, ch, 1e-9, 2);
  }
}

TEST(SerialSimulation, TheFlexibleTwoLinkSerialPlantRunsAsTheClosedFormAndHasItsDesignReport) {
  // Chapter 6 case A with the searched gains, the feedforward at the true estimates held (P = 0),
  // no saturation: flexible2 and its flexible_serial form give the same run to round-off, and the
  // same design report.
  const std::vector<std::string> sets = {"duration=3", "controller.adaptation.P=0", "controller.feedforward.x0=true",
                                         "saturation=.inf", "expect={}"};
  const Scenario closed = load(kThesis + "ch6_case_a_tuned.yaml", sets);
  const Scenario serial = load(kSerial + "two_link_flexible.yaml", sets);
  testing::CaptureSink a, b;
  const RunResult ra = simulate(closed, &a), rb = simulate(serial, &b);
  ASSERT_EQ(ra.status, Status::completed);
  ASSERT_EQ(rb.status, Status::completed);
  for (const char* ch : {"plant/q", "plant/qa", "plant/v", "input/u"}) expect_same_channel(a, b, ch, 1e-8, 2);
  const FlexReport r1 = flex_report(closed), r2 = flex_report(serial);
  ASSERT_EQ(r2.held.size(), 2u);
  EXPECT_NEAR(r1.held[0].spectral_radius, r2.held[0].spectral_radius, 1e-12);
  EXPECT_NEAR(r1.coupled_start.spectral_radius, r2.coupled_start.spectral_radius, 1e-9);
  EXPECT_NEAR(r1.coupled_worst.spectral_radius, r2.coupled_worst.spectral_radius, 1e-9);
}

TEST(SerialSimulation, TheDesignReportOfAThreeJointFlexibleArmAgreesWithItsRuns) {
  // A planar three-link arm with flexible joints (the thesis's actuators on every joint), the
  // link-side PD and the compensator: the whole-loop verdict (3 joints, all tasks, ZOH and delays)
  // against the nonlinear plant, on both sides of the boundary.
  const std::string yaml = R"(name: three_link_flexible
duration: 3
plant:
  type: flexible_serial
  base: {rpy: [1.5707963267948966, 0, 0]}
  dh: [[0, 0.432, 0], [0, 0.432, 0], [0, 0.2, 0]]
  links: [{m: 15.91}, {m: 11.36}, {m: 3}]
  drives: {B: [10.8, 3.2, 1]}
  N: 100
  Ja: 0.005
  Ba: 0.02
  Kc: 100
  Fc: 50
  kf: 50
trajectory: [{cos: [{b: -1, omega: 3}]}, {cos: [{b: -1, omega: 2.5}]}, {cos: [{b: -0.5, omega: 2}]}]
controller:
  scheme: composite
  prestart: true
  lambda: 18
  tasks: {feedback: {period: 0.002}, flexibility: {period: 0.001}}
  feedback: {K1: [300, 120, 30]}
  flexibility: {Kcv: 220, Kcp: 9000, P6: 300, Knc: 100}
integrator: {step: 0.001}
)";
  // Worst radii along the reference: 0.995, 0.991 (stable); 1.17, 1.37 (unstable).
  for (const auto& [K1, stable] : {std::pair{"[150, 60, 15]", true}, std::pair{"[300, 120, 30]", true},
                                   std::pair{"[600, 240, 60]", false}, std::pair{"[1500, 600, 150]", false}}) {
    io::LoadOptions o;
    o.sets = {std::string("controller.feedback.K1=") + K1};
    const Scenario s = io::load_scenario_text(yaml, "three.yaml", o);
    const FlexReport r = flex_report(s);
    ASSERT_EQ(r.held.size(), 3u);
    EXPECT_TRUE(r.held[2].stable());
    EXPECT_EQ(r.coupled_worst.stable(), stable) << K1 << ": radius " << r.coupled_worst.spectral_radius;
    const RunResult run = simulate(s, nullptr);
    EXPECT_EQ(run.status, stable ? Status::completed : Status::diverged) << K1 << ": " << run.reason;
  }
}

TEST(SerialSimulation, EveryRigidSchemeRunsOnSixJoints) {
  const std::string k6 = "[100, 150, 50, 4, 4, 2]";
  const std::vector<std::vector<std::string>> controllers = {
      {"controller={scheme: pd, tasks: {feedback: {period: 0.001}}, feedback: {K1: " + k6 + "}}"},
      {"controller={scheme: pid, tasks: {feedback: {period: 0.001}}, feedback: {K1: " + k6 + "}, integral: {K2: 2}}"},
      {"controller.adaptation.P=0.2"},
      {"controller={scheme: two_norm, tasks: {feedback: {period: 0.001}, feedforward: {period: 0.001}}, "
       "feedforward: {regressor: base, rho: 5}, adaptation: {P: 0.2}, feedback: {K1: " + k6 + "}, "
       "adaptive_feedback: [{Pf: 20, K3: 2, P4: 0.5}]}"},
      {"controller={scheme: robust, tasks: {feedback: {period: 0.001}, feedforward: {period: 0.005}}, "
       "feedforward: {rho: 5}, adaptation: {P: 0.2, P2: 0.005}, feedback: {K1: " + k6 + "}, "
       "adaptive_feedback: [{Pf: 20, K3: 2, P4: 0.5}]}"},
      {"controller={scheme: decentralized, tasks: {feedback: {period: 0.001}}, feedback: {K1: " + k6 + "}, "
       "adaptive_feedback: [{Pf: 20, K3: 2, P4: 0.5}]}"},
      {"controller={scheme: composite, tasks: {feedback: {period: 0.001}, feedforward: {period: 0.001}}, "
       "feedforward: {regressor: standard}, adaptation: {P: 0.2}, feedback: {K1: " + k6 + "}}"}};
  for (const auto& sets : controllers) {
    std::vector<std::string> all = sets;
    all.push_back("duration=2");
    const Scenario s = load(kSerial + "puma560_slotine_li.yaml", all);
    const RunResult r = simulate(s, nullptr);
    EXPECT_EQ(r.status, Status::completed) << sets[0] << ": " << r.reason;
    EXPECT_EQ(r.dof, 6);
    EXPECT_LT(r.metrics.max_abs_e.maxCoeff(), 0.2) << sets[0];
  }
}

TEST(SerialSimulation, PayloadEventsActOnTheNamedLink) {
  // The 2 kg payload on link 6 from 2 s to 5 s: the logged masses follow, the others stay.
  const Scenario s = load(kSerial + "puma560_slotine_li.yaml", {"duration=6", "controller.adaptation.P=0.2"});
  testing::CaptureSink sink;
  simulate(s, &sink);
  const auto& m = sink["plant/m"];
  const auto& t = sink["time"];
  for (std::size_t i = 0; i < t.size(); ++i) {
    const double want = (t[i][0] >= 2 && t[i][0] < 5) ? 2.09 : 0.09;
    ASSERT_NEAR(m[i][5], want, 1e-12) << "t = " << t[i][0];
    ASSERT_DOUBLE_EQ(m[i][1], 17.4);
  }
}

TEST(SerialSimulation, ATooledArmLogsTheToolsPoseAndSigmaMin) {
  // plant.tool on link 6: every row's logged pose and sigma_min are the kinematics' at that row's
  // logged q; the other datasets are those of the run without the tool, bit for bit.
  const std::vector<std::string> base = {"duration=1", "controller.adaptation.P=0.2"};
  std::vector<std::string> tooled = base;
  tooled.push_back("plant.tool={link: link6, xyz: [0, 0.02, 0.15], rpy: [0.1, -0.2, 0.3]}");
  const Scenario s = load(kSerial + "puma560_slotine_li.yaml", tooled);
  testing::CaptureSink sink, plain;
  ASSERT_EQ(simulate(s, &sink).status, Status::completed);
  ASSERT_EQ(simulate(load(kSerial + "puma560_slotine_li.yaml", base), &plain).status, Status::completed);
  EXPECT_FALSE(plain.has("plant/tool_p"));
  EXPECT_FALSE(plain.has("plant/sigma_min"));
  for (const char* ch : {"plant/q", "plant/qd", "input/u", "error/e"}) EXPECT_EQ(sink[ch], plain[ch]) << ch;
  const model::SerialArm arm(s.plant.arm);
  const model::ToolFrame tool = model::tool_frame(*s.plant.arm, "link6", Eigen::Vector3d(0, 0.02, 0.15),
                                                  Eigen::Vector3d(0.1, -0.2, 0.3));
  ASSERT_GT(sink.rows(), 100u);
  for (std::size_t r = 0; r < sink.rows(); ++r) {
    JVec q(6);
    for (int i = 0; i < 6; ++i) q(i) = sink["plant/q"][r][i];
    model::Jacobian J;
    model::Pose pose;
    model::jacobian(arm, q, tool, J, &pose);
    for (int i = 0; i < 3; ++i) {
      ASSERT_EQ(sink["plant/tool_p"][r][i], pose.p(i)) << "row " << r;
      for (int k = 0; k < 3; ++k) ASSERT_EQ(sink["plant/tool_R"][r][3 * i + k], pose.R(i, k)) << "row " << r;
    }
    ASSERT_EQ(sink["plant/sigma_min"][r][0], model::sigma_min(J)) << "row " << r;
    ASSERT_GT(sink["plant/sigma_min"][r][0], 0.0);
  }
}

TEST(SerialSimulation, ImpedanceControlDeflectsAsLoadOverStiffness) {
  // The law is a spring: its error is the load (friction, inertia) over the stiffness, so doubling
  // K (and D, keeping the damping's share) halves every joint's largest error. The loads do not
  // depend on the gains to first order; the ratio is 1/2 within 20 %.
  const std::string file = RACSIM_SOURCE_DIR "/scenarios/contact/puma560_impedance_free.yaml";
  const Scenario s1 = load(file, {"duration=4"});
  const Scenario s2 = load(file, {"duration=4", "controller.impedance.K=[20000, 20000, 20000, 400, 400, 400]",
                                  "controller.impedance.D=[800, 800, 800, 16, 16, 16]"});
  const RunResult r1 = simulate(s1, nullptr), r2 = simulate(s2, nullptr);
  ASSERT_EQ(r1.status, Status::completed) << r1.reason;
  ASSERT_EQ(r2.status, Status::completed) << r2.reason;
  for (int i = 0; i < 6; ++i) {
    const double ratio = r2.metrics.max_abs_e(i) / r1.metrics.max_abs_e(i);
    EXPECT_GT(ratio, 0.4) << "joint " << i + 1;
    EXPECT_LT(ratio, 0.6) << "joint " << i + 1;
  }
}

TEST(SerialSimulation, ProjectedJointSignalsKeepTheMotionDirectionsOnly) {
  // controller.task_space.project: with every direction a motion direction, P = J⁻¹ I J = I (to the
  // damping's 1e-8, on a path away from the wrist's singularity): the run is the plain Slotine-Li
  // run; with z a force direction and no force loop, nothing corrects the tool's height: the
  // errors grow.
  const std::string file = RACSIM_SOURCE_DIR "/scenarios/contact/puma560_impedance_free.yaml";
  const std::vector<std::string> base = {"duration=2", "expect={}"};
  auto with = [&](const std::string& motion) {
    std::vector<std::string> sets = base;
    sets.push_back("controller={scheme: composite, tasks: {feedback: {period: 0.001}, feedforward: {period: 0.001}}, "
                   "feedforward: {regressor: base}, adaptation: {P: 0.2}, feedback: {K1: [100, 150, 50, 4, 4, 2]}, "
                   "task_space: {project: true, motion: " + motion + "}}");
    return simulate(load(file, sets), nullptr);
  };
  std::vector<std::string> plain = base;
  plain.push_back("controller={scheme: composite, tasks: {feedback: {period: 0.001}, feedforward: {period: 0.001}}, "
                  "feedforward: {regressor: base}, adaptation: {P: 0.2}, feedback: {K1: [100, 150, 50, 4, 4, 2]}}");
  const RunResult r0 = simulate(load(file, plain), nullptr);
  const RunResult all = with("[1, 1, 1, 1, 1, 1]"), no_z = with("[1, 1, 0, 1, 1, 1]");
  ASSERT_EQ(r0.status, Status::completed) << r0.reason;
  ASSERT_EQ(all.status, Status::completed) << all.reason;
  for (int i = 0; i < 6; ++i)
    EXPECT_NEAR(all.metrics.max_abs_e(i), r0.metrics.max_abs_e(i), 1e-4 * r0.metrics.max_abs_e(i)) << i;
  EXPECT_GT(no_z.metrics.max_abs_e.maxCoeff(), 2 * r0.metrics.max_abs_e.maxCoeff());
}

TEST(SerialSimulation, TaskSpaceSchemesNeedASerialArmWithATool) {
  std::ifstream in(RACSIM_SOURCE_DIR "/scenarios/contact/puma560_impedance_free.yaml");
  std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  const auto at = text.find("  tool: {link: link6");
  ASSERT_NE(at, std::string::npos);
  text.erase(at, text.find('\n', at) + 1 - at);  // the arm without its tool
  try {
    io::load_scenario_text(text, "untooled.yaml");
    FAIL() << "loaded a task-space scheme without a tool";
  } catch (const std::exception& e) {
    EXPECT_NE(std::string(e.what()).find("need plant type serial with a plant.tool"), std::string::npos) << e.what();
  }
}

// task_trajectory (docs/task_space.md): the run's reference is the IK's. Every logged row: the
// reference pose is the task trajectory's at the row's time; the forward kinematics of the
// logged r is that pose; error/tool_p is the reference minus the true tool position (plant/tool_p);
// and the tool follows its path within 1.5 mm once the estimate has learnt gravity.
TEST(TaskTrajectory, TheRunFollowsTheToolsPathThroughTheInverseKinematics) {
  const Scenario s = load(kSerial + "two_link_task_circle.yaml", {"duration=2"});
  ASSERT_TRUE(s.task_trajectory);
  testing::CaptureSink sink;
  ASSERT_EQ(simulate(s, &sink).status, Status::completed);
  for (const char* ch : {"reference/tool_p", "reference/tool_R", "error/tool_p"}) ASSERT_TRUE(sink.has(ch)) << ch;
  const model::TaskTrajectory traj(s.task_trajectory->segments);
  const model::SerialArm arm(s.plant.arm);
  const model::ToolFrame tool = model::tool_frame(*s.plant.arm, "link2", Eigen::Vector3d::Zero(), Eigen::Vector3d::Zero());
  double worst_fk = 0, worst_tool = 0;
  ASSERT_GT(sink.rows(), 900u);
  for (std::size_t r = 0; r < sink.rows(); ++r) {
    const double t = sink["time"][r][0];
    const model::TaskPoint X = traj.at(t);
    JVec ref(2);
    ref << sink["reference/r"][r][0], sink["reference/r"][r][1];
    const model::Pose fk = model::frame_pose(arm, ref, tool);
    for (int i = 0; i < 3; ++i) {
      ASSERT_EQ(sink["reference/tool_p"][r][static_cast<std::size_t>(i)], X.pose.p(i)) << "row " << r;
      ASSERT_NEAR(sink["error/tool_p"][r][static_cast<std::size_t>(i)],
                  sink["reference/tool_p"][r][static_cast<std::size_t>(i)] - sink["plant/tool_p"][r][static_cast<std::size_t>(i)],
                  1e-15);
    }
    worst_fk = std::max(worst_fk, std::max(std::abs(fk.p.x() - X.pose.p.x()), std::abs(fk.p.z() - X.pose.p.z())));
    if (t >= 0.5) {
      const auto& e = sink["error/tool_p"][r];
      worst_tool = std::max(worst_tool, std::sqrt(e[0] * e[0] + e[1] * e[1] + e[2] * e[2]));
    }
  }
  EXPECT_LT(worst_fk, 1e-12);
  EXPECT_LT(worst_tool, 1.5e-3);
  EXPECT_GT(worst_tool, 1e-5);  // the arm is not on its reference exactly: the channel measures
}

// The analysis layer's twin loops (sim/loop.h): a loop assigned from another mid-run (the IK's
// warm start copied with the rest) continues with the same bits as the original.
TEST(TaskTrajectory, AnAssignedLoopContinuesWithTheSameBits) {
  const Scenario s = load(kSerial + "two_link_task_circle.yaml", {"duration=1.5"});
  auto a = make_loop(s);
  ASSERT_TRUE(a->advance(0, 1200, true));
  auto b = a->twin();
  b->assign(*a);
  ASSERT_TRUE(a->advance(1200, 600, true));
  ASSERT_TRUE(b->advance(1200, 600, true));
  std::vector<double> xa(static_cast<std::size_t>(a->size())), xb(xa.size());
  a->get(xa.data());
  b->get(xb.data());
  EXPECT_EQ(xa, xb);
}

}  // namespace
}  // namespace racsim::sim
