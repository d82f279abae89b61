// Serial arms read from URDF files and DH tables (io/urdf_reader.h,
// model/serial_description.h): the shipped PUMA 560 as URDF and as DH table
// give the same dynamics; URDF details (fixed joints folded in, prismatic
// joints, <dynamics>); bad robot descriptions are InputErrors naming the file
// and the element or table row; physically odd data are warnings naming the link.
#include <gtest/gtest.h>

#include <chrono>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <random>

#include "racsim/core/error.h"
#include "racsim/io/scenario_yaml.h"
#include "racsim/io/urdf_reader.h"
#include "racsim/model/serial_arm.h"
#include "racsim/model/serial_description.h"

namespace racsim::io {
namespace {

namespace fs = std::filesystem;

const std::string kSerial = RACSIM_SOURCE_DIR "/scenarios/serial/";

// The test program's folder for its URDF files, removed when the program ends.
const fs::path& scratch() {
  static const struct Dir {
    fs::path p = fs::temp_directory_path() / ("racsim_urdf_" + std::to_string(::getpid()));
    Dir() { fs::create_directories(p); }
    ~Dir() {
      std::error_code ec;
      fs::remove_all(p, ec);
    }
  } dir;
  return dir.p;
}

// A URDF file of its own.
std::string write_urdf(const std::string& name, const std::string& body) {
  const fs::path p = scratch() / (name + ".urdf");
  std::ofstream(p) << "<?xml version=\"1.0\"?>\n<robot name=\"" << name << "\">\n" << body << "</robot>\n";
  return p.string();
}

std::string inertial(double m, const std::string& xyz = "0 0 0", double ixx = 0.01, double iyy = 0.01,
                     double izz = 0.01) {
  return "    <inertial><origin xyz=\"" + xyz + "\"/><mass value=\"" + std::to_string(m) + "\"/><inertia ixx=\"" +
         std::to_string(ixx) + "\" iyy=\"" + std::to_string(iyy) + "\" izz=\"" + std::to_string(izz) +
         "\" ixy=\"0\" iyz=\"0\" ixz=\"0\"/></inertial>\n";
}
std::string link(const std::string& name, const std::string& inner = inertial(1)) {
  return "  <link name=\"" + name + "\">\n" + inner + "  </link>\n";
}
std::string joint(const std::string& name, const std::string& type, const std::string& parent,
                  const std::string& child, const std::string& extra = "") {
  return "  <joint name=\"" + name + "\" type=\"" + type + "\"><parent link=\"" + parent + "\"/><child link=\"" +
         child + "\"/><origin xyz=\"0 0 0.5\"/><axis xyz=\"0 1 0\"/>" + extra + "</joint>\n";
}

std::string error_of(const std::string& path) {
  try {
    std::vector<std::string> w;
    read_urdf(path, &w);
  } catch (const InputError& e) {
    return e.what();
  }
  return "(no error)";
}

TEST(Urdf, ThePumaFromItsUrdfHasTheDynamicsOfItsDhTable) {
  const sim::Scenario dh = load_scenario_file(kSerial + "puma560_slotine_li.yaml");
  const sim::Scenario urdf = load_scenario_file(kSerial + "puma560_urdf_slotine_li.yaml");
  ASSERT_TRUE(dh.plant.arm && urdf.plant.arm);
  const model::SerialArm a(dh.plant.arm), b(urdf.plant.arm);
  ASSERT_EQ(b.dof(), 6);
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> U(-1, 1);
  for (int trial = 0; trial < 100; ++trial) {
    JVec q(6), qd(6), qdd(6);
    for (int i = 0; i < 6; ++i) q(i) = M_PI * U(rng), qd(i) = 2 * U(rng), qdd(i) = 5 * U(rng);
    const double scale = 1 + a.inverse_dynamics(q, qd, qdd).cwiseAbs().maxCoeff();
    EXPECT_LT((a.inverse_dynamics(q, qd, qdd) - b.inverse_dynamics(q, qd, qdd)).cwiseAbs().maxCoeff(), 1e-12 * scale);
    EXPECT_LT((a.mass_matrix(q) - b.mass_matrix(q)).cwiseAbs().maxCoeff(), 1e-12 * scale);
    EXPECT_LT((a.coriolis(q, qd) - b.coriolis(q, qd)).cwiseAbs().maxCoeff(), 1e-12 * scale);
    EXPECT_LT((a.gravity_torque(q) - b.gravity_torque(q)).cwiseAbs().maxCoeff(), 1e-12 * scale);
  }
}

TEST(Urdf, ThePublishedPumaLinkOneIsUsableWithWarnings) {
  // SPEC 9: link 1 has m = 0 and an inertia that breaks the triangle inequality.
  for (const char* file : {"puma560_slotine_li.yaml", "puma560_urdf_slotine_li.yaml"}) {
    const sim::Scenario s = load_scenario_file(kSerial + file);
    std::string all;
    for (const auto& w : s.warnings) all += w + "\n";
    EXPECT_NE(all.find("link link1: zero mass"), std::string::npos) << file << ": " << all;
    EXPECT_NE(all.find("link link1: its inertia breaks the triangle inequality"), std::string::npos) << all;
    // Link 3's published inertia breaks it too: 0.086 > 0.0125 + 0.066 (the consensus set's own).
    EXPECT_NE(all.find("link link3: its inertia breaks the triangle inequality"), std::string::npos) << all;
    EXPECT_EQ(all.find("link2"), std::string::npos) << all;
  }
}

TEST(Urdf, FixedJointsAreFoldedIntoTheChain) {
  // world -fixed-> base -revolute(y)-> arm -fixed-> tool: the tool's 2 kg lumps into the arm.
  const std::string p = write_urdf(
      "folded", link("world", "") + link("base", "") + link("arm", inertial(1, "0 0 0.5")) +
                    link("tool", inertial(2, "0 0 0.25")) + joint("mount", "fixed", "world", "base") +
                    joint("j1", "revolute", "base", "arm", "<limit lower=\"-1\" upper=\"1\" effort=\"10\" velocity=\"2\"/>") +
                    joint("flange", "fixed", "arm", "tool"));
  std::vector<std::string> w;
  const auto d = std::make_shared<const model::SerialDescription>(read_urdf(p, &w));
  ASSERT_EQ(d->dof(), 1);
  EXPECT_EQ(d->links[0].name, "arm");
  EXPECT_DOUBLE_EQ(d->links[0].m, 3.0);
  ASSERT_TRUE(d->links[0].lower && d->links[0].effort);
  EXPECT_DOUBLE_EQ(*d->links[0].upper, 1.0);
  // About the y axis: the arm's centre of mass 0.5 above the joint, the tool's 0.5 + 0.25; at an angle q
  // from the vertical the torque that holds them is g0 (1·0.5 + 2·0.75) sin q in magnitude.
  const model::SerialArm arm(d);
  JVec q(1);
  q << 0.3;
  EXPECT_NEAR(std::abs(arm.gravity_torque(q)(0)), 9.81 * 2.0 * std::sin(0.3), 1e-12);
}

TEST(Urdf, AFixedSubtreeLumpsWhole) {
  // arm -fixed-> flange (0.5 kg) -fixed-> tool (2 kg): both lump into the arm. Each joint's origin is
  // 0.5 up its parent's frame: the arm's centre of mass at 0.5 above j1, the flange's at 0.5, the
  // tool's at 1.0 + 0.25; holding them at q from the vertical takes g0 (0.5 + 0.25 + 2.5) sin q.
  const std::string p =
      write_urdf("subtree", link("base", "") + link("arm", inertial(1, "0 0 0.5")) + link("flange", inertial(0.5)) +
                                link("tool", inertial(2, "0 0 0.25")) + joint("j1", "continuous", "base", "arm") +
                                joint("f", "fixed", "arm", "flange") + joint("t", "fixed", "flange", "tool"));
  std::vector<std::string> w;
  const auto d = std::make_shared<const model::SerialDescription>(read_urdf(p, &w));
  ASSERT_EQ(d->dof(), 1);
  EXPECT_DOUBLE_EQ(d->links[0].m, 3.5);
  JVec q(1);
  q << 0.3;
  EXPECT_NEAR(std::abs(model::SerialArm(d).gravity_torque(q)(0)), 9.81 * 3.25 * std::sin(0.3), 1e-12);
}

TEST(Urdf, AMixedChainOfTiltedRevoluteAndPrismaticJointsOnATurnedBaseKeepsItsEnergyBalance) {
  // Four joints, revolute and prismatic, axes and inertial frames tilted, a base pose: the recursive
  // dynamics must agree with the arm's energy (kinetic from the link twists, potential from the
  // link positions): dE/dt = q'^T u along the forward dynamics without friction, g = dV/dq, and
  // M' − 2C skew.
  auto body = [](const std::string& name, const std::string& m, const std::string& xyz, const std::string& rpy,
                 const std::string& I) {
    return "  <link name=\"" + name + "\"><inertial><origin xyz=\"" + xyz + "\" rpy=\"" + rpy + "\"/><mass value=\"" +
           m + "\"/><inertia " + I + "/></inertial></link>\n";
  };
  auto moving = [](const std::string& name, const std::string& type, const std::string& parent,
                   const std::string& child, const std::string& xyz, const std::string& rpy, const std::string& axis) {
    return "  <joint name=\"" + name + "\" type=\"" + type + "\"><parent link=\"" + parent + "\"/><child link=\"" + child +
           "\"/><origin xyz=\"" + xyz + "\" rpy=\"" + rpy + "\"/><axis xyz=\"" + axis +
           "\"/><limit lower=\"-1\" upper=\"1\" effort=\"100\" velocity=\"1\"/></joint>\n";
  };
  const std::string I = "ixx=\"0.03\" iyy=\"0.02\" izz=\"0.04\" ixy=\"0.002\" iyz=\"-0.001\" ixz=\"0.003\"";
  const std::string p = write_urdf(
      "mixed", link("base", "") + body("l1", "2", "0.1 0 0.05", "0.3 0 0.2", I) +
                   body("l2", "1.5", "0 0.05 0.1", "0 0.4 0", I) + body("l3", "1", "0.05 0.02 0", "0.2 0.1 0.3", I) +
                   body("l4", "0.5", "0 0 0.04", "0 0 0", I) +
                   moving("j1", "continuous", "base", "l1", "0 0 0.3", "0 0 0", "0 0 1") +
                   moving("j2", "prismatic", "l1", "l2", "0.2 0 0.1", "0.1 0.2 0", "0.6 0 0.8") +
                   moving("j3", "revolute", "l2", "l3", "0 0.1 0.2", "0 0.5 0", "1 0 0") +
                   moving("j4", "prismatic", "l3", "l4", "0.1 0 0", "0.3 0 0.1", "0 1 0"));
  std::vector<std::string> w;
  model::SerialDescription d = read_urdf(p, &w);
  model::PlantConfig cfg;
  cfg.type = "serial";
  cfg.base = model::BaseConfig{{0.1, -0.2, 0.3}, {0.2, -0.3, 0.4}};
  model::apply_drives_and_base(cfg, d);
  ASSERT_EQ(d.dof(), 4);
  EXPECT_TRUE(d.links[1].prismatic && d.links[3].prismatic && !d.links[0].prismatic && !d.links[2].prismatic);
  const model::SerialArm arm(std::make_shared<const model::SerialDescription>(d));
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> U(-1, 1);
  const double h = 1e-6;
  for (int trial = 0; trial < 30; ++trial) {
    JVec q(4), qd(4), u(4);
    for (int i = 0; i < 4; ++i) q(i) = U(rng), qd(i) = U(rng), u(i) = 10 * U(rng);
    model::SerialArm::State x(8), dx;
    x << q, qd;
    dx = arm.derivatives(0, x, u);
    const JVec qdd = dx.tail(4);
    const double dE = (arm.energy(q + h * qd, qd + h * qdd) - arm.energy(q - h * qd, qd - h * qdd)) / (2 * h);
    EXPECT_NEAR(dE, qd.dot(u), 1e-6 * (1 + std::abs(qd.dot(u))));
    const JVec g = arm.gravity_torque(q), zero = JVec::Zero(4);
    for (int i = 0; i < 4; ++i) {
      JVec e = zero;
      e(i) = h;
      EXPECT_NEAR((arm.energy(q + e, zero) - arm.energy(q - e, zero)) / (2 * h), g(i), 1e-6) << "joint " << i + 1;
    }
    const JMat Mdot = (arm.mass_matrix(q + h * qd) - arm.mass_matrix(q - h * qd)) / (2 * h);
    const JMat N = Mdot - 2 * arm.coriolis(q, qd);
    EXPECT_LT((N + N.transpose()).cwiseAbs().maxCoeff(), 1e-7 * (1 + Mdot.cwiseAbs().maxCoeff()));
    EXPECT_LT((arm.inverse_dynamics(q, qd, qdd) - u).cwiseAbs().maxCoeff(), 1e-10 * (1 + u.cwiseAbs().maxCoeff()));
  }
}

TEST(Urdf, PrismaticJointsAndDynamicsFriction) {
  // A vertical slide holding 4 kg: the force that holds it is m g; <dynamics> is link-side friction.
  const std::string p = write_urdf(
      "slide", link("base", "") + link("carriage", inertial(4)) +
                   "  <joint name=\"z\" type=\"prismatic\"><parent link=\"base\"/><child link=\"carriage\"/>"
                   "<axis xyz=\"0 0 1\"/><limit lower=\"0\" upper=\"1\" effort=\"100\" velocity=\"1\"/>"
                   "<dynamics damping=\"0.5\" friction=\"0.2\"/></joint>\n");
  std::vector<std::string> w;
  const model::SerialArm arm(std::make_shared<const model::SerialDescription>(read_urdf(p, &w)));
  ASSERT_TRUE(arm.description().links[0].prismatic);
  JVec q(1), v(1);
  q << 0.2;
  v << 0.3;
  EXPECT_NEAR(arm.gravity_torque(q)(0), 4 * 9.81, 1e-12);
  EXPECT_NEAR(arm.friction(v)(0), 0.5 * 0.3 + 0.2, 1e-15);
  EXPECT_NEAR(arm.friction(-v)(0), -0.5 * 0.3 - 0.2, 1e-15);
  EXPECT_NEAR(arm.mass_matrix(q)(0, 0), 4.0, 1e-15);
}

TEST(Urdf, ATransmissionIsNotReadAndSaysSo) {
  // Both formats: the reduction inside <actuator> (ROS's current one), and directly inside.
  const std::string body = link("base", "") + link("arm", inertial(1, "0 0 0.5")) +
                           joint("j1", "revolute", "base", "arm", "<limit lower=\"-1\" upper=\"1\" effort=\"10\" velocity=\"2\"/>") +
                           "  <transmission name=\"t1\"><type>transmission_interface/SimpleTransmission</type>"
                           "<joint name=\"j1\"/><actuator name=\"m1\"><mechanicalReduction>50</mechanicalReduction>"
                           "</actuator></transmission>\n"
                           "  <transmission name=\"t0\"><joint name=\"j1\"/><mechanicalReduction>7</mechanicalReduction>"
                           "</transmission>\n";
  std::vector<std::string> w;
  const model::SerialDescription d = read_urdf(write_urdf("transmission", body), &w);
  EXPECT_EQ(d.links.size(), 1u);
  std::string all;
  for (const auto& x : w) all += x + "\n";
  EXPECT_NE(all.find("transmission 't1' (mechanicalReduction 50) is not read"), std::string::npos) << all;
  EXPECT_NE(all.find("transmission 't0' (mechanicalReduction 7) is not read"), std::string::npos) << all;
  EXPECT_NE(all.find("transmission.urdf:"), std::string::npos) << all;  // located
  EXPECT_NE(all.find("plant.drives"), std::string::npos) << all;
}

struct BadUrdf {
  const char* name;
  std::string body;
  const char* says;  // a fragment of the message, which also names the file
};
void PrintTo(const BadUrdf& c, std::ostream* os) { *os << c.name; }
class BadUrdfs : public ::testing::TestWithParam<BadUrdf> {};

TEST_P(BadUrdfs, AreInputErrorsNamingTheFileAndTheElement) {
  const auto& c = GetParam();
  const std::string p = write_urdf(c.name, c.body);
  const std::string msg = error_of(p);
  EXPECT_EQ(msg.rfind(p, 0), 0u) << msg;
  EXPECT_NE(msg.find(c.says), std::string::npos) << msg;
}

INSTANTIATE_TEST_SUITE_P(
    Classes, BadUrdfs,
    ::testing::Values(
        BadUrdf{"branches",
                link("base", "") + link("a") + link("b") + link("c") + joint("ja", "continuous", "base", "a") +
                    joint("jb", "continuous", "a", "b") + joint("jc", "continuous", "a", "c"),
                "link 'a': not a chain: the arm branches here (joints jb, jc)"},
        BadUrdf{"loop",
                link("base", "") + link("a") + link("b") + joint("ja", "continuous", "base", "a") +
                    joint("jb", "continuous", "a", "b") + joint("jback", "continuous", "b", "a"),
                ":5:3: link 'a': not a chain: it is the child of 2 joints (ja, jback), a loop"},
        BadUrdf{"missing_inertial", link("base", "") + link("a", "") + joint("ja", "continuous", "base", "a"),
                ":5:3: link 'a': missing <inertial>"},
        BadUrdf{"negative_mass", link("base", "") + link("a", inertial(-2)) + joint("ja", "continuous", "base", "a"),
                "link 'a': a negative mass"},
        BadUrdf{"negative_eigenvalue",
                link("base", "") + link("a", inertial(1, "0 0 0", -0.5, 0.01, 0.01)) +
                    joint("ja", "continuous", "base", "a"),
                "link 'a': an inertia tensor with a negative eigenvalue"},
        BadUrdf{"unknown_joint_type", link("base", "") + link("a") + joint("ja", "revolut", "base", "a"),
                ":8:3: joint 'ja': unknown joint type \"revolut\" (a serial arm takes revolute, continuous, prismatic, "
                "fixed); did you mean \"revolute\"?"},
        BadUrdf{"floating", link("base", "") + link("a") + joint("ja", "floating", "base", "a"),
                "joint 'ja': type floating is not a joint of a serial arm"},
        BadUrdf{"not_xml", "  <link name=\"a\">\n", "not valid XML"},
        // urdfdom logs a number it cannot read and goes on with 0: a massless link, silently.
        BadUrdf{"comma_in_inertia",
                link("base", "") +
                    link("a", "    <inertial><mass value=\"1\"/><inertia ixx=\"0,05\" iyy=\"0.01\" izz=\"0.01\" ixy=\"0\" "
                              "iyz=\"0\" ixz=\"0\"/></inertial>\n") +
                    joint("ja", "continuous", "base", "a"),
                ":6:32: link 'a': <inertia ixx=\"0,05\">: expected a finite decimal number (kg*m^2)"},
        BadUrdf{"nan_mass",
                link("base", "") + link("a", "    <inertial><mass value=\"nan\"/></inertial>\n") +
                    joint("ja", "continuous", "base", "a"),
                ":6:15: link 'a': <mass value=\"nan\">: expected a finite decimal number (kg)"},
        // What the reader itself requires of the tree (urdfdom's parser required the same).
        BadUrdf{"revolute_without_limit", link("base", "") + link("a") + joint("ja", "revolute", "base", "a"),
                ":8:3: joint 'ja': a revolute joint needs <limit>"},
        BadUrdf{"missing_child_link", link("base", "") + link("a") + joint("ja", "continuous", "base", "b"),
                ":8:3: joint 'ja': its child link 'b' is not in the file"},
        BadUrdf{"two_roots",
                link("base", "") + link("a") + link("other", "") + joint("ja", "continuous", "base", "a"),
                "two root links, 'base' and 'other'"},
        BadUrdf{"duplicate_link", link("base", "") + link("a") + link("a") + joint("ja", "continuous", "base", "a"),
                ":8:3: link 'a': a second link of this name"},
        BadUrdf{"inertia_incomplete",
                link("base", "") + link("a", "    <inertial><mass value=\"1\"/><inertia ixx=\"0.1\"/></inertial>\n") +
                    joint("ja", "continuous", "base", "a"),
                ":5:3: link 'a': <inertial> without <inertia ixy>"},
        BadUrdf{"short_origin",
                link("base", "") + link("a") +
                    "  <joint name=\"ja\" type=\"continuous\"><parent link=\"base\"/><child link=\"a\"/>"
                    "<origin xyz=\"0 0.5\"/></joint>\n",
                ":8:76: joint 'ja': <origin xyz=\"0 0.5\">: expected 3 finite decimal numbers (m)"},
        // Issue 20: the joint data checked as the DH table's, numbers decimal only, derived quantities finite.
        BadUrdf{"hex_mass",
                link("base", "") + link("a", "    <inertial><mass value=\"0x10\"/></inertial>\n") +
                    joint("ja", "continuous", "base", "a"),
                ":6:15: link 'a': <mass value=\"0x10\">: expected a finite decimal number (kg)"},
        BadUrdf{"limits_reversed", link("base", "") + link("a") +
                                       joint("ja", "revolute", "base", "a", "<limit lower=\"1\" upper=\"-1\" effort=\"1\" velocity=\"1\"/>"),
                "joint 'ja': <limit lower=\"1\" upper=\"-1\">: expected lower <= upper"},
        BadUrdf{"negative_effort", link("base", "") + link("a") +
                                       joint("ja", "revolute", "base", "a", "<limit lower=\"-1\" upper=\"1\" effort=\"-1\" velocity=\"1\"/>"),
                "joint 'ja': <limit effort=\"-1\">: expected a number >= 0 (N*m or N), found -1"},
        BadUrdf{"negative_velocity", link("base", "") + link("a") +
                                         joint("ja", "revolute", "base", "a", "<limit lower=\"-1\" upper=\"1\" effort=\"1\" velocity=\"-2\"/>"),
                "<limit velocity=\"-2\">: expected a number >= 0"},
        BadUrdf{"negative_damping", link("base", "") + link("a") + joint("ja", "continuous", "base", "a", "<dynamics damping=\"-1\"/>"),
                "<dynamics damping=\"-1\">: expected a number >= 0"},
        BadUrdf{"negative_friction", link("base", "") + link("a") + joint("ja", "continuous", "base", "a", "<dynamics friction=\"-1\"/>"),
                "<dynamics friction=\"-1\">: expected a number >= 0"},
        // Found by urdf_fuzz: a cycle of links away from the root, each the child of one joint (its
        // shared pointers leaked).
        BadUrdf{"detached_loop",
                link("base", "") + link("a") + link("b") + joint("ja", "continuous", "a", "b") +
                    joint("jb", "continuous", "b", "a"),
                "not a chain: its joints form a loop (the link is its own ancestor)"},
        BadUrdf{"overflowing_parallel_axis",
                link("base", "") + link("a", "    <inertial><origin xyz=\"1e10 0 0\"/><mass value=\"1e300\"/><inertia ixx=\"1\" "
                                             "iyy=\"1\" izz=\"1\" ixy=\"0\" iyz=\"0\" ixz=\"0\"/></inertial>\n") +
                    joint("ja", "continuous", "base", "a"),
                ":5:3: link 'a': its mass, centre of mass and inertia (with the fixed links lumped into it) are not finite"}));

// The text around and inside <robot>, checked before TinyXML parses it.
TEST(Urdf, OneRobotElementAndNothingAfterIt) {
  const std::string arm = link("base", "") + link("a") + joint("ja", "continuous", "base", "a");
  auto raw = [&](const std::string& name, const std::string& text) {
    const fs::path p = scratch() / (name + ".urdf");
    std::ofstream(p) << text;
    return error_of(p.string());
  };
  const std::string robot = "<robot name=\"r\">\n" + arm + "</robot>\n";
  EXPECT_NE(raw("second", robot + "<robot name=\"s\"/>\n").find(":9:1: a second top-level element <robot>"), std::string::npos);
  EXPECT_NE(raw("text_after", robot + "words\n").find(":9:1: text after </robot>"), std::string::npos);
  EXPECT_NE(raw("control", robot + "\x01").find(":9:1: a control character (0x01)"), std::string::npos);
  EXPECT_NE(raw("not_robot", "<rob/>\n").find(":1:1: not a URDF file: the top element is <rob>"), std::string::npos);
  std::string deep = "<robot name=\"r\">";
  for (int k = 0; k < 30000; ++k) deep += "<a>";
  EXPECT_NE(raw("deep", deep).find(":1:206: XML nested more than 64 levels deep"), std::string::npos);  // the 64th <a>
  std::string many = "<robot name=\"r\">";
  for (std::size_t k = 0; k < kMaxUrdfLinks + 1; ++k) many += "<link name=\"l" + std::to_string(k) + "\"/>";
  EXPECT_NE(raw("many", many + "</robot>").find("more than 10000 links (the limit)"), std::string::npos);
  // Comments, a declaration and whitespace around the element are XML, and fine.
  std::vector<std::string> w;
  const fs::path ok = scratch() / "ok.urdf";
  std::ofstream(ok) << "<?xml version=\"1.0\"?>\n<!-- a comment -->\n" << robot << "<!-- after -->\n\n";
  EXPECT_EQ(read_urdf(ok.string(), &w).dof(), 1);
}

// An axis of huge or tiny components keeps its direction (it was z, or "a zero axis").
TEST(Urdf, AxisDirectionOfHugeAndTinyComponents) {
  std::vector<std::string> w;
  for (const char* axis : {"1e200 1e200 0", "1e-200 1e-200 0", "1 1 0"}) {
    const std::string body = link("base", "") + link("a") +
                             "  <joint name=\"ja\" type=\"continuous\"><parent link=\"base\"/><child link=\"a\"/><axis xyz=\"" +
                             axis + "\"/></joint>\n";
    const model::SerialDescription d = read_urdf(write_urdf("axis", body), &w);
    // The joint's z axis, in the parent's frame: RA z.
    const Eigen::Vector3d z = d.links[0].RA * Eigen::Vector3d::UnitZ();
    EXPECT_NEAR(z.x(), std::sqrt(0.5), 1e-12) << axis;
    EXPECT_NEAR(z.y(), std::sqrt(0.5), 1e-12) << axis;
    EXPECT_NEAR(z.z(), 0, 1e-12) << axis;
  }
}

// Long chains of fixed links, after the last joint (lumped: once a recursion that overflowed the
// stack at 30 000) and before the first (folded: once quadratic), read in linear time.
TEST(Urdf, LongFixedChainsAreLumpedAndFolded) {
  const int n = 9000;
  std::string after = link("base", "") + link("l0") + joint("j", "continuous", "base", "l0");
  std::string before = link("base", "");
  for (int k = 1; k <= n; ++k) {
    after += link("l" + std::to_string(k), inertial(0.5)) +
             joint("f" + std::to_string(k), "fixed", "l" + std::to_string(k - 1), "l" + std::to_string(k));
    before += link("b" + std::to_string(k), "") +
              joint("g" + std::to_string(k), "fixed", k == 1 ? "base" : "b" + std::to_string(k - 1), "b" + std::to_string(k));
  }
  before += link("tip") + joint("j", "continuous", "b" + std::to_string(n), "tip");
  std::vector<std::string> w;
  const auto t0 = std::chrono::steady_clock::now();
  const model::SerialDescription a = read_urdf(write_urdf("after", after), &w);
  const model::SerialDescription b = read_urdf(write_urdf("before", before), &w);
  const double took = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  ASSERT_EQ(a.dof(), 1);
  ASSERT_EQ(b.dof(), 1);
  EXPECT_NEAR(a.links[0].m, 1 + 0.5 * n, 1e-9);  // the joint's link and every fixed link below it
  EXPECT_NEAR(a.links[0].c.z(), 0.5 * 0.5 * (n * (n + 1) / 2.0) / (1 + 0.5 * n), 1e-6);  // each 0.5 m further up
  EXPECT_NEAR(b.links[0].pA.z(), 0.5 * (n + 1), 1e-6);  // the fixed origins folded into the joint's
  EXPECT_LT(took, 5.0);
}

std::string load_error(const std::string& yaml) {
  try {
    load_scenario_text(yaml, "s.yaml");
  } catch (const InputError& e) {
    return e.what();
  }
  return "(no error)";
}

const char* kTwoJoints = R"(plant:
  type: serial
  dh: [[0, 0.4, 0], [0, 0.3, 0]]
  links: [{m: 2, r: [-0.2, 0, 0], I: [0.01, 0.02, 0.02, 0, 0, 0]}, {m: 1, r: [-0.15, 0, 0], I: [0.01, 0.01, 0.01, 0, 0, 0]}]
trajectory: [{cos: [{b: 0.2, omega: 1}]}, {cos: [{b: 0.2, omega: 2}]}]
controller: {scheme: pd, feedback: {K1: [50, 20]}}
)";

TEST(SerialScenario, BadDhTablesAndSizesAreLocated) {
  std::string y = kTwoJoints;
  // A DH row of the wrong length.
  std::string bad = y;
  bad.replace(bad.find("[0, 0.3, 0]"), 11, "[0, 0.3]");
  std::string msg = load_error(bad);
  EXPECT_EQ(msg.rfind("s.yaml:3:", 0), 0u) << msg;
  EXPECT_NE(msg.find("plant.dh.1: expected a row [d, a, alpha] or [d, a, alpha, offset]"), std::string::npos) << msg;
  // One link too few.
  bad = y;
  bad.replace(bad.find(", {m: 1,"), bad.find("]}]") + 3 - bad.find(", {m: 1,"), "]");
  msg = load_error(bad);
  EXPECT_NE(msg.find("plant.links: expected one entry per dh row (2), found 1"), std::string::npos) << msg;
  // An inertia with a negative eigenvalue, located at the link's I.
  bad = y;
  bad.replace(bad.find("I: [0.01, 0.01, 0.01"), 20, "I: [-0.01, 0.01, 0.01");
  msg = load_error(bad);
  EXPECT_EQ(msg.rfind("s.yaml:4:", 0), 0u) << msg;
  EXPECT_NE(msg.find("plant.links.1.I: link link2: an inertia tensor with a negative eigenvalue"), std::string::npos)
      << msg;
  // A per-joint gain of the wrong length names n.
  bad = y;
  bad.replace(bad.find("K1: [50, 20]"), 12, "K1: [50, 20, 5]");
  msg = load_error(bad);
  EXPECT_NE(msg.find("controller.feedback.K1: expected a scalar or 2 values, one per joint (the plant has 2 joints)"),
            std::string::npos)
      << msg;
  // The thesis's two-link default gains on a 6-joint arm: the message says to give the key.
  msg = load_error(std::string("plant: {type: serial, urdf: ") + kSerial + "puma560.urdf}\ncontroller: {scheme: pd}\n");
  EXPECT_NE(msg.find("controller.feedback.K1: expected a scalar or 6 values, one per joint (the plant has 6 joints); "
                     "the default is the thesis's two-link value, give this key"),
            std::string::npos)
      << msg;
  // Nine joints: racsim takes up to eight (a located error, before any arm is built).
  bad = "plant:\n  type: serial\n  dh: [" ;
  for (int i = 0; i < 9; ++i) bad += std::string(i ? ", " : "") + "[0, 0.1, 0]";
  bad += "]\n  links: [";
  for (int i = 0; i < 9; ++i) bad += std::string(i ? ", " : "") + "{m: 1}";
  bad += "]\n";
  msg = load_error(bad);
  EXPECT_EQ(msg.rfind("s.yaml:3:", 0), 0u) << msg;
  EXPECT_NE(msg.find("plant.dh: 9 joints; racsim takes 1 to 8"), std::string::npos) << msg;
  // Drive lists of the wrong length, too long or too short.
  for (const char* drives : {"{G: [10, 20, 30]}", "{Tc_pos: [0.1, 0.2, 0.3, 0.4]}"}) {
    bad = y;
    bad.replace(bad.find("trajectory:"), 0, std::string("  drives: ") + drives + "\n");
    msg = load_error(bad);
    EXPECT_EQ(msg.rfind("s.yaml:5:", 0), 0u) << msg;
    EXPECT_NE(msg.find("expected a scalar or 2 values, one per joint (the arm has 2 joints), found"), std::string::npos)
        << msg;
  }
  // A misspelt key: matched and listed among the serial plant's keys only.
  bad = y;
  bad.replace(bad.find("  links:"), 8, "  linkz:");
  msg = load_error(bad);
  EXPECT_NE(msg.find("plant.linkz: unknown key \"linkz\"; did you mean \"links\"? (known here: type, g0, urdf, "
                     "convention, dh, links, drives, base, tool)"),
            std::string::npos)
      << msg;
  // Two links of one name: events could not tell them apart.
  bad = y;
  bad.replace(bad.find("{m: 2,"), 6, "{name: arm, m: 2,");
  bad.replace(bad.find("{m: 1,"), 6, "{name: arm, m: 1,");
  msg = load_error(bad);
  EXPECT_NE(msg.find("plant.links.1.name: link 2 is named 'arm' as link 1 is"), std::string::npos) << msg;
  // An event on a link that is not there, with a did-you-mean.
  msg = load_error(y + "events: [{t: 1, param: link3.m, add: 1}]\n");
  EXPECT_NE(msg.find("events.0.param: expected one of link1.m, link2.m"), std::string::npos) << msg;
  // A bad URDF through a scenario: the scenario's key and the file's element.
  const std::string p = write_urdf("scen", link("base", "") + link("a", "") + joint("ja", "continuous", "base", "a"));
  msg = load_error("plant: {type: serial, urdf: " + p + "}\n");
  EXPECT_EQ(msg.rfind("s.yaml:1:", 0), 0u) << msg;
  EXPECT_NE(msg.find("plant.urdf: " + p + ":5:3: link 'a': missing <inertial>"), std::string::npos) << msg;
  // The two-link table itself loads, and the resolved scenario reads back to itself.
  const sim::Scenario s = load_scenario_text(y, "s.yaml");
  EXPECT_EQ(sim::joints(s), 2);
  EXPECT_EQ(to_yaml(load_scenario_text(to_yaml(s), "resolved")), to_yaml(s));
}

}  // namespace
}  // namespace racsim::io
