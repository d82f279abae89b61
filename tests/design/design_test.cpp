// The design layer: the quadratic index against a Lyapunov integral, CMA-ES on
// a bowl, the objective and constraint rules, tune against the LQR optimum of
// a double integrator under PD, the journal's replay, and ablate's variants
// against hand-written scenarios and its elimination on a known case.
#include <gtest/gtest.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>

#include "racsim/core/error.h"
#include "racsim/design/ablate.h"
#include "racsim/design/cmaes.h"
#include "racsim/design/objective.h"
#include "racsim/design/tune.h"
#include "racsim/io/input_file.h"
#include "racsim/io/scenario_yaml.h"
#include "racsim/sim/simulation.h"

namespace racsim::design {
namespace {

namespace fs = std::filesystem;

std::string read_file(const std::string& p) { return io::read_text_file(p, io::kMaxScenarioBytes, "scenario"); }

const std::string kPd = RACSIM_SOURCE_DIR "/scenarios/design/pd_double_integrator.yaml";
const std::string kCh4 = RACSIM_SOURCE_DIR "/scenarios/thesis/ch4_present_P50.yaml";

sim::Scenario load(const std::string& path, const std::vector<std::string>& sets) {
  io::LoadOptions o;
  o.sets = sets;
  return io::load_scenario_text(read_file(path), path, o);
}

/// ∫ xᵀ W x dt from x0 for x' = A x (A Hurwitz, 2 x 2): x0ᵀ P x0 with Aᵀ P + P A = −W.
double lyapunov_integral(const Eigen::Matrix2d& A, const Eigen::Matrix2d& W, const Eigen::Vector2d& x0) {
  // The three unknowns p11, p12, p22 of the symmetric P.
  Eigen::Matrix3d M;
  M << 2 * A(0, 0), 2 * A(1, 0), 0, A(0, 1), A(0, 0) + A(1, 1), A(1, 0), 0, 2 * A(0, 1), 2 * A(1, 1);
  const Eigen::Vector3d p = M.fullPivLu().solve(Eigen::Vector3d(-W(0, 0), -W(0, 1), -W(1, 1)));
  Eigen::Matrix2d P;
  P << p(0), p(1), p(1), p(2);
  return x0.dot(P * x0);
}

// The double integrator J q'' = u (J = 1) under u = K1 (e' + λ e), r = 0: e'' + K1 e' + K1 λ e = 0
// from e(0) = −q(0) = −0.1, e'(0) = 0.
TEST(Metrics, QuadraticIndexTermsMatchTheLyapunovIntegrals) {
  const double K1 = 10, lambda = 5;
  const sim::Scenario s = load(kPd, {"controller.feedback.K1=10", "controller.lambda=5"});
  const sim::RunResult r = sim::simulate(s, nullptr);
  ASSERT_EQ(r.status, sim::Status::completed);
  Eigen::Matrix2d A;
  A << 0, 1, -K1 * lambda, -K1;
  const Eigen::Vector2d x0(-0.1, 0), g(K1 * lambda, K1);  // u = gᵀ (e, e')
  const double ise = lyapunov_integral(A, Eigen::Vector2d(1, 0).asDiagonal(), x0);
  const double isu = lyapunov_integral(A, g * g.transpose(), x0);
  // The law is sampled at 0.1 ms (held, no delay): a relative error of the order of K1 T / 2.
  EXPECT_NEAR(r.metrics.int_e2(0), ise, 2e-3 * ise);
  EXPECT_NEAR(r.metrics.int_u2(0), isu, 2e-3 * isu);
  // RMS u over the instants against ∫ u² dt: the mean of u_k² is ∫ u² dt / T with the held input.
  const double h = s.integrator.step, T = s.duration;
  const double n = std::round(T / h) + 1;
  EXPECT_NEAR(r.metrics.rms_u(0) * r.metrics.rms_u(0) * n * h, r.metrics.int_u2(0), 1e-9 * r.metrics.int_u2(0));
}

TEST(Cmaes, FindsTheMinimumOfABowlAndRepeatsItself) {
  auto run = [](std::uint64_t seed) {
    Cmaes es(Eigen::Vector3d(0.9, 0.1, 0.5), 0.3, 0, seed);
    const Eigen::Vector3d target(0.3, 0.7, 0.55), scale(1, 10, 100);  // ill-conditioned
    std::vector<Eigen::VectorXd> asked;
    for (int g = 0; g < 300 && es.max_std() > 1e-7; ++g) {
      const auto& pts = es.ask();
      std::vector<double> f;
      for (const auto& x : pts) f.push_back((x - target).cwiseProduct(scale).squaredNorm());
      asked.push_back(pts.front());
      std::vector<int> rank(pts.size());
      for (std::size_t i = 0; i < rank.size(); ++i) rank[i] = static_cast<int>(i);
      std::stable_sort(rank.begin(), rank.end(), [&](int a, int b) { return f[a] < f[b]; });
      es.tell(rank);
    }
    EXPECT_LT((es.mean() - target).norm(), 1e-5);
    return asked;
  };
  const auto a = run(7), b = run(7), c = run(8);
  ASSERT_EQ(a.size(), b.size());
  for (std::size_t i = 0; i < a.size(); ++i) EXPECT_EQ(a[i], b[i]) << "generation " << i;
  EXPECT_NE(a.front(), c.front());
}

TEST(Objective, ParsesWeightedSumsAndRefusesUnknownTerms) {
  const Objective o = parse_objective("0.5*max_abs_e + rms_e+1e+3*rms_u");
  ASSERT_EQ(o.terms.size(), 3u);
  EXPECT_EQ(o.terms[0].weight, 0.5);
  EXPECT_EQ(o.terms[2].weight, 1000);
  sim::Metrics m(2);
  m.max_abs_e << 0.1, 0.3;
  m.rms_e << 0.03, 0.04;
  m.rms_u << 1e-3, 1e-3;
  EXPECT_DOUBLE_EQ(o.value(m), 0.5 * 0.3 + std::sqrt((0.03 * 0.03 + 0.04 * 0.04) / 2) + 1);
  Objective q = parse_objective("quadratic");
  q.Q = {2, 3};
  q.R = {0.5};
  m.int_e2 << 1, 10;
  m.int_u2 << 100, 1000;
  EXPECT_DOUBLE_EQ(q.value(m), 2 * 1 + 3 * 10 + 0.5 * 100 + 0.5 * 1000);
  q.Q = {1, 2, 3};
  EXPECT_THROW(q.value(m), InputError);
  try {
    parse_objective("rms_ee");
    FAIL();
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("did you mean \"rms_e\""), std::string::npos) << e.what();
  }
  EXPECT_THROW(parse_objective("x*rms_e"), InputError);
  EXPECT_THROW(parse_objective("rms_e +"), InputError);
}

TEST(Objective, ContactTermsAreTheContactMetricsAndNeedAnEnvironment) {
  const Objective o = parse_objective("force_error_rms + 100*free_error_max + 0.5*contact_losses");
  sim::Metrics m(6, true);
  m.force_error_rms = 1.5, m.free_error_max = 0.002, m.contact_losses = 4;
  EXPECT_DOUBLE_EQ(o.value(m), 1.5 + 100 * 0.002 + 0.5 * 4);
  m.force_error_rms = NAN;  // never in contact with a force direction: the worst
  EXPECT_EQ(o.value(m), HUGE_VAL);
  EXPECT_THROW(o.value(sim::Metrics(6)), InputError);  // a plant without an environment
}

sweep::RunOutcome outcome(sweep::RunStatus st, double rms, double sat, double t_div = 0) {
  sweep::RunOutcome o;
  o.status = st;
  o.metrics = sim::Metrics(1);
  o.metrics.rms_e << rms;
  o.metrics.saturated = sat;
  o.diverged_time = t_div;
  return o;
}

TEST(Score, RanksFeasibleFirstThenByViolationWorstAndMean) {
  using sweep::RunStatus;
  const Objective o = parse_objective("rms_e");
  Constraints c;
  c.saturated_max = 0.1;
  const auto ok = outcome(RunStatus::completed, 1.0, 0.0), clipped = outcome(RunStatus::completed, 0.5, 0.3),
             early = outcome(RunStatus::diverged, 0, 0, 0.1), late = outcome(RunStatus::diverged, 0, 0, 5.0);
  const Score a = score({ok, ok}, o, c, Aggregate::worst), b = score({ok, clipped}, o, c, Aggregate::worst),
              d_early = score({early}, o, c, Aggregate::worst), d_late = score({late}, o, c, Aggregate::worst);
  EXPECT_TRUE(a.feasible);
  EXPECT_FALSE(b.feasible);
  EXPECT_EQ(b.objective, 1.0);  // the worst member's index, though infeasible
  EXPECT_TRUE(better(a, b));  // feasible first, though b's index is no larger
  EXPECT_TRUE(better(b, d_late));   // a run that completes beats one that diverges
  EXPECT_TRUE(better(d_late, d_early));  // a later divergence is less bad
  EXPECT_TRUE(std::isnan(d_early.objective));
  // Mean: the clipped fraction's mean (0.15) still exceeds 0.1; with a third clean member (0.1) it does not.
  EXPECT_FALSE(score({ok, clipped}, o, c, Aggregate::mean).feasible);
  const Score m3 = score({ok, clipped, ok}, o, c, Aggregate::mean);
  EXPECT_TRUE(m3.feasible);
  EXPECT_DOUBLE_EQ(m3.objective, 2.5 / 3);
  EXPECT_FALSE(score({ok, ok, late}, o, c, Aggregate::mean).feasible);  // every member must complete
}

TEST(Param, MapsTheUnitIntervalLinearlyOrInLog) {
  const Param p = parse_param("controller.lambda=log(1,100)");
  EXPECT_TRUE(p.log);
  EXPECT_EQ(p.value(0), 1);
  EXPECT_EQ(p.value(0.5), 10);
  EXPECT_EQ(p.value(1), 100);
  EXPECT_DOUBLE_EQ(p.unit(10), 0.5);
  EXPECT_EQ(parse_param("a.b=lin(-1, 3)").value(0.25), 0);
  EXPECT_THROW(parse_param("a.b=log(0,1)"), InputError);
  EXPECT_THROW(parse_param("a.b=lin(2,1)"), InputError);
  EXPECT_THROW(parse_param("a.b=range(1,2)"), InputError);
  EXPECT_THROW(parse_param("a.b"), InputError);
}

TuneSpec pd_tune(int max_evals) {
  TuneSpec t;
  t.base.source = kPd;
  t.base.scenario_text = read_file(kPd);
  t.params = {parse_param("controller.feedback.K1=log(1,1000)"), parse_param("controller.lambda=log(0.1,100)")};
  t.objective = parse_objective("quadratic");
  t.objective.R = {1e-4};
  t.max_evals = max_evals;
  t.xtol = 1e-4;
  return t;
}

struct TempDir {
  fs::path p = fs::temp_directory_path() / ("racsim_design_" + std::to_string(::getpid()) + "_" +
                                            ::testing::UnitTest::GetInstance()->current_test_info()->name());
  TempDir() { fs::create_directories(p); }
  ~TempDir() { fs::remove_all(p); }
  std::string operator/(const std::string& f) const { return (p / f).string(); }
};

// The PD law holds the LQR law of ∫ (e² + R u²) dt for the double integrator: the optimum is
// K1 = √2 R^(-1/4), λ = R^(-1/4)/√2, J* = √2 R^(1/4) e(0)² (scenarios/design/pd_double_integrator.yaml).
TEST(Tune, FindsTheLqrGainsOfTheDoubleIntegrator) {
  TempDir dir;
  TuneSpec t = pd_tune(300);
  TuneOptions o;
  o.out = dir / "pd.h5";
  o.pool.jobs = 2;
  const TuneResult r = tune(t, o);
  const double R = 1e-4, k1 = std::sqrt(2.0) * std::pow(R, -0.25), lam = std::pow(R, -0.25) / std::sqrt(2.0),
               j_star = std::sqrt(2.0) * std::pow(R, 0.25) * 0.01;
  const auto& b = r.evals.at(r.best);
  ASSERT_TRUE(b.score.feasible);
  // Stated tolerances: the gains within 2 %, the index within 0.2 % (sampling at 0.1 ms shifts both a little).
  EXPECT_NEAR(b.values[0], k1, 0.02 * k1);
  EXPECT_NEAR(b.values[1], lam, 0.02 * lam);
  EXPECT_NEAR(b.score.objective, j_star, 2e-3 * j_star);
  EXPECT_GE(b.score.objective, 0.999 * j_star);  // no point beats the continuous optimum by more than sampling allows
  EXPECT_LT(r.evals.size(), 310u);

  // The written scenario loads and reproduces the best point's index.
  const std::string yaml = tuned_scenario_yaml(t, r);
  const sim::Scenario tuned = io::load_scenario_text(yaml, "tuned");
  const sim::RunResult rr = sim::simulate(tuned, nullptr);
  EXPECT_EQ(t.objective.value(rr.metrics), b.score.objective);
}

TEST(Tune, ResumeReplaysTheJournalToTheSameResult) {
  TempDir dir;
  const TuneSpec t = pd_tune(48);
  TuneOptions o;
  o.out = dir / "pd.h5";
  o.pool.jobs = 2;
  const TuneResult full = tune(t, o);
  const std::string journal = sweep::journal_path(o.out);
  // Keep the tune's id line, the header and the first 20 runs, and half a line (a write cut by a kill).
  std::ifstream in(journal);
  std::string line, kept;
  for (int i = 0; i < 22 && std::getline(in, line); ++i) kept += line + "\n";
  std::getline(in, line);
  kept += line.substr(0, line.size() / 2);
  in.close();
  std::ofstream(journal, std::ios::trunc) << kept;
  o.resume = true;
  const TuneResult resumed = tune(t, o);
  EXPECT_EQ(resumed.runs_replayed, 20u);
  EXPECT_EQ(resumed.runs_run, full.runs_run - 20);
  ASSERT_EQ(resumed.evals.size(), full.evals.size());
  for (std::size_t i = 0; i < full.evals.size(); ++i) {
    EXPECT_EQ(resumed.evals[i].values, full.evals[i].values) << i;
    EXPECT_EQ(resumed.evals[i].score.objective, full.evals[i].score.objective) << i;
  }
  EXPECT_EQ(resumed.best, full.best);
  // A journal of another tune is refused: other options, or another scenario with the same keys
  // (whose first points are the same).
  TuneSpec other = t;
  other.opt_seed = 2;
  EXPECT_THROW(tune(other, o), InputError);
  other = t;
  other.base.sets = {"duration=3"};
  EXPECT_THROW(tune(other, o), InputError);
}

// A tune of a force gain on the contact metrics: its journal carries them, so a resume replays
// the runs to the same objective values (the slider's integral gain on the force error).
TEST(Tune, AContactObjectiveResumesFromItsJournal) {
  TempDir dir;
  TuneSpec t;
  t.base.source = RACSIM_SOURCE_DIR "/scenarios/contact/slider_force_loop.yaml";
  t.base.scenario_text = read_file(t.base.source);
  t.base.sets = {"duration=0.5", "expect={}"};
  t.params = {parse_param("controller.force.Ki=log(0.5,10)")};
  t.objective = parse_objective("force_error_rms");
  t.max_evals = 12;
  t.xtol = 1e-4;
  TuneOptions o;
  o.out = dir / "ki.h5";
  o.pool.jobs = 2;
  const TuneResult full = tune(t, o);
  ASSERT_TRUE(full.contact);
  std::ifstream in(sweep::journal_path(o.out));
  std::string line, kept;
  for (int i = 0; i < 7 && std::getline(in, line); ++i) kept += line + "\n";  // id, header, 5 runs
  in.close();
  EXPECT_NE(kept.find("force_error_rms"), std::string::npos);
  std::ofstream(sweep::journal_path(o.out), std::ios::trunc) << kept;
  o.resume = true;
  const TuneResult resumed = tune(t, o);
  EXPECT_EQ(resumed.runs_replayed, 5u);
  ASSERT_EQ(resumed.evals.size(), full.evals.size());
  for (std::size_t i = 0; i < full.evals.size(); ++i)
    EXPECT_EQ(resumed.evals[i].score.objective, full.evals[i].score.objective) << i;
}

TEST(Tune, MisspeltKeyIsAnInputErrorBeforeAnyRun) {
  TuneSpec t = pd_tune(10);
  t.params[1] = parse_param("controller.lamda=log(0.1,100)");
  try {
    validate(t);
    FAIL();
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("lambda"), std::string::npos) << e.what();
  }
}

sim::Metrics run_yaml(const std::string& yaml) {
  const sim::RunResult r = sim::simulate(io::load_scenario_text(yaml, "variant"), nullptr);
  return r.metrics;
}

void expect_same(const sim::Metrics& a, const sim::Metrics& b, const std::string& what) {
  sim::Metrics aa = a, bb = b;
  std::vector<double> va, vb;
  sim::for_each_metric(aa, [&](const char*, int w, bool, const char*, const double* v) { va.insert(va.end(), v, v + w); });
  sim::for_each_metric(bb, [&](const char*, int w, bool, const char*, const double* v) { vb.insert(vb.end(), v, v + w); });
  EXPECT_EQ(va, vb) << what;
}

TEST(Ablate, VariantsEqualTheScenariosWrittenWithoutTheBlock) {
  const std::vector<std::string> sets{"duration=10", "expect={}"};
  const sim::Scenario base = load(kCh4, sets);
  const std::string resolved = io::to_yaml(base);
  // Nothing removed: scheme composite with every block as resolved gives the original bits.
  expect_same(run_yaml(without_blocks(resolved, {})), sim::simulate(base, nullptr).metrics, "full");
  // Without the adaptive feedback block: the scenario with an empty block list.
  std::vector<std::string> no_af = sets;
  no_af.push_back("controller.adaptive_feedback=[]");
  const sim::RunResult hand = sim::simulate(load(kCh4, no_af), nullptr);
  const std::string variant = without_blocks(resolved, {"adaptive_feedback_1"});
  expect_same(run_yaml(variant), hand.metrics, "-adaptive_feedback_1");
  EXPECT_EQ(variant.find("adaptive_feedback"), std::string::npos);
  // Without rho M y: rho = 0.
  std::vector<std::string> no_rho = sets;
  no_rho.push_back("controller.feedforward.rho=0");
  expect_same(run_yaml(without_blocks(resolved, {"rho"})), sim::simulate(load(kCh4, no_rho), nullptr).metrics, "-rho");
  // And the variant differs from the full law (the block did something).
  EXPECT_NE(run_yaml(variant).max_abs_e, sim::simulate(base, nullptr).metrics.max_abs_e);
  EXPECT_THROW(without_blocks(resolved, {"integral"}), InputError);
  EXPECT_THROW(without_blocks(resolved, {"feedbak"}), InputError);
  // The numbered blocks are named as in the run file (input/adaptive_feedback_1), from 1.
  EXPECT_THROW(without_blocks(resolved, {"adaptive_feedback_0"}), InputError);
  EXPECT_THROW(without_blocks(resolved, {"adaptive_feedback.0"}), InputError);
}

// The task-space blocks are blocks like the others: the full variant (scheme composite with every
// section as resolved: task_space, impedance, the gravity feedforward) is the original run to the
// bit, and without the projection the joint signals are the plain ones.
TEST(Ablate, TaskSpaceBlocksAreRemovableAndTheFullVariantIsTheRun) {
  const std::string file = RACSIM_SOURCE_DIR "/scenarios/contact/puma560_impedance_free.yaml";
  const sim::Scenario base = load(file, {"duration=1", "expect={}"});
  std::vector<std::string> names;
  for (const auto& b : removable_blocks(base)) names.push_back(b.name);
  for (const char* n : {"impedance", "feedforward", "gravity"})
    EXPECT_NE(std::find(names.begin(), names.end(), n), names.end()) << n;
  const std::string resolved = io::to_yaml(base);
  expect_same(run_yaml(without_blocks(resolved, {})), sim::simulate(base, nullptr).metrics, "full");
  EXPECT_EQ(without_blocks(resolved, {"impedance"}).find("impedance:"), std::string::npos);
  // The projection: ablating it is the run with task_space.project false.
  const std::string ctl =
      "controller={scheme: composite, tasks: {feedback: {period: 0.001}, feedforward: {period: 0.001}}, "
      "feedforward: {regressor: base}, adaptation: {P: 0.2}, feedback: {K1: [100, 150, 50, 4, 4, 2]}, "
      "task_space: {project: PROJECT, motion: [1, 1, 0, 1, 1, 1]}}";
  auto with = [&](const std::string& p) {
    std::string c = ctl;
    c.replace(c.find("PROJECT"), 7, p);
    return load(file, {"duration=1", "expect={}", c});
  };
  const sim::Scenario projected = with("true");
  names.clear();
  for (const auto& b : removable_blocks(projected)) names.push_back(b.name);
  EXPECT_NE(std::find(names.begin(), names.end(), "projection"), names.end());
  const std::string variant = without_blocks(io::to_yaml(projected), {"projection"});
  expect_same(run_yaml(variant), sim::simulate(with("false"), nullptr).metrics, "-projection");
  EXPECT_NE(run_yaml(variant).max_abs_e, sim::simulate(projected, nullptr).metrics.max_abs_e);
}

// The numbered blocks are named as the run file names them (issue 21: adaptive_feedback.0 in
// ablate, adaptive_feedback_1 in the file): the first adaptive feedback block is the file's
// input/adaptive_feedback_1, the first extra adaptation filter the one whose estimate is x_bar_2;
// and a variant without one of them is the scenario without that item of its list.
TEST(Ablate, NumberedBlocksCarryTheRunFilesNames) {
  const std::vector<std::string> sets{"duration=1", "expect={}", "controller.extra_adaptation=[{P: 5}, {P: 2}]",
                                      "controller.adaptive_feedback=[{K3: 400, Pf: 20, P4: 0.5}, {K3: 100, Pf: 10, P4: 0.5}]"};
  const sim::Scenario base = load(kCh4, sets);
  std::vector<std::string> names;
  for (const auto& b : removable_blocks(base)) names.push_back(b.name);
  for (const char* n : {"extra_adaptation_2", "extra_adaptation_3", "adaptive_feedback_1", "adaptive_feedback_2"})
    EXPECT_NE(std::find(names.begin(), names.end(), n), names.end()) << n;
  // The names of the run file's datasets for the same scenario.
  std::vector<std::string> channels;
  struct Names : sim::LogSink {
    std::vector<std::string>* out = nullptr;
    void begin(const ChannelList& c) override {
      for (const auto& ch : c) out->push_back(ch.path);
    }
    bool channels_only() const override { return true; }
    void row() override {}
    void end(const sim::RunResult&) override {}
  } sink;
  sink.out = &channels;
  sim::simulate(base, &sink);
  auto has = [&](const std::string& n) { return std::find(channels.begin(), channels.end(), n) != channels.end(); };
  EXPECT_TRUE(has("input/adaptive_feedback_1") && has("input/adaptive_feedback_2"));
  EXPECT_TRUE(has("controller/feedforward/x_bar_2") && has("controller/feedforward/x_bar_3"));
  // Removing adaptive_feedback_2 keeps the first block; removing extra_adaptation_2 keeps x_bar_3's filter.
  const std::string resolved = io::to_yaml(base);
  std::vector<std::string> second_af = sets;
  second_af.back() = "controller.adaptive_feedback=[{K3: 400, Pf: 20, P4: 0.5}]";
  expect_same(run_yaml(without_blocks(resolved, {"adaptive_feedback_2"})), sim::simulate(load(kCh4, second_af), nullptr).metrics,
              "-adaptive_feedback_2");
  std::vector<std::string> first_extra = sets;
  first_extra[2] = "controller.extra_adaptation=[{P: 2}]";
  expect_same(run_yaml(without_blocks(resolved, {"extra_adaptation_2"})), sim::simulate(load(kCh4, first_extra), nullptr).metrics,
              "-extra_adaptation_2");
  EXPECT_THROW(without_blocks(resolved, {"extra_adaptation_1"}), InputError);  // x_bar (unnumbered) is the feedforward's
}

// A composite with an integral block of gain K2 = 0 (it adds exactly 0 to u): the elimination
// removes it first, at exactly the full law's index; it never removes the feedback, without
// which the arm is not held against gravity (the single removal diverges).
TEST(Ablate, EliminationRemovesTheInertBlockFirstAndKeepsTheFeedback) {
  AblateSpec spec;
  spec.base.source = kCh4;
  spec.base.scenario_text = read_file(kCh4);
  spec.base.sets = {"duration=10", "expect={}", "controller.scheme=composite", "controller.integral={K2: 0}"};
  spec.base.base_seed = 1;
  spec.objective = parse_objective("rms_e");
  spec.factor = 1.5;
  spec.repeats = 1;
  sweep::PoolOptions pool;
  pool.jobs = 2;
  const AblateResult r = ablate(spec, pool);
  std::vector<std::string> names;
  for (const auto& b : r.blocks) names.push_back(b.name);
  EXPECT_EQ(names, (std::vector<std::string>{"feedforward", "adaptation", "rho", "feedback", "integral",
                                             "adaptive_feedback_1"}));
  ASSERT_FALSE(r.elimination.empty());
  EXPECT_EQ(r.elimination.front().removed, (std::vector<std::string>{"integral"}));
  EXPECT_EQ(r.elimination.front().objective, r.full.objective);
  for (const auto& v : r.elimination) {
    EXPECT_EQ(std::count(v.removed.begin(), v.removed.end(), "feedback"), 0);
    EXPECT_LE(v.objective, spec.factor * r.full.objective);
  }
  for (const auto& v : r.single) {
    if (v.removed == std::vector<std::string>{"feedback"}) {
      EXPECT_EQ(v.outcome.status, sweep::RunStatus::diverged);
    }
  }
  EXPECT_GT(r.full.time.samples, 0);
  EXPECT_GT(r.full.time.run_median, 0);
  EXPECT_GT(r.full.time.resolution, 0);
  EXPECT_TRUE(std::isnan(r.full.time.saved_median));  // the reference saves nothing
}

// The timing never reports a saving within its resolution as a number (issue 21: a controller
// time of -0.0385 µs per step, after a clock overhead of 1.85 µs was subtracted from 0.5 µs):
// every variant's saving is either resolved -- its median beyond the resolution, its bootstrap
// interval of one sign and holding the median -- or NaN; the whole runs' times per step are positive.
TEST(Ablate, TimingIsResolvedOrNaNNeverBelowTheResolution) {
  AblateSpec spec;
  spec.base.source = kCh4;
  spec.base.scenario_text = read_file(kCh4);
  spec.base.sets = {"duration=2", "expect={}"};
  spec.base.base_seed = 1;
  spec.objective = parse_objective("rms_e");
  spec.repeats = 3;
  std::size_t calls = 0, last_done = 0, total = 0;
  spec.on_timing_progress = [&](const sweep::Progress& p) {
    EXPECT_GE(p.done, last_done);
    last_done = p.done;
    total = p.total;
    ++calls;
  };
  sweep::PoolOptions pool;
  pool.jobs = 2;
  const AblateResult r = ablate(spec, pool);
  // The progress of the timing phase: every run, repeats x (the variants + 2 full runs).
  std::size_t timed = 0;
  for (const auto& v : r.single) timed += v.refused.empty() && v.outcome.status == sweep::RunStatus::completed;
  for (const auto& v : r.elimination)
    timed += std::none_of(r.single.begin(), r.single.end(), [&](const Variant& s) { return s.removed == v.removed; });
  EXPECT_EQ(total, 3 * (timed + 2));
  EXPECT_EQ(last_done, total);
  EXPECT_GT(calls, timed);
  for (const auto* vs : {&r.single, &r.elimination})
    for (const auto& v : *vs) {
      if (!v.refused.empty()) continue;
      const ControllerTime& t = v.time;
      if (v.outcome.status != sweep::RunStatus::completed) {  // not timed: a shorter run
        EXPECT_TRUE(std::isnan(t.run_median) && std::isnan(t.saved_median)) << v.label();
        continue;
      }
      EXPECT_EQ(t.repeats, 3) << v.label();
      EXPECT_GT(t.run_median, 0) << v.label();
      EXPECT_EQ(t.resolution, r.full.time.resolution);
      if (t.resolved) {
        EXPECT_GT(std::abs(t.saved_median), t.resolution) << v.label();
        EXPECT_LE(t.saved_lo, t.saved_median) << v.label();
        EXPECT_GE(t.saved_hi, t.saved_median) << v.label();
        EXPECT_TRUE(t.saved_lo > 0 || t.saved_hi < 0) << v.label();
      } else {
        EXPECT_TRUE(std::isnan(t.saved_median) && std::isnan(t.saved_lo) && std::isnan(t.saved_hi)) << v.label();
      }
    }
  // The CSV says the same: an unresolved saving is empty (NaN), with the flag 0.
  const std::string csv = ablate_csv(r);
  EXPECT_NE(csv.find(",saved_s_per_step_median,"), std::string::npos);
  EXPECT_NE(csv.find(",saved_resolved,resolution_s_per_step,"), std::string::npos);
  EXPECT_EQ(csv.find("clock_overhead"), std::string::npos);
}

}  // namespace
}  // namespace racsim::design
