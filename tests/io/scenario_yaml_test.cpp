// Strict scenario reading: every class of bad input names file:line:column,
// the key path, what was expected and what was found; --set; resolution;
// the resolved YAML reads back to itself; docs cover every key.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <sstream>

#include "racsim/core/error.h"
#include "racsim/io/scenario_yaml.h"
#include "racsim/model/kinematics.h"
#include "racsim/model/serial_arm.h"

namespace racsim::io {
namespace {

std::string error_of(const std::string& yaml, const std::vector<std::string>& sets = {}) {
  try {
    LoadOptions o;
    o.sets = sets;
    load_scenario_text(yaml, "s.yaml", o);
  } catch (const InputError& e) {
    return e.what();
  }
  return "(no error)";
}

struct BadCase {
  const char* name;
  const char* yaml;
  const char* where;  // expected prefix "s.yaml:L:C: key.path"
  const char* says;   // expected fragment
};

void PrintTo(const BadCase& c, std::ostream* os) { *os << c.name; }

class BadInput : public ::testing::TestWithParam<BadCase> {};

TEST_P(BadInput, IsLocatedAndExplained) {
  const auto& c = GetParam();
  const std::string msg = error_of(c.yaml);
  EXPECT_EQ(msg.rfind(c.where, 0), 0u) << msg;
  EXPECT_NE(msg.find(c.says), std::string::npos) << msg;
}

INSTANTIATE_TEST_SUITE_P(
    Classes, BadInput,
    ::testing::Values(
        BadCase{"unknown_key", "name: a\ncontroller:\n  adaptaton: {P: 3}\n", "s.yaml:3:3: controller.adaptaton:",
                "did you mean \"adaptation\""},
        BadCase{"wrong_type", "duration: ten\n", "s.yaml:1:11: duration:", "expected a positive number (s), found \"ten\""},
        BadCase{"negative_mass", "plant:\n  m2: -1\n", "s.yaml:2:7: plant.m2:", "expected a positive number (kg), found \"-1\""},
        BadCase{"non_finite", "plant:\n  l1: .inf\n", "s.yaml:2:7: plant.l1:", "expected a finite number"},
        BadCase{"nan", "duration: .nan\n", "s.yaml:1:11: duration:", "expected a finite number"},
        BadCase{"duplicate_key", "duration: 1\nname: a\nduration: 2\n", "s.yaml:3:1: duration:", "duplicate key (first at line 1"},
        BadCase{"step_not_dividing", "integrator: {step: 0.0007}\n", "s.yaml:1:20: integrator.step",
                "expected a step that divides controller.tasks.feedback.period (0.002 s, not given: the default)"},
        BadCase{"syntax", "duration: [1\n", "s.yaml:2:1:", "not valid YAML"},
        // The YAML front door (io/yaml_guard.h).
        BadCase{"alias_cycle", "a: &a [*a]\n", "s.yaml:1:8:", "an alias inside the node its anchor names"},
        BadCase{"second_document", "name: a\n---\nname: b\n", "s.yaml:2:1:", "a second YAML document"},
        BadCase{"tag", "--- !invalid{}tag scalar\n", "s.yaml:1:5:", "an explicit tag (!invalid)"},
        BadCase{"unclosed_double_quote", "name: \"abc\n", "s.yaml:1:7:", "a quoted string with no closing \""},
        BadCase{"unclosed_single_quote", "name: 'it''s\n", "s.yaml:1:7:", "a quoted string with no closing '"},
        BadCase{"alias_bomb",
                "a: &a [1,1,1,1,1,1,1,1,1,1]\nb: &b [*a,*a,*a,*a,*a,*a,*a,*a,*a,*a]\nc: &c [*b,*b,*b,*b,*b,*b,*b,*b,*b,*b]\n"
                "d: &d [*c,*c,*c,*c,*c,*c,*c,*c,*c,*c]\ne: &e [*d,*d,*d,*d,*d,*d,*d,*d,*d,*d]\nf: [*e,*e,*e]\n",
                "s.yaml:6:", "more than 200000 nodes with the aliases expanded"},
        BadCase{"too_deep", "x: [[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[]]]]]]]]]]]]]]]]]]]]]]]]]]]]]]]]]]]]"
                "]]]]]]]]]]]]]]]]]]]]]]]]]]]]]]]]\n", "s.yaml:1:", "nested more than 64 levels deep"},
        // Values the schema's ranges alone let through.
        BadCase{"unused_task", "controller: {tasks: {fedback: {period: 0.004}}}\n", "s.yaml:1:31: controller.tasks.fedback:",
                "task \"fedback\" runs no block; did you mean \"feedback\"?"},
        BadCase{"delay_range", "controller: {tasks: {feedback: {delay_samples: 1000000}}}\n",
                "s.yaml:1:48: controller.tasks.feedback.delay_samples:", "expected an integer from 0 to 1000 (samples)"},
        BadCase{"duration_below_step", "duration: 1e-300\n", "s.yaml:1:11: duration:",
                "expected a positive multiple of integrator.step"},
        BadCase{"step_above_period", "integrator: {step: 1e12}\n", "s.yaml:1:20: integrator.step:", "at most that long"},
        BadCase{"event_zero_mass", "events:\n  - {t: 1, param: m2, scale: 0}\n", "s.yaml:2:30: events.0.scale:",
                "the event leaves m2 at 0 from t = 1 s; it must stay positive"},
        BadCase{"event_negative_mass", "events:\n  - {t: 1, param: m2, add: -12}\n", "s.yaml:2:28: events.0.add:",
                "leaves m2 at -0.64"},
        BadCase{"uncountable_steps", "duration: 1e300\n", "s.yaml:1:11: duration:", "steps, more than racsim counts"},
        BadCase{"wrong_size", "plant:\n  damping: [1, 2, 3]\n", "s.yaml:2:12: plant.damping:", "expected 2 values"},
        BadCase{"bad_choice", "integrator: {method: rk5}\n", "s.yaml:1:22: integrator.method:", "did you mean \"rk45\""},
        BadCase{"bad_compression", "logging:\n  compression: gzip\n", "s.yaml:2:16: logging.compression:",
                "expected one of none, deflate, found \"gzip\""},
        BadCase{"event_param", "events:\n  - {t: 1, param: m9, scale: 2}\n", "s.yaml:2:19: events.0.param:",
                "expected one of m1, m2"},
        BadCase{"event_op", "events:\n  - {t: 1, param: m2}\n", "s.yaml:2:19: events.0.param:", "exactly one of set, scale, add"},
        BadCase{"block_not_in_scheme", "controller:\n  scheme: pd\n  integral: {K2: 1}\n", "s.yaml:3:13: controller.integral:",
                "not a block of scheme pd"},
        BadCase{"unknown_task", "controller:\n  feedback: {task: fast}\n", "s.yaml:2:20: controller.feedback.task:",
                "expected one of feedback, feedforward"},
        BadCase{"not_diagonal", "controller:\n  feedback: {K1: [[1, 2], [0, 1]]}\n", "s.yaml:2:23: controller.feedback.K1.0.1:",
                "expected a diagonal matrix"},
        BadCase{"negative_seed", "noise: {seed: -3}\n", "s.yaml:1:15: noise.seed:", "non-negative integer"},
        BadCase{"mapping_expected", "plant: 3\n", "s.yaml:1:8: plant:", "expected a mapping, found \"3\""}),
    [](const auto& info) { return std::string(info.param.name); });

TEST(SetOption, OverridesTheFileAndIsNamedInErrors) {
  const std::string yaml = "name: a\nduration: 4\n";
  LoadOptions o;
  o.sets = {"controller.adaptation.P=40", "duration=20", "controller.feedback.K1=[400, 150]"};
  const auto s = load_scenario_text(yaml, "s.yaml", o);
  EXPECT_EQ(s.controller.adaptation->P.values, std::vector<double>{40});
  EXPECT_EQ(s.duration, 20);
  EXPECT_EQ(s.controller.feedback->K1.values, (std::vector<double>{400, 150}));
  EXPECT_EQ(error_of(yaml, {"controller.adaptation.P=-1"}).rfind("--set controller.adaptation.P: expected", 0), 0u);
  EXPECT_NE(error_of(yaml, {"controller.adaptaton.P=1"}).find("did you mean \"adaptation\""), std::string::npos);
  EXPECT_NE(error_of(yaml, {"duration"}).find("expected PATH=VALUE"), std::string::npos);
  EXPECT_NE(error_of("trajectory: [{}, {}]\n", {"trajectory.5.cos=[]"}).find("--set trajectory.5.cos: trajectory.5: index out of range"),
            std::string::npos);
}

TEST(Resolve, InitialEstimatesFromThePlant) {
  const auto t = load_scenario_text("controller: {feedforward: {x0: true}}\n", "s.yaml");
  const auto& v = t.controller.feedforward->x0.values;
  ASSERT_EQ(v.size(), 7u);
  EXPECT_DOUBLE_EQ(v[0], 0.432 * 0.432 * 11.36);
  EXPECT_DOUBLE_EQ(v[6], (15.91 + 11.36) * 0.432 * 9.81 / 20);
  const auto f = load_scenario_text("controller: {feedforward: {x0: {fraction_of_true: [0.5, 0.25, 0.5, 0.25, 0.5, 0.25, 0.5]}}}\n", "s.yaml");
  EXPECT_DOUBLE_EQ(f.controller.feedforward->x0.values[1], 0.25 * v[1]);
  const auto z = load_scenario_text("name: z\n", "s.yaml");
  EXPECT_EQ(z.controller.feedforward->x0.values, std::vector<double>(7, 0.0));
  EXPECT_EQ(*z.logging.period, 0.002);
  EXPECT_EQ(*z.initial.q, (std::vector<double>{0, 0}));  // r(0) of an empty trajectory
}

std::vector<std::filesystem::path> scenario_files() {
  std::vector<std::filesystem::path> out;
  for (const auto& e : std::filesystem::recursive_directory_iterator(RACSIM_SOURCE_DIR "/scenarios"))
    if (e.path().extension() == ".yaml") out.push_back(e.path());
  return out;
}

TEST(Scenarios, EveryFileLoadsAndItsResolvedFormReadsBackToItself) {
  const auto files = scenario_files();
  ASSERT_GE(files.size(), 5u);
  for (const auto& f : files) {
    SCOPED_TRACE(f.string());
    const auto s = load_scenario_file(f.string());
    const std::string y1 = to_yaml(s);
    const std::string y2 = to_yaml(load_scenario_text(y1, "resolved"));
    EXPECT_EQ(y1, y2);
  }
}

// plant.tool (model/kinematics.h): read, written back, and its link checked against the arm's.
TEST(ScenarioTool, ATooledSerialPlantReadsAndWritesBack) {
  const std::string dh = "plant:\n  type: serial\n  dh: [[0, 0.4, 0], [0, 0.3, 0]]\n  links: [{m: 1}, {m: 1, name: hand}]\n";
  const auto s = load_scenario_text(dh + "  tool: {link: hand, xyz: [0.1, 0, 0], rpy: [0, 0, 1.5]}\n", "s.yaml");
  ASSERT_TRUE(s.plant.tool);
  EXPECT_EQ(s.plant.tool->link, "hand");
  EXPECT_EQ(s.plant.tool->rpy, (std::vector<double>{0, 0, 1.5}));
  const std::string y = to_yaml(s);
  EXPECT_NE(y.find("tool:"), std::string::npos) << y;
  EXPECT_EQ(to_yaml(load_scenario_text(y, "resolved")), y);
  EXPECT_FALSE(load_scenario_text(dh, "s.yaml").plant.tool);
  EXPECT_EQ(to_yaml(load_scenario_text(dh, "s.yaml")).find("tool:"), std::string::npos);

  const std::string unknown = error_of(dh + "  tool: {link: hnd}\n");
  EXPECT_EQ(unknown.rfind("s.yaml:5:16: plant.tool.link: ", 0), 0u) << unknown;
  EXPECT_NE(unknown.find("no link \"hnd\" in plant.dh; did you mean \"hand\"? (the arm's links: link1, hand)"),
            std::string::npos)
      << unknown;
  const std::string missing = error_of(dh + "  tool: {xyz: [0, 0, 0.1]}\n");
  EXPECT_NE(missing.find("plant.tool.link: expected the name of the link"), std::string::npos) << missing;
  const std::string length = error_of(dh + "  tool: {link: hand, xyz: [0, 0]}\n");
  EXPECT_NE(length.find("plant.tool.xyz: expected 3 values"), std::string::npos) << length;
  const std::string flexible = error_of("plant: {type: rigid2, tool: {link: a}}\n");
  EXPECT_NE(flexible.find("not a key of plant type rigid2"), std::string::npos) << flexible;
}

// task_trajectory (docs/task_space.md): read, written back and read again to the same text;
// the errors located before the run: an unreachable pose, a path through a singularity (at the
// segment and the time where it happens), no tool, with a joint trajectory, a misspelt key, a
// start away from the previous end, too few components.
const std::string kTwoLink =
    "plant: {type: serial, base: {rpy: [1.5707963267948966, 0, 0]}, dh: [[0, 0.432, 0], [0, 0.432, 0]], "
    "links: [{m: 15.91}, {m: 11.36}]TOOL}\ncontroller: {scheme: pd, feedback: {K1: [360, 105]}}\nduration: 2\n";
std::string two_link(bool tool = true) {
  std::string s = kTwoLink;
  s.replace(s.find("TOOL"), 4, tool ? ", tool: {link: link2}" : "");
  return s;
}

TEST(TaskTrajectory, ReadsWritesBackAndStartsTheArmAtTheIkSolution) {
  const std::string yaml = two_link() +
                           "task_trajectory:\n  components: [z, x]\n  ik: {q_seed: [-0.3, 1.4]}\n  segments:\n"
                           "    - {type: hold, t0: 0, t1: 0.5, pose: {xyz: [0.6, 0, 0.25]}}\n"
                           "    - {type: circle, t0: 0.5, t1: 1.5, centre: [0.5, 0, 0.25], radius: 0.1, normal: [0, 1, 0], "
                           "angle: 3.14, scaling: quintic}\n";
  const auto s = load_scenario_text(yaml, "s.yaml");
  ASSERT_TRUE(s.task_trajectory);
  EXPECT_EQ(s.task_trajectory->segments.size(), 2u);
  EXPECT_EQ(s.task_trajectory->segments[1].type, "circle");
  // initial.q resolved to the IK's solution at t = 0: the tool at the first pose.
  ASSERT_TRUE(s.initial.q);
  JVec q(2);
  q << (*s.initial.q)[0], (*s.initial.q)[1];
  const model::SerialArm arm(s.plant.arm);
  const model::Pose X = model::frame_pose(arm, q, model::tool_frame(*s.plant.arm, "link2", {0, 0, 0}, {0, 0, 0}));
  EXPECT_NEAR(X.p.x(), 0.6, 1e-12);
  EXPECT_NEAR(X.p.z(), 0.25, 1e-12);
  EXPECT_NEAR(q(0), -0.3, 0.2);  // the branch near the seed
  const std::string y1 = to_yaml(s);
  EXPECT_EQ(y1.find("\ntrajectory:"), std::string::npos) << y1;  // the IK's reference, not a joint one
  EXPECT_EQ(to_yaml(load_scenario_text(y1, "resolved")), y1);
}

TEST(TaskTrajectory, ErrorsAreLocatedBeforeTheRun) {
  const std::string seg = "task_trajectory:\n  components: [x, z]\n  segments:\n"
                          "    - {type: line, t0: 0, t1: 1, from: {xyz: [0.5, 0, 0.3]}, to: {xyz: @}}\n";
  auto with = [&](const std::string& to) { return std::string(seg).replace(seg.find('@'), 1, to); };
  // 1.2 m away: beyond the reach (0.864 m).
  const std::string far = error_of(two_link() + with("[1.2, 0, 0.3]"));
  EXPECT_EQ(far.rfind("s.yaml:7:7: task_trajectory.segments.0: the pose at t = ", 0), 0u) << far;
  EXPECT_NE(far.find("is not reachable: the inverse kinematics (x, z) did not converge in 50 iterations, residual"),
            std::string::npos)
      << far;
  // Towards the reach: sigma_min of (x, z) falls below the threshold before the end.
  const std::string singular = error_of(two_link() + with("[0.80, 0, 0.3]") + "  ik: {sigma_min: 0.1}\n");
  EXPECT_EQ(singular.rfind("s.yaml:7:7: task_trajectory.segments.0: the path passes a singularity at t = ", 0), 0u)
      << singular;
  EXPECT_NE(singular.find("below ik.sigma_min = 0.1"), std::string::npos) << singular;
  // The same path with the default threshold passes.
  EXPECT_EQ(error_of(two_link() + with("[0.80, 0, 0.3]")), "(no error)");
  // The time reported is the first instant below the threshold, on the integrator's grid.
  const auto t_at = [](const std::string& m) { return std::stod(m.substr(m.find("at t = ") + 7)); };
  const double t1 = t_at(singular);
  EXPECT_GT(t1, 0.0);
  EXPECT_LT(t1, 1.0);
  EXPECT_NEAR(t1 / 0.0005, std::round(t1 / 0.0005), 1e-6);
  const std::string no_tool = error_of(two_link(false) + with("[0.6, 0, 0.3]"));
  EXPECT_NE(no_tool.find("task_trajectory: a task trajectory needs plant.tool"), std::string::npos) << no_tool;
  const std::string both = error_of(two_link() + with("[0.6, 0, 0.3]") + "trajectory:\n  - cos: [{b: 1}]\n  - cos: [{b: 1}]\n");
  EXPECT_NE(both.find("task_trajectory: give trajectory (joint space) or task_trajectory, not both"), std::string::npos)
      << both;
  const std::string rigid2 = error_of("task_trajectory:\n  components: [x, z]\n  segments:\n"
                                      "    - {type: hold, t0: 0, t1: 1, pose: {xyz: [0.5, 0, 0.3]}}\n");
  EXPECT_NE(rigid2.find("a task trajectory is for plant type serial (found rigid2)"), std::string::npos) << rigid2;
  std::string misspelt = with("[0.6, 0, 0.3]");
  misspelt.replace(misspelt.find("from:"), 5, "form:");
  const std::string key = error_of(two_link() + misspelt);
  EXPECT_NE(key.find("task_trajectory.segments.0.form: unknown key \"form\"; did you mean \"from\"?"), std::string::npos)
      << key;
  const std::string gap = error_of(two_link() + with("[0.6, 0, 0.3]") +
                                   "    - {type: line, t0: 1, t1: 2, from: {xyz: [0.6, 0, 0.32]}, to: {xyz: [0.5, 0, 0.3]}}\n");
  EXPECT_NE(gap.find("task_trajectory.segments.1.from: the segment starts 0.02 m away"), std::string::npos) << gap;
  std::string one = with("[0.6, 0, 0.3]");
  one.replace(one.find("[x, z]"), 6, "[x]");
  const std::string rows = error_of(two_link() + one);
  EXPECT_NE(rows.find("task_trajectory.components: 1 task components (x) for an arm of 2 joints"), std::string::npos)
      << rows;
  std::string no_rows = with("[0.6, 0, 0.3]");
  no_rows.replace(no_rows.find("  components: [x, z]\n"), 21, "");
  const std::string dflt = error_of(two_link() + no_rows);
  EXPECT_NE(dflt.find("task_trajectory: an arm of 2 joints has no default task rows"), std::string::npos) << dflt;
  const std::string circle_key = error_of(two_link() + with("[0.6, 0, 0.3]").replace(seg.find("t1: 1,"), 6, "t1: 1, radius: 2,"));
  EXPECT_NE(circle_key.find("task_trajectory.segments.0.radius: not a key of a line segment"), std::string::npos)
      << circle_key;
}

// A force loop whose reference never reaches its surface (sim/task_reference.h): located at the
// reference's key before the run, with the closest approach, which equals the geometry's own
// minimum: a circle's distance to a tilted plane is n.(c - p0) - rho |projection of n on the
// circle's plane|; a held joint reference's tool point is the two-link arm's forward kinematics.
TEST(TaskTrajectory, AForceLoopWhoseReferenceNeverReachesItsSurfaceIsLocated) {
  const double a = 0.3;  // the plane's tilt about y: n = (sin a, 0, cos a)
  const Eigen::Vector3d n(std::sin(a), 0, std::cos(a)), c(0.5, 0, 0.25);
  const double rho = 0.1;
  // The circle lies in the x-z plane (its normal y), so n lies in it: the minimum is n.(c - p0) - rho.
  auto scenario = [&](double gap, const std::string& controller, bool task) {
    const Eigen::Vector3d p0 = c - (gap + rho) * n;  // the circle's lowest point is gap above the plane
    std::string y =
        "plant: {type: serial, base: {rpy: [1.5707963267948966, 0, 0]}, dh: [[0, 0.432, 0], [0, 0.432, 0]], "
        "links: [{m: 15.91}, {m: 11.36}], tool: {link: link2}}\nduration: 2\n" + controller + "\n" +
        "environment: {plane: {point: [" + std::to_string(p0.x()) + ", 0, " + std::to_string(p0.z()) +
        "], normal: [" + std::to_string(n.x()) + ", 0, " + std::to_string(n.z()) + "], K_e: 1e5}}\n" +
        "ft_sensor: {period: 0.001}\n";
    if (task)
      y += "task_trajectory:\n  components: [x, z]\n  ik: {q_seed: [-0.3, 1.4]}\n  segments:\n"
           "    - {type: circle, t0: 0.2, t1: 1.8, centre: [0.5, 0, 0.25], radius: 0.1, normal: [0, 1, 0], "
           "angle: 6.283185307179586, scaling: quintic}\n";
    else
      y += "trajectory:\n  - cos: [{a: -0.5, b: 0, omega: 0}]\n  - cos: [{a: 1.4, b: 0, omega: 0}]\n";
    return y;
  };
  const std::string hybrid =
      "controller: {scheme: hybrid, task_space: {motion: [1, 1, 0, 1, 1, 1]}, task_motion: {Kp: 100, Kd: 10}, force: {Ki: 1}}";
  const auto approach = [](const std::string& m) {
    const auto i = m.find("its closest approach is ");
    return i == std::string::npos ? -1.0 : std::stod(m.substr(i + 24));
  };
  // std::to_string keeps 6 decimals of p0: the plane as written is within 1e-6 m of the one meant.
  const std::string far = error_of(scenario(0.03, hybrid, true));
  EXPECT_EQ(far.rfind("s.yaml:7:", 0), 0u) << far;  // the task_trajectory key's line
  EXPECT_NE(far.find(": task_trajectory: the reference never reaches the surface (environment.plane) that the force "
                     "loop (scheme hybrid) is to press on"),
            std::string::npos)
      << far;
  EXPECT_NEAR(approach(far), 0.03, 2e-6) << far;
  EXPECT_NE(far.find("more than the tolerance of 0.01 m"), std::string::npos) << far;
  // Within the tolerance (a reference that stops short of the surface: the force loop closes the gap).
  EXPECT_EQ(error_of(scenario(0.009, hybrid, true)), "(no error)");
  EXPECT_EQ(error_of(scenario(-0.02, hybrid, true)), "(no error)");  // through the surface
  // No force loop: a surface that the reference misses is no mistake of the controller's.
  EXPECT_EQ(error_of(scenario(0.03, "controller: {scheme: pd, feedback: {K1: [360, 105]}}", true)), "(no error)");

  // A joint reference held at q = (-0.5, 1.4): the tool at the forward kinematics in the x-z plane.
  const double q1 = -0.5, q2 = 1.4, l = 0.432;
  const Eigen::Vector3d tool(l * std::cos(q1) + l * std::cos(q1 + q2), 0, l * std::sin(q1) + l * std::sin(q1 + q2));
  const double gap_joint = n.dot(tool - (c - (0.03 + rho) * n));
  ASSERT_GT(gap_joint, 0.01);
  const std::string joint = error_of(scenario(0.03, hybrid, false));
  EXPECT_EQ(joint.rfind("s.yaml:7:", 0), 0u) << joint;
  EXPECT_NE(joint.find(": trajectory: the reference never reaches the surface"), std::string::npos) << joint;
  EXPECT_NEAR(approach(joint), gap_joint, 2e-6) << joint;
  EXPECT_NE(joint.find("at t = 0 s"), std::string::npos) << joint;  // held: the first instant
}

TEST(Docs, ScenarioReferenceDocumentsEveryKey) {
  std::ifstream in(RACSIM_SOURCE_DIR "/docs/scenario.md");
  ASSERT_TRUE(in) << "docs/scenario.md missing";
  std::stringstream ss;
  ss << in.rdbuf();
  const std::string doc = ss.str();
  for (const auto& k : scenario_keys()) EXPECT_NE(doc.find("`" + k.path + "`"), std::string::npos) << k.path;
}

}  // namespace
}  // namespace racsim::io

namespace racsim::io {
namespace {

// A key path as the command line writes it gets the schema's unit (list items by index,
// task names by name); a gain without a unit, or an unknown path, gets none.
TEST(ScenarioKeys, AKeyPathHasTheSchemasUnit) {
  EXPECT_EQ(key_unit("trajectory.0.cos.0.omega"), "rad/s");
  EXPECT_EQ(key_unit("trajectory.1.cos.3.b"), "rad");
  EXPECT_EQ(key_unit("controller.tasks.feedforward.period"), "s");
  EXPECT_EQ(key_unit("plant.m2"), "kg");
  EXPECT_EQ(key_unit("duration"), "s");
  EXPECT_EQ(key_unit("controller.adaptation.P"), "");
  EXPECT_EQ(key_unit("trajectory.cos.omega"), "");  // no index: not a key path
  EXPECT_EQ(key_unit("no.such.key"), "");
}

}  // namespace
}  // namespace racsim::io
