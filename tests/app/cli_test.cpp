// The racsim binary: exit codes, messages, no output file on bad input,
// expectations, JSON summary, help and version.
#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <nlohmann/json.hpp>  // header-only: what parses the --json documents here
#include <regex>
#include <set>
#include <sstream>

namespace {

namespace fs = std::filesystem;

struct Out {
  int code;
  std::string text;  // stdout and stderr
};

/// What a shell command prints on standard output, and its exit status.
Out shell(const std::string& cmd) {
  FILE* p = popen(cmd.c_str(), "r");
  std::string text;
  char buf[4096];
  while (std::size_t n = fread(buf, 1, sizeof buf, p)) text.append(buf, n);
  const int status = pclose(p);
  return {WIFEXITED(status) ? WEXITSTATUS(status) : -1, text};
}

class Cli : public ::testing::Test {
 protected:
  fs::path dir = fs::temp_directory_path() / ("racsim_cli_" + std::to_string(::getpid()) + "_" +
                                              ::testing::UnitTest::GetInstance()->current_test_info()->name());
  void SetUp() override { fs::create_directories(dir); }
  void TearDown() override { fs::remove_all(dir); }

  Out run(const std::string& args) { return shell("cd '" + dir.string() + "' && '" RACSIM_BINARY "' " + args + " 2>&1"); }
  void write(const std::string& name, const std::string& text) { std::ofstream(dir / name) << text; }
  std::vector<std::string> files() {
    std::vector<std::string> out;
    for (const auto& e : fs::directory_iterator(dir)) out.push_back(e.path().filename().string());
    std::sort(out.begin(), out.end());
    return out;
  }
};

const std::string kThesis = RACSIM_SOURCE_DIR "/scenarios/thesis/ch3_slotine_single_zero.yaml";

TEST_F(Cli, RunWithoutScenarioRunsTheEmbeddedDefaultAndSaysWhere) {
  const Out o = run("run --set duration=0.5");
  EXPECT_EQ(o.code, 0) << o.text;
  EXPECT_NE(o.text.find("completed"), std::string::npos) << o.text;
  EXPECT_NE(o.text.find("wrote ch3_slotine_single_zero.h5"), std::string::npos) << o.text;
  EXPECT_TRUE(fs::exists(dir / "ch3_slotine_single_zero.h5"));
}

TEST_F(Cli, BadRobotDescriptionsExitTwoNamingTheFileAndTheElementAndLeaveNoFile) {
  // A serial arm whose URDF link has no <inertial>, and one whose DH row has two numbers.
  write("arm.urdf", "<?xml version=\"1.0\"?>\n<robot name=\"r\">\n  <link name=\"base\"/>\n  <link name=\"a\"/>\n"
                    "  <joint name=\"j\" type=\"continuous\"><parent link=\"base\"/><child link=\"a\"/></joint>\n"
                    "</robot>\n");
  write("u.yaml", "plant: {type: serial, urdf: arm.urdf}\n");
  Out o = run("run u.yaml -o u.h5");
  EXPECT_EQ(o.code, 2) << o.text;
  EXPECT_NE(o.text.find("u.yaml:1:29: plant.urdf: arm.urdf:4:3: link 'a': missing <inertial>"), std::string::npos) << o.text;
  write("d.yaml", "plant: {type: serial, dh: [[0, 0.4, 0], [0, 0.3]], links: [{m: 1}, {m: 1}]}\n");
  o = run("run d.yaml -o d.h5");
  EXPECT_EQ(o.code, 2) << o.text;
  EXPECT_NE(o.text.find("d.yaml:1:41: plant.dh.1: expected a row [d, a, alpha]"), std::string::npos) << o.text;
  // Physically odd but usable: a warning naming the link, and the run goes on.
  write("z.yaml", "plant: {type: serial, dh: [[0, 0.4, 0]], links: [{m: 0, I: [0, 0, 0.2, 0, 0, 0]}]}\n"
                  "controller: {scheme: pd, feedback: {K1: 10}}\nduration: 0.01\n");
  o = run("run z.yaml -o z.h5");
  EXPECT_EQ(o.code, 0) << o.text;
  EXPECT_NE(o.text.find("racsim: warning: link link1: zero mass"), std::string::npos) << o.text;
  EXPECT_NE(o.text.find("racsim: warning: link link1: its inertia breaks the triangle inequality"), std::string::npos);
  EXPECT_EQ(files(), (std::vector<std::string>{"arm.urdf", "d.yaml", "u.yaml", "z.h5", "z.yaml"}));
}

TEST_F(Cli, BadInputExitsTwoWithLocationAndLeavesNoFile) {
  struct Case {
    std::string file, yaml, args, says;
  };
  const std::vector<Case> cases = {
      {"unknown.yaml", "name: a\nplant:\n  mass2: 3\n", "", "unknown.yaml:3:3: plant.mass2: unknown key"},
      {"type.yaml", "duration: long\n", "", "type.yaml:1:11: duration: expected a positive number"},
      {"range.yaml", "plant: {m1: -2}\n", "", "range.yaml:1:13: plant.m1: expected a positive number"},
      {"step.yaml", "integrator: {step: 0.0003}\n", "", "step.yaml:1:20: integrator.step: expected a step that divides"},
      {"inf.yaml", "duration: .inf\n", "", "inf.yaml:1:11: duration: expected a finite number"},
      {"dup.yaml", "name: a\nname: b\n", "", "dup.yaml:2:1: name: duplicate key"},
      {"ok.yaml", "duration: 0.1\n", "--set controller.adaptation.P=abc", "--set controller.adaptation.P: expected"},
      {"ok2.yaml", "duration: 0.1\n", "--seed -1", "--seed"},
      {"ok3.yaml", "duration: 0.1\n", "--no-such-option", "unrecognised option"},
  };
  for (const auto& c : cases) {
    write(c.file, c.yaml);
    const Out o = run("run " + c.file + " " + c.args + " -o out.h5");
    EXPECT_EQ(o.code, 2) << c.file << ": " << o.text;
    EXPECT_NE(o.text.find(c.says), std::string::npos) << c.file << ": " << o.text;
    EXPECT_FALSE(fs::exists(dir / "out.h5")) << c.file;
    for (const auto& f : files()) EXPECT_EQ(f.find(".h5"), std::string::npos) << "left behind: " << f;
  }
  EXPECT_EQ(run("run missing.yaml").code, 2);
  EXPECT_EQ(run("run " + kThesis + " -o no/such/dir/x.h5").code, 2);
  EXPECT_EQ(run("frobnicate").code, 2);
}

TEST_F(Cli, FailedExpectationExitsThreeAndNamesTheMetric) {
  write("e.yaml", "duration: 0.5\ntrajectory:\n  - cos: [{b: 1, omega: 5}]\n  - cos: [{b: 1, omega: 3}]\n"
                  "expect:\n  status: completed\n  max_abs_e: {below: 1e-9}\n");
  const Out o = run("run e.yaml -o e.h5");
  EXPECT_EQ(o.code, 3) << o.text;
  EXPECT_NE(o.text.find("expect.max_abs_e.below"), std::string::npos) << o.text;
  EXPECT_TRUE(fs::exists(dir / "e.h5"));  // the run itself is complete
  write("ok.yaml", "duration: 0.5\nexpect:\n  status: completed\n  max_abs_e: {below: 1}\n");
  EXPECT_EQ(run("run ok.yaml -o ok.h5 -q").code, 0);
}

TEST_F(Cli, ExpectationResultsAreInTheJsonAndNoExpectExitsZero) {
  write("e.yaml", "duration: 0.5\ntrajectory:\n  - cos: [{b: 1, omega: 5}]\n  - cos: [{b: 1, omega: 3}]\n"
                  "expect:\n  max_abs_e: {below: 1e-9}\n");
  const Out o = run("run e.yaml -o e.h5 --json 2>/dev/null");
  EXPECT_EQ(o.code, 3) << o.text;
  EXPECT_NE(o.text.find("\"expect\":{\"passed\":false,\"failed\":[\"expect.max_abs_e.below: joint 1 measured"),
            std::string::npos) << o.text;
  const Out n = run("run e.yaml -o e.h5 --no-expect");
  EXPECT_EQ(n.code, 0) << n.text;
  EXPECT_NE(n.text.find("expectation failed: expect.max_abs_e.below"), std::string::npos) << n.text;
  EXPECT_NE(run("run e.yaml -o e.h5 --json --set 'expect={max_abs_e: {below: 1}}'").text.find(
                "\"expect\":{\"passed\":true,\"failed\":[]}"),
            std::string::npos);
  write("none.yaml", "duration: 0.5\n");  // no expect: section
  EXPECT_NE(run("run none.yaml -o n.h5 --json").text.find("\"expect\":null"), std::string::npos);
}

TEST_F(Cli, SweepAndBoundExitFiveWhenARunTimesOut) {
  // A 200-s run cannot finish in 1 ms: every run times out; the summary is still written.
  const Out o = run("sweep " + kThesis + " --set duration=200 --grid controller.adaptation.P=1,2 --timeout 0.001 -q -o t.h5");
  EXPECT_EQ(o.code, 5) << o.text;
  EXPECT_NE(o.text.find("0 run(s) failed and 2 timed out"), std::string::npos) << o.text;
  EXPECT_TRUE(fs::exists(dir / "t.csv"));
  EXPECT_EQ(run("sweep " + kThesis + " --set duration=0.2 --grid controller.adaptation.P=1,2 -q -o ok.h5").code, 0);
  const Out b = run("bound " + kThesis + " --set duration=200 --param controller.adaptation.P --lo 1 --hi 2 "
                    "--grid controller.tasks.feedforward.period=0.002 --timeout 0.001 -q -o b.csv");
  EXPECT_EQ(b.code, 5) << b.text;
  std::ifstream csv(dir / "b.csv");
  std::string header, row;
  std::getline(csv, header);
  std::getline(csv, row);
  EXPECT_NE(header.find(",grid_units,param,param_units,critical,"), std::string::npos) << header;
  EXPECT_NE(header.find(",runs,failed,note"), std::string::npos) << header;
  EXPECT_NE(row.find(",0.002,s,controller.adaptation.P,,"), std::string::npos) << row;  // the period in s; P: a gain
  EXPECT_NE(row.find(",2,2,"), std::string::npos) << row;  // 2 runs, both timed out
}

TEST_F(Cli, AScenarioFromStandardInputAndBoundsToStandardOutput) {
  const Out o = run("run - --set duration=0.2 -q -o in.h5 < '" + kThesis + "'");
  EXPECT_EQ(o.code, 0) << o.text;
  EXPECT_TRUE(fs::exists(dir / "in.h5"));
  const Out bad = run("check - < /dev/null");  // empty: not a scenario, located at <stdin>
  EXPECT_EQ(bad.code, 2) << bad.text;
  EXPECT_NE(bad.text.find("<stdin>"), std::string::npos) << bad.text;
  for (const std::string& cmd : {"run " + kThesis + " -o -", "sweep " + kThesis + " --grid duration=1 -o -",
                                 std::string("merge in.h5 -o -")}) {
    const Out e = run(cmd);
    EXPECT_EQ(e.code, 2) << cmd;
    EXPECT_NE(e.text.find("cannot go to standard output"), std::string::npos) << e.text;
  }
  const Out b = run("bound - --set duration=0.3 --param controller.adaptation.P --lo 1 --hi 1e6 --log --rtol 0.5 "
                    "-o - 2>/dev/null < '" + kThesis + "'");
  EXPECT_EQ(b.code, 0) << b.text;
  EXPECT_NE(b.text.find("index,grid_units,param,param_units,critical,bounded,unbounded,rising,runs,failed,note\n0,"),
            std::string::npos) << b.text;
  EXPECT_EQ(files(), std::vector<std::string>{"in.h5"});  // nothing else written
}

TEST_F(Cli, TheDefaultOutputNameStaysInTheCurrentFolder) {
  const Out o = run("run --set duration=0.1 --set 'name=../evil/x' -q");
  EXPECT_EQ(o.code, 0) << o.text;
  EXPECT_EQ(files(), std::vector<std::string>{"_evil_x.h5"});  // here, not ../evil/
  EXPECT_FALSE(fs::exists(dir.parent_path() / "evil"));
}

TEST_F(Cli, DivergedRunMeetingItsExpectationExitsZero) {
  write("d.yaml", "duration: 2\ntrajectory:\n  - cos: [{b: 1, omega: 5}]\n  - cos: [{b: 1, omega: 3}]\n"
                  "controller: {adaptation: {P: 1e6}}\nexpect:\n  status: diverged\n  diverged_time: {below: 2}\n");
  const Out o = run("run d.yaml -o d.h5");
  EXPECT_EQ(o.code, 0) << o.text;
  EXPECT_NE(o.text.find("diverged at t ="), std::string::npos) << o.text;
  write("d2.yaml", "duration: 2\ntrajectory:\n  - cos: [{b: 1, omega: 5}]\n  - cos: [{b: 1, omega: 3}]\n"
                   "controller: {adaptation: {P: 1e6}}\nexpect: {status: completed}\n");
  const Out o2 = run("run d2.yaml -o d2.h5");
  EXPECT_EQ(o2.code, 3) << o2.text;
  EXPECT_NE(o2.text.find("expect.status: expected completed, the run diverged"), std::string::npos) << o2.text;
}

TEST_F(Cli, JsonSummaryIsOneLine) {
  const Out o = run("run " + kThesis + " --set duration=0.5 --json -o j.h5");
  EXPECT_EQ(o.code, 0) << o.text;
  EXPECT_EQ(o.text.rfind("{\"status\":\"completed\"", 0), 0u) << o.text;
  EXPECT_EQ(std::count(o.text.begin(), o.text.end(), '\n'), 1);
  EXPECT_NE(o.text.find("\"max_abs_e\":["), std::string::npos);
  EXPECT_NE(o.text.find("\"output\":\"j.h5\""), std::string::npos);
}

TEST_F(Cli, SetAndSeedReachTheStoredScenario) {
  const Out o = run("run " + kThesis + " --set controller.adaptation.P=40 --set duration=0.2 --seed 77 -q -o s.h5");
  EXPECT_EQ(o.code, 0) << o.text;
  EXPECT_TRUE(o.text.empty()) << o.text;
  const Out d = run("run " + kThesis + " --set duration=0.2 --seed 77 -q -o s2.h5");
  const std::string dump = "h5dump -a /scenario s.h5";
  FILE* p = popen(("cd '" + dir.string() + "' && " + dump).c_str(), "r");
  std::string text;
  char buf[4096];
  while (std::size_t n = fread(buf, 1, sizeof buf, p)) text.append(buf, n);
  pclose(p);
  EXPECT_NE(text.find("P: 40"), std::string::npos);
  EXPECT_NE(text.find("seed: 77"), std::string::npos);
  EXPECT_NE(text.find("duration: 0.2"), std::string::npos);
}

TEST_F(Cli, CheckValidatesAndPrintsDerivedQuantities) {
  const Out o = run("check " RACSIM_SOURCE_DIR "/scenarios/thesis/ch3_slotine_dual_true.yaml");
  EXPECT_EQ(o.code, 0) << o.text;
  EXPECT_NE(o.text.find("valid"), std::string::npos);
  EXPECT_NE(o.text.find("period 10 ms = 20 steps"), std::string::npos) << o.text;
  EXPECT_NE(o.text.find("true parameters"), std::string::npos) << o.text;
  EXPECT_TRUE(files().empty());  // check runs nothing and writes nothing
  write("bad.yaml", "controller: {scheme: pdd}\n");
  const Out b = run("check bad.yaml");
  EXPECT_EQ(b.code, 2);
  EXPECT_NE(b.text.find("did you mean \"pd\""), std::string::npos) << b.text;
}

TEST_F(Cli, CoarseStepIsReportedAndTheDefaultIsNot) {
  // Stiff Coulomb friction (slope Dc k = 2e4 N*m*s/rad) defeats a 2 ms step.
  const std::string stiff = " --set 'plant.coulomb={Dc: [20, 20], k: 1000}' --set duration=1 --set 'expect={}'";
  const Out coarse = run("run " + kThesis + stiff + " --set integrator.step=0.002 -o c.h5");
  EXPECT_EQ(coarse.code, 0) << coarse.text;
  EXPECT_NE(coarse.text.find("consider a smaller integrator.step"), std::string::npos) << coarse.text;
  const Out normal = run("run " + kThesis + " --set duration=1 -o n.h5");
  EXPECT_EQ(normal.code, 0) << normal.text;
  EXPECT_EQ(normal.text.find("warning"), std::string::npos) << normal.text;
  EXPECT_NE(normal.text.find("step error <= "), std::string::npos) << normal.text;
}

TEST_F(Cli, FlexibleArmStepTooCoarseForItsFrictionIsReportedByCheckAndRun) {
  // The actuator friction's rate Fc kf / Ja = 5e5 1/s: a fixed 1 ms step is 170x too coarse, and the
  // run "completes" with a wrong answer unless told; the default (method auto: rk45_adaptive) is not.
  const std::string a = RACSIM_SOURCE_DIR "/scenarios/thesis/ch6_case_a_tuned.yaml";
  const std::string fixed = " --set integrator.method=rk45 --set duration=0.5 --set 'expect={}'";
  const Out check = run("check " + a + fixed);
  EXPECT_EQ(check.code, 0) << check.text;
  EXPECT_NE(check.text.find("warning: the actuator friction's rate Fc kf/Ja = 5e+05 1/s"), std::string::npos)
      << check.text;
  const Out coarse = run("run " + a + fixed + " -o c.h5");
  EXPECT_NE(coarse.text.find("racsim: warning: the actuator friction's rate"), std::string::npos) << coarse.text;
  // A fixed step that resolves the corner (2 us: h rate = 1) is not warned about.
  const Out fine = run("check " + a + fixed + " --set integrator.step=0.000002");
  EXPECT_EQ(fine.text.find("friction's rate"), std::string::npos) << fine.text;
  // A sweep says how many of its runs are too coarse, naming the first.
  const Out sw = run("sweep " + a + " --set duration=0.05 --set 'expect={}' --grid integrator.method=auto,rk45 -j 1 -o s.h5");
  EXPECT_EQ(sw.code, 0) << sw.text;
  EXPECT_NE(sw.text.find("warning: 1 of 2 runs have a step too coarse for the plant (run 1: "), std::string::npos)
      << sw.text;
  for (const char* cmd : {"check ", "run "}) {
    const Out normal = run(cmd + a + " --set duration=0.5 --set 'expect={}'" + (cmd[0] == 'r' ? " -o n.h5" : ""));
    EXPECT_EQ(normal.code, 0) << normal.text;
    EXPECT_EQ(normal.text.find("warning"), std::string::npos) << cmd << normal.text;
  }
}

TEST_F(Cli, SweepWritesItsSummaryAndRejectsBadInputWithoutOutput) {
  const std::string dual = RACSIM_SOURCE_DIR "/scenarios/thesis/ch3_slotine_dual_zero_P5.yaml";
  const Out ok = run("sweep " + dual + " --set duration=1 --grid 'controller.adaptation.P=1,20' -j 2 -o s.h5");
  EXPECT_EQ(ok.code, 0) << ok.text;
  EXPECT_NE(ok.text.find("2 runs: 1 completed, 1 diverged"), std::string::npos) << ok.text;
  EXPECT_TRUE(fs::exists(dir / "s.h5"));
  EXPECT_TRUE(fs::exists(dir / "s.csv"));
  EXPECT_FALSE(fs::exists(dir / "s.h5.journal.csv"));  // removed once the summary is written
  for (const std::string bad : {"--grid 'controller.adaptaton.P=1,2'", "--grid 'controller.adaptation.P=lin(1,2)'",
                                "--grid 'controller.adaptation.P=-1,2'", "--grid 'controller.adaptation.P=1' --shard 3/2"}) {
    const Out o = run("sweep " + dual + " " + bad + " -o bad.h5");
    EXPECT_EQ(o.code, 2) << bad << ": " << o.text;
    EXPECT_FALSE(fs::exists(dir / "bad.h5")) << bad;
    EXPECT_FALSE(fs::exists(dir / "bad.csv")) << bad;
  }
  EXPECT_EQ(run("sweep " + dual + " --grid 'controller.adaptation.P=1'").code, 2);  // -o required
}

TEST_F(Cli, BoundPrintsTheCriticalValue) {
  const std::string dual = RACSIM_SOURCE_DIR "/scenarios/thesis/ch3_slotine_dual_zero_P5.yaml";
  const Out o = run("bound " + dual + " --set duration=2 --param controller.adaptation.P --lo 1 --hi 40 --log --rtol 0.05 -o b.csv");
  EXPECT_EQ(o.code, 0) << o.text;
  EXPECT_NE(o.text.find("controller.adaptation.P critical 7."), std::string::npos) << o.text;
  EXPECT_TRUE(fs::exists(dir / "b.csv"));
  EXPECT_EQ(run("bound " + dual + " --lo 1 --hi 2").code, 2);  // --param required
  EXPECT_EQ(run("bound " + dual + " --param controller.adaptation.P --lo 2 --hi 1").code, 2);
  const Out sat = run("bound " + dual + " --param controller.adaptation.P --lo 1 --hi 2 --saturated-max 1.5");
  EXPECT_EQ(sat.code, 2);
  EXPECT_NE(sat.text.find("--saturated-max is a fraction in [0, 1], found 1.5"), std::string::npos) << sat.text;
  EXPECT_EQ(run("bound " + dual + " --param controller.adaptation.P --lo 1 --hi 2 --drift-max -1").code, 2);
}

TEST_F(Cli, HelpAndVersion) {
  const Out h = run("run --help");
  EXPECT_EQ(h.code, 0);
  EXPECT_NE(h.text.find("examples:"), std::string::npos);
  EXPECT_NE(h.text.find("--set"), std::string::npos);
  EXPECT_EQ(run("check --help").code, 0);
  const Out v = run("--version");
  EXPECT_EQ(v.code, 0);
  // X.Y.Z from the newest tag vX.Y.Z, then what follows it (commits, hash) or nothing on the tag.
  EXPECT_TRUE(std::regex_search(v.text, std::regex("^racsim [0-9]+\\.[0-9]+\\.[0-9]+(\\+[0-9A-Za-z.]+)?\n$"))) << v.text;
}

}  // namespace

namespace {

const std::string kPd = RACSIM_SOURCE_DIR "/scenarios/design/pd_double_integrator.yaml";

TEST_F(Cli, TuneAndAblateRefuseBadInputWithExitTwoAndLeaveNoFile) {
  struct Case {
    std::string args, says;
  };
  const std::string k1 = " --param 'controller.feedback.K1=log(1,100)'";
  const std::vector<Case> cases = {
      {"tune " + kPd + " --param 'controller.lamda=log(1,10)' -o t.h5", "did you mean \"lambda\""},
      {"tune " + kPd + " --param 'controller.lambda=log(0,10)' -o t.h5", "log(a,b) needs a > 0"},
      {"tune " + kPd + " --param 'controller.lambda=log(1,10)'", "-o TUNE.h5 is required"},
      {"tune " + kPd + " -o t.h5", "give at least one --param"},
      {"tune " + kPd + k1 + " --objective rms_ee -o t.h5", "did you mean \"rms_e\""},
      {"tune " + kPd + k1 + " --objective quadratic --Q 1,2 -o t.h5", "--Q: 2 values, the plant has 1 joints"},
      {"tune " + kPd + k1 + " --aggregate best -o t.h5", "expected worst or mean"},
      {"tune " + kPd + k1 + " --saturated-max 2 -o t.h5", "a fraction in [0, 1]"},
      {"tune " + kPd + k1 + " --Q 1 -o t.h5", "has no quadratic term"},
      {"tune " + kPd + k1 + " --drift-max nan -o t.h5", "--drift-max nan: expected a finite number"},
      {"tune " + kPd + k1 + " --opt-seed -1 -o t.h5", "--opt-seed: expected a non-negative integer"},
      {"run " + std::string(RACSIM_SOURCE_DIR) + "/scenarios/thesis/ch5_pd.yaml --seeds expect -o e.h5",
       "states no expect.ensemble.seeds"},
      {"run " + std::string(RACSIM_SOURCE_DIR) + "/scenarios/thesis/ch5_pd.yaml --set 'expect={max_abs_u: {above: 800, below: 700}}' -o e.h5",
       "expect.max_abs_u.above: expected below the bound `below`"},
      {"run " + std::string(RACSIM_SOURCE_DIR) + "/scenarios/thesis/ch5_pd.yaml --set 'expect={rms_uu: {below: 1}}' -o e.h5",
       "did you mean \"rms_u\""},
      {"tune " + kPd + " --param 'controller.lambda=log(1,100)' --param 'controller.lambda=lin(1,2)' -o t.h5",
       "--param controller.lambda: given twice"},
      {"ablate", "expected a SCENARIO"},
      {"ablate " + kPd + " --factor 0.5", "--factor must be >= 1"},
      {"ablate " + kPd + " --objective rms", "unknown term"},
  };
  for (const auto& c : cases) {
    const Out o = run(c.args);
    EXPECT_EQ(o.code, 2) << c.args << ": " << o.text;
    EXPECT_NE(o.text.find(c.says), std::string::npos) << c.args << ": " << o.text;
    for (const auto& f : files()) ADD_FAILURE() << "left behind: " << f;
  }
}

TEST_F(Cli, TuneWritesItsFileAndAScenarioThatChecks) {
  const Out o = run("tune " + kPd + " --objective quadratic --R 1e-4 --param 'controller.feedback.K1=log(1,1000)'"
                    " --max-evals 12 -j 2 -o t.h5 --write-scenario tuned.yaml");
  ASSERT_EQ(o.code, 0) << o.text;
  EXPECT_NE(o.text.find("12 points, 12 runs"), std::string::npos) << o.text;
  EXPECT_EQ(files(), (std::vector<std::string>{"t.h5", "tuned.yaml"}));  // the journal is gone
  const Out c = run("check tuned.yaml");
  EXPECT_EQ(c.code, 0) << c.text;
}

}  // namespace

namespace {
/// Row `row` (0-based) of a CSV file, by its header's names.
std::map<std::string, std::string> csv_row(const std::string& path, std::size_t row) {
  std::ifstream in(path);
  std::string header, line;
  std::getline(in, header);
  for (std::size_t i = 0; i <= row; ++i) std::getline(in, line);
  std::map<std::string, std::string> out;
  std::stringstream h(header), l(line);
  for (std::string k, v; std::getline(h, k, ',') && std::getline(l, v, ',');) out[k] = v;
  return out;
}
const std::string kNoisy = RACSIM_SOURCE_DIR "/scenarios/thesis/ch5_present_noise.yaml";
}  // namespace

TEST_F(Cli, EnsembleMemberReRunsAloneWithItsSeedBitForBit) {
  const Out o = run("run " + kNoisy + " --set duration=1 --set 'expect={}' --seeds 4 -j 2 -o e.h5");
  ASSERT_EQ(o.code, 0) << o.text;
  EXPECT_NE(o.text.find("4 seeds (member k: splitmix64(1 + k)): 4 completed, 0 diverged"), std::string::npos) << o.text;
  EXPECT_NE(o.text.find("P(diverged) = 0   Wilson 95 % interval [0, 0.4899]"), std::string::npos) << o.text;
  EXPECT_NE(o.text.find("max_abs_u_2 (N*m)"), std::string::npos) << o.text;
  EXPECT_TRUE(fs::exists(dir / "e.csv"));
  EXPECT_FALSE(fs::exists(dir / "e.h5.journal.csv"));
  // Member 2, alone: the same numbers in their shortest exact form, so the same bits.
  const auto m = csv_row((dir / "e.csv").string(), 2);
  const Out alone = run("run " + kNoisy + " --set duration=1 --set 'expect={}' --seed " + m.at("seed") + " --json -o a.h5");
  ASSERT_EQ(alone.code, 0) << alone.text;
  for (const char* k : {"max_abs_e", "rms_e", "max_abs_u"})
    EXPECT_NE(alone.text.find("\"" + std::string(k) + "\":[" + m.at(std::string(k) + "_1") + "," + m.at(std::string(k) + "_2") + "]"),
              std::string::npos)
        << k << " " << alone.text;
  // The default output name, and --keep-runs keeps the members' files.
  EXPECT_EQ(run("run " + kNoisy + " --set duration=0.2 --set 'expect={}' --seeds 2 -q --keep-runs runs").code, 0);
  EXPECT_TRUE(fs::exists(dir / "ch5_present_noise_seeds.h5"));
  EXPECT_TRUE(fs::exists(dir / "runs" / "run_1.h5"));
  // Flags that need --seeds, and a bad count.
  EXPECT_EQ(run("run " + kNoisy + " --set duration=0.2 -j 2 -o x.h5").code, 2);
  const Out bad = run("run " + kNoisy + " --seeds 0 -o x.h5");
  EXPECT_EQ(bad.code, 2) << bad.text;
  EXPECT_NE(bad.text.find("--seeds 0"), std::string::npos) << bad.text;
  EXPECT_EQ(run("sweep " + kNoisy + " --seeds 2 --grid noise.seed=1,2 -o s.h5").code, 2);
}

TEST_F(Cli, EnsembleExpectationsPassAndFailOnTheEnsemble) {
  // A 1-s run diverges when |e| passes e_max: with e_max at 0 every member does, far above
  // every member's error none does.
  const std::string base = "run " + kNoisy + " --set duration=1 --seeds 20 -j 2 -o e.h5 ";
  const std::string all = "--set limits.e_max=1e-9 ", none = "--set limits.e_max=1 ";
  auto expect = [](const std::string& yaml) { return "--set 'expect={ensemble: " + yaml + "}' "; };
  // 20 of 20 diverged: Wilson [0.839, 1]; 0 of 20: [0, 0.161].
  EXPECT_EQ(run(base + all + expect("{seeds: 20, p_diverged: {above: 0.8}}")).code, 0);
  Out o = run(base + all + expect("{p_diverged: {above: 0.9}}"));
  EXPECT_EQ(o.code, 3) << o.text;
  EXPECT_NE(o.text.find("expect.ensemble.p_diverged.above: measured 20 of 20 diverged"), std::string::npos) << o.text;
  EXPECT_EQ(run(base + none + expect("{p_diverged: {below: 0.2}, max_abs_u: {q95: {below: 2000}, min: {above: 1}}}")).code, 0);
  o = run(base + none + expect("{p_diverged: {below: 0.1}}"));
  EXPECT_EQ(o.code, 3) << o.text;
  o = run(base + none + expect("{seeds: 100}"));
  EXPECT_EQ(o.code, 3) << o.text;
  EXPECT_NE(o.text.find("at least 100 members, this ensemble has 20"), std::string::npos) << o.text;
  // Per-run statements hold for every member: one completed member in 20 is not enough.
  o = run(base + all + "--set 'expect={status: completed}'");
  EXPECT_EQ(o.code, 3) << o.text;
  EXPECT_NE(o.text.find("20 of 20 members fail the per-run statements"), std::string::npos) << o.text;
  // A plain run says it does not check the ensemble's statements.
  o = run("run " + kNoisy + " --set duration=0.2 " + expect("{p_diverged: {below: 0.2}}") + "-o one.h5");
  EXPECT_EQ(o.code, 0) << o.text;
  EXPECT_NE(o.text.find("expect.ensemble is about seeds: not checked on one run"), std::string::npos) << o.text;
  // Bad syntax: located, with did-you-mean, nothing written.
  write("bad.yaml", "duration: 0.5\nexpect:\n  ensemble:\n    p_divergd: {below: 0.1}\n");
  o = run("run bad.yaml --seeds 2 -o bad.h5");
  EXPECT_EQ(o.code, 2) << o.text;
  EXPECT_NE(o.text.find("bad.yaml:4:5"), std::string::npos) << o.text;
  EXPECT_NE(o.text.find("did you mean \"p_diverged\""), std::string::npos) << o.text;
  write("bad2.yaml", "duration: 0.5\nexpect:\n  ensemble:\n    max_abs_u: {p95: {below: 1}}\n");
  o = run("run bad2.yaml --seeds 2 -o bad.h5");
  EXPECT_EQ(o.code, 2) << o.text;
  EXPECT_NE(o.text.find("expect.ensemble.max_abs_u.p95"), std::string::npos) << o.text;
  EXPECT_NE(o.text.find("did you mean \"q95\""), std::string::npos) << o.text;
  write("bad3.yaml", "duration: 0.5\nexpect:\n  ensemble:\n    p_diverged: {below: 5}\n");
  o = run("check bad3.yaml");
  EXPECT_EQ(o.code, 2) << o.text;
  EXPECT_NE(o.text.find("expected one probability in [0, 1]"), std::string::npos) << o.text;
  EXPECT_FALSE(fs::exists(dir / "bad.h5"));
}

TEST_F(Cli, SweepAndBoundOverSeeds) {
  Out o = run("sweep " + kNoisy + " --set duration=0.5 --set 'expect={}' --grid controller.lambda=15,20 --seeds 3 -j 2 -o s.h5");
  ASSERT_EQ(o.code, 0) << o.text;
  EXPECT_NE(o.text.find("2 points x 3 seeds"), std::string::npos) << o.text;
  EXPECT_NE(o.text.find("6 runs: 6 completed"), std::string::npos) << o.text;
  // Two shards merged: the same rows as the whole (all but the wall time), the same /points.
  for (const char* sh : {"1/2", "2/2"})
    ASSERT_EQ(run("sweep " + kNoisy + " --set duration=0.5 --set 'expect={}' --grid controller.lambda=15,20 --seeds 3 -j 2 "
                  "-q --shard " + sh + " -o sh" + sh[0] + ".h5").code, 0);
  o = run("merge sh1.h5 sh2.h5 -o m.h5");
  ASSERT_EQ(o.code, 0) << o.text;
  EXPECT_NE(o.text.find("2 points x 3 seeds"), std::string::npos) << o.text;
  for (std::size_t r = 0; r < 6; ++r) {
    auto a = csv_row((dir / "s.csv").string(), r), b = csv_row((dir / "m.csv").string(), r);
    a.erase("wall_time"), b.erase("wall_time");
    EXPECT_EQ(a, b) << r;
  }
  // bound: --probability and --seeds go together.
  const std::string b = "bound " + kNoisy + " --set duration=0.5 --param limits.e_max --lo 1e-4 --hi 1 --log ";
  EXPECT_EQ(run(b + "--seeds 4").code, 2);
  EXPECT_EQ(run(b + "--probability 0.5").code, 2);
  EXPECT_EQ(run(b + "--seeds 4 --probability 1.5").code, 2);
  o = run(b + "--seeds 8 --probability 0.5 --rtol 0.05 -j 2 -o - 2>/dev/null");
  ASSERT_EQ(o.code, 0) << o.text;
  EXPECT_NE(o.text.find(",probability,seeds,critical_lo,critical_hi"), std::string::npos) << o.text;
  EXPECT_NE(o.text.find(",0.5,8,"), std::string::npos) << o.text;
}

namespace {

const std::string kLti = RACSIM_SOURCE_DIR "/scenarios/analysis/msd_pd_delay.yaml";

TEST_F(Cli, AnalyzePrintsAVerdictAndWritesItsFile) {
  const Out o = run("analyze " + kLti + " --set duration=2 -o a.h5");
  EXPECT_EQ(o.code, 0) << o.text;
  EXPECT_NE(o.text.find("verdict      stable"), std::string::npos) << o.text;
  EXPECT_NE(o.text.find("frozen time  rho max 0.9292"), std::string::npos) << o.text;
  EXPECT_TRUE(fs::exists(dir / "a.h5"));
  const Out j = run("analyze " + kLti + " --set duration=2 --set controller.feedback.K1=400 --json -o b.h5");
  EXPECT_EQ(j.code, 0) << j.text;  // an unstable loop is a result, not an error
  EXPECT_EQ(j.text.rfind("{\"stable\":false,", 0), 0u) << j.text;
  EXPECT_NE(j.text.find("\"diverged\":true"), std::string::npos) << j.text;
  const Out f = run("analyze " + kLti + " --set duration=2 --no-frozen -o c.h5");  // a switch, no value
  EXPECT_EQ(f.code, 0) << f.text;
  EXPECT_NE(f.text.find("verdict      stable"), std::string::npos) << f.text;
  EXPECT_EQ(f.text.find("frozen time"), std::string::npos) << f.text;
  const Out d = run("analyze " + kLti + " --set duration=2 -q");  // the default file name
  EXPECT_EQ(d.code, 0) << d.text;
  EXPECT_TRUE(fs::exists(dir / "msd_pd_delay_analysis.h5"));
}

TEST_F(Cli, SweepMarginAddsEachRunsAnalysisAsColumns) {
  // Each run's lambda_star is what `racsim analyze` says of that point alone; the stable gain's
  // is negative, the diverging one's positive; the HDF5 summary carries the same columns.
  const Out o = run("sweep " + kLti + " --set duration=2 --grid controller.feedback.K1=20,400 --margin -j 2 -o m.h5");
  ASSERT_EQ(o.code, 0) << o.text;
  std::ifstream in(dir / "m.csv");
  std::string header, l20, l400;
  std::getline(in, header);
  std::getline(in, l20);
  std::getline(in, l400);
  auto field = [&](const std::string& line, const std::string& name) {
    std::vector<std::string> h, v;
    std::stringstream hs(header), vs(line);
    for (std::string c; std::getline(hs, c, ',');) h.push_back(c);
    for (std::string c; std::getline(vs, c, ',');) v.push_back(c);
    const auto at = static_cast<std::size_t>(std::find(h.begin(), h.end(), name) - h.begin());
    EXPECT_LT(at, h.size()) << name << " not in " << header;
    return at < v.size() && !v[at].empty() ? std::stod(v[at]) : std::nan("");
  };
  const Out a = run("analyze " + kLti + " --set duration=2 --set controller.feedback.K1=20 --json -o a20.h5");
  ASSERT_EQ(a.code, 0) << a.text;
  const auto key = a.text.find("\"lambda_star\":");
  ASSERT_NE(key, std::string::npos) << a.text;
  const double lambda20 = std::stod(a.text.substr(key + 14));
  EXPECT_NEAR(field(l20, "lambda_star"), lambda20, 1e-12 * std::abs(lambda20)) << l20;
  EXPECT_LT(field(l20, "lambda_star"), 0) << l20;
  EXPECT_LT(field(l20, "rho_max"), 1) << l20;
  EXPECT_GT(field(l400, "lambda_star"), 0) << l400;
  EXPECT_GT(field(l20, "resolution"), 0) << l20;
  const Out d = run("sweep " + kLti + " --set duration=2 --grid controller.feedback.K1=20,400 -o plain.h5");
  ASSERT_EQ(d.code, 0) << d.text;
  std::ifstream plain(dir / "plain.csv");
  std::string plain_header;
  std::getline(plain, plain_header);
  EXPECT_EQ(plain_header.find("lambda_star"), std::string::npos);  // opt-in: a plain sweep's columns stay
  EXPECT_EQ(std::system(("h5dump -d /runs/lambda_star " + (dir / "m.h5").string() + " > /dev/null").c_str()), 0);
}

TEST_F(Cli, SweepSampleDrawsALatinHypercubeAndRanksTheKeys) {
  // 20 points of (K1 in log(5, 50), lambda in lin(1, 10)): one K1 in each of the 20 log-cells,
  // the same points for the same seed and others for another; the ranking line is printed (its
  // numbers are the correlation ratios of sweep/sample_test.cpp); bad input exits 2, writes nothing.
  const std::string cmd = "sweep " + kLti + " --set duration=1 --sample lhs 20 --range 'controller.feedback.K1=log(5,50)' "
                          "--range 'controller.lambda=lin(1,10)' -j 2 -o ";
  const Out o = run(cmd + "s1.h5");
  ASSERT_EQ(o.code, 0) << o.text;
  EXPECT_NE(o.text.find("sensitivity of max_abs_e (largest joint), first order"), std::string::npos) << o.text;
  EXPECT_NE(o.text.find("controller.feedback.K1 "), std::string::npos) << o.text;
  auto column = [&](const char* csv, const std::string& name) {
    std::ifstream in(dir / csv);
    std::string header, line;
    std::getline(in, header);
    std::vector<std::string> h;
    std::stringstream hs(header);
    for (std::string c; std::getline(hs, c, ',');) h.push_back(c);
    const auto at = static_cast<std::size_t>(std::find(h.begin(), h.end(), name) - h.begin());
    std::vector<double> v;
    while (std::getline(in, line)) {
      std::vector<std::string> f;
      std::stringstream ls(line);
      for (std::string c; std::getline(ls, c, ',');) f.push_back(c);
      v.push_back(std::stod(f.at(at)));
    }
    return v;
  };
  const auto K1 = column("s1.csv", "controller.feedback.K1"), lambda = column("s1.csv", "controller.lambda");
  ASSERT_EQ(K1.size(), 20u);
  std::set<int> cells;
  for (double k : K1) {
    EXPECT_GE(k, 5.0);
    EXPECT_LT(k, 50.0);
    cells.insert(static_cast<int>(20 * std::log(k / 5) / std::log(10.0)));
  }
  EXPECT_EQ(cells.size(), 20u);  // one point in each of the 20 cells
  for (double l : lambda) EXPECT_TRUE(l >= 1 && l < 10) << l;
  const Out again = run(cmd + "s2.h5");
  ASSERT_EQ(again.code, 0) << again.text;
  EXPECT_EQ(column("s2.csv", "controller.feedback.K1"), K1);  // seeded: the same points
  const Out other = run(cmd + "s3.h5 --seed 9");
  ASSERT_EQ(other.code, 0) << other.text;
  EXPECT_NE(column("s3.csv", "controller.feedback.K1"), K1);
  for (const auto& [flags, says] : std::vector<std::pair<std::string, std::string>>{
           {"--sample sobel 8 --range 'controller.lambda=lin(1,2)'", "did you mean \"sobol\""},
           {"--sample lhs 8", "give the keys it draws with --range"},
           {"--sample lhs 0 --range 'controller.lambda=lin(1,2)'", "--sample lhs 0: expected a positive whole count"},
           {"--sample lhs 8 --range 'controller.lambda=lin(2,1)'", "expected a < b"},
           {"--sample lhs 8 --range 'controller.lambda=lin(1,2)' --sensitivity max_abs", "did you mean \"max_abs_e\""},
           {"--sample lhs 8 --range 'controller.lambda=lin(1,2)' --zip controller.feedback.K1=1,2", "--sample with --zip"}}) {
    const Out e = run("sweep " + kLti + " --set duration=1 " + flags + " -o bad.h5");
    EXPECT_EQ(e.code, 2) << flags << ": " << e.text;
    EXPECT_NE(e.text.find(says), std::string::npos) << flags << ": " << e.text;
    EXPECT_FALSE(fs::exists(dir / "bad.h5")) << flags;
  }
}

TEST_F(Cli, AnalyzeSaysItLeavesTheNoiseOut) {
  const Out o = run("analyze " RACSIM_SOURCE_DIR "/scenarios/thesis/ch5_pd_noise.yaml --set duration=0.3 -o n.h5");
  EXPECT_EQ(o.code, 0) << o.text;
  EXPECT_NE(o.text.find("analysed along the noise-free run"), std::string::npos) << o.text;
}

TEST_F(Cli, AnalyzeRefusesBadWindowsWithExitTwoAndWritesNothing) {
  const std::vector<std::pair<std::string, std::string>> cases = {
      {"--from 20", "--from 20: outside the run [0, 2] s"},
      {"--to -1", "--to -1: outside the run"},
      {"--from 1 --to 1", "an empty window"},
      {"--from 1 --to 1.005", "an empty window"},
      {"--from abc", "--from abc: expected a finite number of seconds"},
      {"--period 0.015", "--period 0.015: expected a multiple of the hyperperiod 0.01 s"},
      {"--period 5", "--period 5: longer than the window"},
      {"--differences backward", "--differences backward: expected central or forward"},
  };
  for (const auto& [flags, says] : cases) {
    const Out o = run("analyze " + kLti + " --set duration=2 " + flags + " -o x.h5");
    EXPECT_EQ(o.code, 2) << flags << ": " << o.text;
    EXPECT_NE(o.text.find(says), std::string::npos) << flags << ": " << o.text;
    EXPECT_FALSE(fs::exists(dir / "x.h5")) << flags;
  }
  const Out e = run("analyze " RACSIM_SOURCE_DIR "/scenarios/thesis/ch3_slotine_single_zero.yaml --period 1 --from 1.5 -o x.h5");
  EXPECT_EQ(e.code, 2) << e.text;  // the mass step at 2 s falls in [1.5, 2.5)
  EXPECT_NE(e.text.find("the event at t = 2 s"), std::string::npos) << e.text;
}

TEST_F(Cli, BoundPredictsTheOnsetOfTheChapter5PdBurstsWithinItsStatedTolerance) {
  // Chapter 5 PD, K1 = k I, 2 ms: the frozen-time prediction (the first gain at which some
  // hyperperiod's map has rho >= 1) against the measured onset of bursts (the first gain whose
  // run's max |u| exceeds 2000 N*m, four times the smooth runs' peak). The prediction is the
  // loop's first local loss of stability; a burst must then grow over the unstable episode to
  // reach 2000 N*m, so the measured onset lies above it, within 1.5 times (docs/analysis.md:
  // 1.12 to 1.41 from 1 to 6 ms).
  const Out o = run("bound " RACSIM_SOURCE_DIR "/scenarios/thesis/ch5_pd.yaml --set 'expect={}' "
                    "--param controller.feedback.K1 --lo 50 --hi 100000 --log --rtol 0.01 --predict frozen "
                    "--u-max 2000 -o b.csv");
  ASSERT_EQ(o.code, 0) << o.text;
  std::ifstream in(dir / "b.csv");
  std::string header, line;
  std::getline(in, header);
  std::getline(in, line);
  auto column = [&](const std::string& name) {
    std::vector<std::string> h, v;
    std::stringstream hs(header), vs(line);
    for (std::string c; std::getline(hs, c, ',');) h.push_back(c);
    for (std::string c; std::getline(vs, c, ',');) v.push_back(c);
    const auto at = std::find(h.begin(), h.end(), name) - h.begin();
    return std::stod(v.at(static_cast<std::size_t>(at)));
  };
  const double measured = column("critical"), predicted = column("predicted");
  EXPECT_GT(measured, predicted) << o.text;
  EXPECT_LT(measured, 1.5 * predicted) << o.text;
  // The high-frequency criterion against the stable end's run (K1 = 50): the bursts' sample-rate
  // chatter raises the input's hf_u by orders of magnitude at the onset, so the onset hardly moves
  // with the ratio (docs/analysis.md: 261 to 281 for ratios 2 to 1000). Same tolerance.
  const Out hf = run("bound " RACSIM_SOURCE_DIR "/scenarios/thesis/ch5_pd.yaml --set 'expect={}' "
                     "--param controller.feedback.K1 --lo 50 --hi 100000 --log --rtol 0.01 --hf-ratio 10 -o hf.csv");
  ASSERT_EQ(hf.code, 0) << hf.text;
  std::ifstream hin(dir / "hf.csv");
  std::getline(hin, header);
  std::getline(hin, line);
  const double hf_onset = column("critical");
  EXPECT_GT(hf_onset, predicted) << hf.text;
  EXPECT_LT(hf_onset, 1.5 * predicted) << hf.text;
  EXPECT_NE(line.find("the input's high-frequency power"), std::string::npos) << line;  // the reason, named
  EXPECT_NE(o.text.find("predicted (frozen)"), std::string::npos) << o.text;
}

TEST_F(Cli, BoundPredictOnlyRunsNoBisectionAndRefusesAnUnknownCriterion) {
  const Out o = run("bound " + kLti + " --set duration=2 --param controller.feedback.K1 --lo 10 --hi 1000 --log "
                    "--predict-only --rtol 0.001 -o p.csv");
  EXPECT_EQ(o.code, 0) << o.text;
  EXPECT_NE(o.text.find("predicted (lyapunov)"), std::string::npos) << o.text;
  EXPECT_EQ(o.text.find(" critical "), std::string::npos) << o.text;
  const Out bad = run("bound " + kLti + " --param controller.feedback.K1 --lo 10 --hi 1000 --predict eigen -o q.csv");
  EXPECT_EQ(bad.code, 2) << bad.text;
  EXPECT_NE(bad.text.find("--predict: expected lyapunov or frozen, found \"eigen\""), std::string::npos) << bad.text;
  EXPECT_FALSE(fs::exists(dir / "q.csv"));
}

TEST_F(Cli, LimitsUMaxEndsARunAsDivergedAndSaysWhy) {
  const Out o = run("run " + kLti + " --set limits.u_max=0.3 -o u.h5");
  EXPECT_EQ(o.code, 3) << o.text;  // the scenario expects completed
  EXPECT_NE(o.text.find("diverged at t = "), std::string::npos) << o.text;
  EXPECT_NE(o.text.find("(|u| > 0.3 N)"), std::string::npos) << o.text;
  // limits.du_max: an input that jumps by more between two instants ends the run too; a bound the
  // smooth loop never reaches leaves it alone.
  const Out d = run("run " + kLti + " --set limits.du_max=0.001 -o d.h5");
  EXPECT_EQ(d.code, 3) << d.text;
  EXPECT_NE(d.text.find("(|u - its last value| > 0.001 N in one instant)"), std::string::npos) << d.text;
  const Out f = run("run " + kLti + " --set limits.du_max=10 -o f.h5");
  EXPECT_EQ(f.code, 0) << f.text;
}

}  // namespace

namespace {

// Issue 20: what the second hostile corpus (tests/hostile/cases2.jsonl) checks by exit status and
// message, checked here by what the commands write.

// "-" is standard output wherever the output is text: ablate's CSV, tune's --write-scenario YAML
// (it wrote a file named "-", or spoke of -o -); the report goes to standard error then.
TEST_F(Cli, DashIsStandardOutputForTextOutputs) {
  Out o = run("ablate " + kPd + " --set duration=0.5 --repeats 0 -q -o - > out.csv");
  ASSERT_EQ(o.code, 0) << o.text;
  EXPECT_FALSE(fs::exists(dir / "-"));
  std::ifstream csv(dir / "out.csv");
  std::string head;
  std::getline(csv, head);
  EXPECT_EQ(head.rfind("table,variant,", 0), 0u) << head;
  o = run("tune " + kPd + " --set duration=0.5 --param 'controller.feedback.K1=log(1,100)' --popsize 2 --max-evals 2 "
          "-j 2 -o t.h5 --write-scenario - > tuned.yaml 2> err.txt; (exit $?)");  // racsim's status
  ASSERT_EQ(o.code, 0) << o.text;
  EXPECT_FALSE(fs::exists(dir / "-"));
  std::stringstream err;
  err << std::ifstream(dir / "err.txt").rdbuf();
  EXPECT_NE(err.str().find("best (point"), std::string::npos) << err.str();  // the summary, on standard error
  std::stringstream yaml;
  yaml << std::ifstream(dir / "tuned.yaml").rdbuf();
  EXPECT_NE(yaml.str().find("K1:"), std::string::npos) << yaml.str();
  EXPECT_EQ(run("check tuned.yaml").code, 0);
}

// A one-joint serial arm is in rad and N*m (its summary said m and N, the mass-spring-damper's).
TEST_F(Cli, OneJointSerialArmSummaryUnits) {
  write("arm.urdf",
        "<robot name=\"one\"><link name=\"base\"/><link name=\"a\"><inertial><origin xyz=\"0.1 0 0\"/><mass value=\"1\"/>"
        "<inertia ixx=\"0.01\" iyy=\"0.01\" izz=\"0.01\" ixy=\"0\" iyz=\"0\" ixz=\"0\"/></inertial></link>"
        "<joint name=\"j\" type=\"continuous\"><parent link=\"base\"/><child link=\"a\"/><axis xyz=\"0 0 1\"/></joint></robot>\n");
  write("u.yaml", "plant: {type: serial, urdf: arm.urdf}\ncontroller: {scheme: pd, feedback: {K1: 100}}\nduration: 0.1\n");
  const Out o = run("run u.yaml -o u.h5");
  ASSERT_EQ(o.code, 0) << o.text;
  EXPECT_NE(o.text.find("] rad  max|u|"), std::string::npos) << o.text;
  EXPECT_NE(o.text.find("] N*m  step error"), std::string::npos) << o.text;
}

// --keep-runs into a folder racsim cannot write: exit 4 before the first run (it ran every point
// and exited 5). /sys takes no new file, even from root, where a mode-555 folder would.
TEST_F(Cli, KeepRunsUnwritableIsRefusedUpFront) {
  if (!fs::is_directory("/sys")) GTEST_SKIP() << "no /sys here";
  const Out o = run("sweep " + kThesis + " --set duration=0.1 --grid controller.adaptation.P=1,2 --keep-runs /sys -o w.h5");
  EXPECT_EQ(o.code, 4) << o.text;
  EXPECT_NE(o.text.find("--keep-runs /sys: cannot write the runs' files there"), std::string::npos) << o.text;
  EXPECT_EQ(o.text.find("runs:"), std::string::npos) << o.text;  // no run counted
  EXPECT_TRUE(files().empty());
}

// A command without a scenario runs the embedded default, as `run` does (documented in
// docs/reliability.md): sweep and its dry run.
TEST_F(Cli, SweepWithoutScenarioUsesTheEmbeddedDefault) {
  const Out o = run("sweep --grid duration=0.1,0.2 --dry-run -o w.h5");
  EXPECT_EQ(o.code, 0) << o.text;
  EXPECT_NE(o.text.find("2 of 2 runs checked"), std::string::npos) << o.text;
  EXPECT_TRUE(files().empty());
}

// Extra arguments after --version or --help are refused, not ignored.
TEST_F(Cli, VersionAndHelpTakeNoArgument) {
  for (const char* args : {"--version extra", "--help extra", "-V x", "help me"}) {
    const Out o = run(args);
    EXPECT_EQ(o.code, 2) << args;
    EXPECT_NE(o.text.find("takes no argument"), std::string::npos) << o.text;
  }
}

}  // namespace

// Issue 21: --json on every command, through one serializer (app/json.cpp); -o - the same in
// every command; the progress line; --shard slurm.

namespace {

using Json = nlohmann::ordered_json;  // the keys in the order racsim wrote them

/// Standard output alone (standard error to a file), its exit status.
Out run_stdout(const fs::path& dir, const std::string& args) {
  const Out o = shell("cd '" + dir.string() + "' && '" RACSIM_BINARY "' " + args + " 2>stderr.txt");
  fs::remove(dir / "stderr.txt");
  return o;
}

/// The one JSON document of a command's standard output: one line, parsed (a failure names the text).
Json one_document(const Out& o) {
  EXPECT_EQ(std::count(o.text.begin(), o.text.end(), '\n'), 1) << o.text;
  EXPECT_EQ(o.text.back(), '\n') << o.text;
  try {
    return Json::parse(o.text);
  } catch (const std::exception& e) {
    ADD_FAILURE() << e.what() << ": " << o.text;
    return Json::object();
  }
}

std::string version_text(const fs::path& dir) {
  std::string v = run_stdout(dir, "--version").text;  // "racsim X.Y.Z...\n"
  return v.substr(7, v.size() - 8);
}

const std::string kDual = RACSIM_SOURCE_DIR "/scenarios/thesis/ch3_slotine_dual_zero_P5.yaml";

TEST_F(Cli, EveryCommandPrintsOneJsonDocumentWithItsResultOutputsAndVersion) {
  const std::string version = version_text(dir);
  // check: the report, its warnings, the resolved scenario with --resolved.
  Json j = one_document(run_stdout(dir, "check " RACSIM_SOURCE_DIR "/scenarios/serial/puma560_slotine_li.yaml --json --resolved"));
  EXPECT_EQ(j["valid"], true);
  EXPECT_EQ(j["scenario"], "puma560_slotine_li");
  EXPECT_NE(j["report"][0].get<std::string>().find(": valid"), std::string::npos) << j["report"][0];
  EXPECT_EQ(j["warnings"][0], "link link1: zero mass") << j["warnings"];
  EXPECT_NE(j["resolved"].get<std::string>().find("plant:"), std::string::npos);
  EXPECT_EQ(j["racsim_version"], version);
  EXPECT_TRUE(files().empty());
  // sweep: the counts of the text line, the outputs; exit 5 and the JSON when runs time out.
  Out o = run_stdout(dir, "sweep " + kDual + " --set duration=1 --grid 'controller.adaptation.P=1,20' -j 2 --json -o s.h5");
  EXPECT_EQ(o.code, 0) << o.text;
  j = one_document(o);
  EXPECT_EQ(j["runs"], 2);
  EXPECT_EQ(j["completed"], 1);
  EXPECT_EQ(j["diverged"], 1);
  EXPECT_EQ(j["failed"], 0);
  EXPECT_EQ(j["timed_out"], 0);
  EXPECT_EQ(j["paths"], Json::array({"controller.adaptation.P"}));
  EXPECT_EQ(j["output"], "s.h5");
  EXPECT_EQ(j["csv"], "s.csv");
  EXPECT_EQ(j["racsim_version"], version);
  o = run_stdout(dir, "sweep " + kThesis + " --set duration=200 --grid controller.adaptation.P=1,2 --timeout 0.001 --json -o t.h5");
  EXPECT_EQ(o.code, 5) << o.text;
  EXPECT_EQ(one_document(o)["timed_out"], 2);
  // merge: the same document for the joined shards; the dry run says what it checked.
  for (const char* sh : {"1/2", "2/2"})
    ASSERT_EQ(run("sweep " + kDual + " --set duration=1 --grid 'controller.adaptation.P=1,20' -q --shard " + sh +
                  " -o sh" + sh[0] + ".h5").code, 0);
  j = one_document(run_stdout(dir, "merge sh1.h5 sh2.h5 --json -o m.h5"));
  EXPECT_EQ(j["runs"], 2);
  EXPECT_EQ(j["diverged"], 1);
  EXPECT_EQ(j["output"], "m.h5");
  j = one_document(run_stdout(dir, "sweep " + kDual + " --grid 'controller.adaptation.P=1,2,3' --shard 1/2 --dry-run --json -o d.h5"));
  EXPECT_EQ(j["checked"], 2);
  EXPECT_EQ(j["total_runs"], 3);
  EXPECT_FALSE(fs::exists(dir / "d.h5"));
  // bound: each grid point's critical value, as the CSV has it.
  o = run_stdout(dir, "bound " + kDual + " --set duration=2 --param controller.adaptation.P --lo 1 --hi 40 --log --rtol 0.05 "
                      "--grid controller.tasks.feedforward.period=0.01 --json -o b.csv");
  EXPECT_EQ(o.code, 0) << o.text;
  j = one_document(o);
  EXPECT_EQ(j["param"], Json::array({"controller.adaptation.P"}));
  EXPECT_EQ(j["grid"][0]["path"], "controller.tasks.feedforward.period");
  EXPECT_EQ(j["grid"][0]["units"], "s");
  ASSERT_EQ(j["points"].size(), 1u);
  const Json& p = j["points"][0];
  EXPECT_EQ(p["values"]["controller.tasks.feedforward.period"], 0.01);
  EXPECT_GT(p["critical"].get<double>(), 7) << p;
  EXPECT_LT(p["critical"].get<double>(), 8) << p;
  EXPECT_LT(p["bounded"].get<double>(), p["unbounded"].get<double>());
  EXPECT_TRUE(!p.contains("predicted") || p["predicted"].is_null());  // (a const json's [] of a missing key is undefined)
  const auto row = csv_row((dir / "b.csv").string(), 0);
  EXPECT_EQ(p["critical"].get<double>(), std::stod(row.at("critical")));  // the same number, every digit
  EXPECT_EQ(j["output"], "b.csv");
  // tune: the search and its best point.
  o = run_stdout(dir, "tune " + kPd + " --set duration=0.5 --param 'controller.feedback.K1=log(1,100)' --popsize 2 "
                      "--max-evals 4 -j 2 --json -o t.h5 --write-scenario tuned.yaml");
  EXPECT_EQ(o.code, 0) << o.text;
  j = one_document(o);
  EXPECT_EQ(j["points"], 4);
  EXPECT_EQ(j["runs"], 4);
  EXPECT_EQ(j["generations"], 2);
  EXPECT_TRUE(j["best"]["feasible"].get<bool>()) << j;
  EXPECT_TRUE(j["best"]["values"]["controller.feedback.K1"].is_number()) << j;
  EXPECT_EQ(j["output"], "t.h5");
  EXPECT_EQ(j["scenario_output"], "tuned.yaml");
  // ablate: the full law and each removal, the timing per control step in s (null without timing).
  o = run_stdout(dir, "ablate " + kPd + " --set duration=0.5 --repeats 0 --json -o a.csv");
  EXPECT_EQ(o.code, 0) << o.text;
  j = one_document(o);
  EXPECT_EQ(j["full"]["variant"], "full");
  EXPECT_EQ(j["full"]["status"], "completed");
  EXPECT_EQ(j["full"]["ratio"], 1);
  EXPECT_TRUE(j["full"]["timing"].is_null());
  EXPECT_TRUE(j["full"]["max_abs_e"].is_array());
  EXPECT_EQ(j["single"].size(), j["blocks"].size());
  EXPECT_EQ(j["output"], "a.csv");
  EXPECT_TRUE(fs::exists(dir / "a.csv"));
}

// The field names and their order that run --json printed before the serializer (the Python
// package and scripts read them), then the new ones; NaN and infinities are null.
TEST_F(Cli, RunAndAnalyzeJsonKeepTheirFieldsAndWriteNonFiniteNumbersAsNull) {
  Json j = one_document(run_stdout(dir, "run " + kThesis + " --set duration=0.2 --json -o r.h5"));
  std::vector<std::string> keys;
  for (const auto& [k, v] : j.items()) keys.push_back(k);
  const std::vector<std::string> before = {"status", "diverged_time", "reason", "max_abs_e", "rms_e", "max_abs_u"};
  ASSERT_GE(keys.size(), before.size());
  EXPECT_EQ(std::vector<std::string>(keys.begin(), keys.begin() + before.size()), before);
  EXPECT_EQ(std::set<std::string>(keys.begin(), keys.end()).size(), keys.size());
  for (const char* k : {"steps", "substeps", "seed", "scenario", "output", "expect", "source", "racsim_version"})
    EXPECT_NE(std::find(keys.begin(), keys.end(), k), keys.end()) << k;
  EXPECT_EQ(keys.back(), "racsim_version");
  EXPECT_TRUE(j["diverged_time"].is_null());
  EXPECT_TRUE(j["reason"].is_null());
  EXPECT_EQ(j["steps"], 400);
  // Every member diverges: no completed member, so every quantile of a metric is NaN: null.
  const Out e = run_stdout(dir, "run " + kNoisy + " --set duration=0.3 --set 'expect={}' --set limits.e_max=1e-9 --seeds 3 -j 2 --json -o e.h5");
  EXPECT_EQ(e.code, 0) << e.text;
  j = one_document(e);
  EXPECT_EQ(j["diverged"], 3);
  EXPECT_EQ(j["q50"]["max_abs_e"], Json::array({nullptr, nullptr})) << j["q50"];
  EXPECT_EQ(j["diverged_seeds"].size(), 3u);
  EXPECT_EQ(j["csv"], "e.csv");
  // analyze: its fields; a stable loop's rho_first_unstable is null.
  j = one_document(run_stdout(dir, "analyze " RACSIM_SOURCE_DIR "/scenarios/analysis/msd_pd_delay.yaml --set duration=2 --json -o a.h5"));
  EXPECT_EQ(j.begin().key(), "stable");
  EXPECT_EQ(j["stable"], true);
  EXPECT_TRUE(j["rho_first_unstable"].is_null());
  for (const char* k : {"verdict", "margin", "lambda_star", "resolution", "neutral", "rho_max", "exponents", "output"})
    EXPECT_TRUE(j.contains(k)) << k;
  EXPECT_EQ(j["margin"].get<double>(), -j["lambda_star"].get<double>());
}

// "-" is standard output for a text output and refused for HDF5 in every command; --json and a
// text output on standard output cannot share it.
TEST_F(Cli, DashMeansTheSameInEveryCommand) {
  for (const std::string& cmd : {"analyze " + kThesis + " -o -", "tune " + kPd + " --param 'controller.lambda=log(1,10)' -o -",
                                 "run " + kNoisy + " --seeds 2 -o -"}) {
    const Out e = run(cmd);
    EXPECT_EQ(e.code, 2) << cmd << ": " << e.text;
    EXPECT_NE(e.text.find("cannot go to standard output"), std::string::npos) << e.text;
  }
  for (const std::string& cmd :
       {"bound " + kDual + " --param controller.adaptation.P --lo 1 --hi 2 --json -o -",
        "ablate " + kPd + " --json -o -",
        "tune " + kPd + " --param 'controller.lambda=log(1,10)' -o t.h5 --write-scenario - --json"}) {
    const Out e = run(cmd);
    EXPECT_EQ(e.code, 2) << cmd << ": " << e.text;
    EXPECT_NE(e.text.find("--json and "), std::string::npos) << e.text;
    EXPECT_NE(e.text.find(" -: both would write standard output"), std::string::npos) << e.text;
  }
  EXPECT_TRUE(files().empty());
}

// --shard slurm: the task's shard from SLURM_ARRAY_TASK_ID, _MIN and _COUNT (and the step).
TEST_F(Cli, ShardSlurmReadsTheArrayTasksVariables) {
  struct Env {
    const char* id;
    const char* min;
    const char* count;
    const char* max;
    const char* step;
  };
  auto with_env = [&](const Env& e, const std::string& args, bool stdout_only = false) {
    const std::pair<const char*, const char*> vars[] = {{"SLURM_ARRAY_TASK_ID", e.id}, {"SLURM_ARRAY_TASK_MIN", e.min},
                                                        {"SLURM_ARRAY_TASK_COUNT", e.count}, {"SLURM_ARRAY_TASK_MAX", e.max},
                                                        {"SLURM_ARRAY_TASK_STEP", e.step}};
    for (const auto& [k, v] : vars)
      if (v) ::setenv(k, v, 1);
      else ::unsetenv(k);
    const Out o = stdout_only ? run_stdout(dir, args) : run(args);
    for (const auto& [k, v] : vars) ::unsetenv(k);
    return o;
  };
  const std::string sweep = "sweep " + kThesis + " --grid duration=0.1,0.2,0.3,0.4,0.5,0.6,0.7 --shard slurm --dry-run ";
  // --array 4-6: task 5 is shard 2 of 3 (runs 1 and 4); --array 0-12:4 (0, 4, 8, 12): task 8 is 3 of 4 (run 2, 6).
  Out o = with_env({"5", "4", "3", "6", nullptr}, sweep + "--json -o w.h5", true);
  ASSERT_EQ(o.code, 0) << o.text;
  Json j = one_document(o);
  EXPECT_EQ(j["shard"], "2/3");
  EXPECT_EQ(j["checked"], 2);
  o = with_env({"8", "0", "4", "12", "4"}, sweep + "--json -o w.h5", true);
  ASSERT_EQ(o.code, 0) << o.text;
  EXPECT_EQ(one_document(o)["shard"], "3/4");
  // The shard it ran is the one --shard i/N names: the same rows.
  ASSERT_EQ(with_env({"5", "4", "3", nullptr, nullptr}, "sweep " + kThesis + " --set duration=0.1 "
                     "--grid controller.adaptation.P=1,2,3,4,5 --shard slurm -q -o a.h5").code, 0);
  ASSERT_EQ(run("sweep " + kThesis + " --set duration=0.1 --grid controller.adaptation.P=1,2,3,4,5 --shard 2/3 -q -o b.h5").code, 0);
  for (std::size_t r = 0; r < 2; ++r) {
    auto a = csv_row((dir / "a.csv").string(), r), b = csv_row((dir / "b.csv").string(), r);
    a.erase("wall_time"), b.erase("wall_time");
    EXPECT_EQ(a, b) << r;
    EXPECT_FALSE(a.empty());
  }
  // Outside a job array: the variables named, exit 2, nothing written.
  o = with_env({nullptr, nullptr, nullptr, nullptr, nullptr}, sweep + "-o x.h5");
  EXPECT_EQ(o.code, 2) << o.text;
  EXPECT_NE(o.text.find("--shard slurm: SLURM_ARRAY_TASK_ID is not set (SLURM_ARRAY_TASK_ID, SLURM_ARRAY_TASK_MIN and "
                        "SLURM_ARRAY_TASK_COUNT are, in a task of a job array"), std::string::npos) << o.text;
  o = with_env({"3", "1", nullptr, nullptr, nullptr}, sweep + "-o x.h5");
  EXPECT_EQ(o.code, 2) << o.text;
  EXPECT_NE(o.text.find("SLURM_ARRAY_TASK_COUNT is not set"), std::string::npos) << o.text;
  // --array 1,3,8: no shard numbering from MIN and COUNT.
  o = with_env({"3", "1", "3", "8", "1"}, sweep + "-o x.h5");
  EXPECT_EQ(o.code, 2) << o.text;
  EXPECT_NE(o.text.find("not a task of an evenly spaced array"), std::string::npos) << o.text;
  o = with_env({"x", "1", "3", nullptr, nullptr}, sweep + "-o x.h5");
  EXPECT_EQ(o.code, 2) << o.text;
  EXPECT_NE(o.text.find("SLURM_ARRAY_TASK_ID=x: expected a whole number"), std::string::npos) << o.text;
  EXPECT_FALSE(fs::exists(dir / "x.h5"));
}

// The progress line on a terminal (script(1) gives racsim one): diverged runs counted, and no
// ETA before a run has finished (it said "ETA 0 s").
TEST_F(Cli, ProgressLineCountsDivergedRunsAndHasNoEtaBeforeAResult) {
  if (std::system("command -v script > /dev/null") != 0) GTEST_SKIP() << "no script(1) here";
  const std::string cmd = "cd '" + dir.string() + "' && script -qec \"'" RACSIM_BINARY "' sweep " + kDual +
                          " --set duration=1 --grid controller.adaptation.P=20,1 -j 1 -o s.h5\" /dev/null";
  const Out o = shell(cmd);
  ASSERT_EQ(o.code, 0) << o.text;
  const std::string& text = o.text;
  std::vector<std::string> lines;  // the progress line's states, \r apart
  std::stringstream ss(text);
  for (std::string l; std::getline(ss, l, '\r');)
    if (l.find("sweep ") != std::string::npos) lines.push_back(l);
  ASSERT_FALSE(lines.empty()) << text;
  EXPECT_NE(lines.front().find("sweep 0/2 done, 1 running, 0 diverged, 0 failed, "), std::string::npos) << text;
  for (const auto& l : lines)
    if (l.find(" 0/2 done") != std::string::npos || l.find(" 2/2 done") != std::string::npos) {
      EXPECT_EQ(l.find("ETA"), std::string::npos) << l;
    }
  EXPECT_NE(text.find("sweep 2/2 done, 0 running, 1 diverged, 0 failed, "), std::string::npos) << text;
}

}  // namespace
