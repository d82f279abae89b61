#pragma GCC diagnostic ignored "-Wmismatched-new-delete"  // the replaced operator new allocates with malloc
// No heap allocation inside the step loop: global operator new is counted
// between the sink's begin() (after setup) and end() (after the last step).
#include <gtest/gtest.h>

#include <atomic>
#include <cmath>
#include <cstdlib>
#include <new>

#include "racsim/io/scenario_yaml.h"
#include "racsim/model/kinematics.h"
#include "racsim/sim/simulation.h"

namespace {
std::atomic<long> g_allocations{0};
}

void* operator new(std::size_t n) {
  ++g_allocations;
  if (void* p = std::malloc(n ? n : 1)) return p;
  throw std::bad_alloc();
}
void* operator new[](std::size_t n) { return operator new(n); }
void* operator new(std::size_t n, std::align_val_t a) {
  ++g_allocations;
  if (void* p = std::aligned_alloc(static_cast<std::size_t>(a), (n + static_cast<std::size_t>(a) - 1) /
                                                                    static_cast<std::size_t>(a) * static_cast<std::size_t>(a)))
    return p;
  throw std::bad_alloc();
}
void operator delete(void* p) noexcept { std::free(p); }
void operator delete(void* p, std::size_t) noexcept { std::free(p); }
void operator delete[](void* p) noexcept { std::free(p); }
void operator delete[](void* p, std::size_t) noexcept { std::free(p); }
void operator delete(void* p, std::align_val_t) noexcept { std::free(p); }
void operator delete(void* p, std::size_t, std::align_val_t) noexcept { std::free(p); }

namespace racsim::sim {
namespace {

// Copies every row into preallocated storage, as the HDF5 writer's buffers do.
class CountingSink final : public LogSink {
 public:
  void begin(const ChannelList& c) override {
    channels_ = c;
    std::size_t width = 0;
    for (const auto& ch : c) width += static_cast<std::size_t>(ch.width);
    buf_.assign(width, 0.0);
    at_begin = g_allocations.load();
  }
  void row() override {
    std::size_t i = 0;
    for (const auto& ch : channels_)
      for (int j = 0; j < ch.width; ++j) buf_[i++] = ch.data[j];
    ++rows;
  }
  void end(const RunResult&) override { at_end = g_allocations.load(); }
  long at_begin = 0, at_end = 0, rows = 0;

 private:
  ChannelList channels_;
  std::vector<double> buf_;
};

Scenario busy_scenario() {
  Scenario s;
  s.duration = 2;
  s.trajectory[0].cos = {model::CosineTerm{0, 1, 5, 0}};
  s.trajectory[1].cos = {model::CosineTerm{0, 1, 3, 0}};
  s.controller = control::ControllerConfig::preset("composite");
  s.controller.tasks["feedforward"].period = 0.004;  // dual timing (a stable rate for these gains)
  s.controller.feedforward = control::FeedforwardConfig{};
  s.controller.feedforward->rho = 10;
  s.controller.adaptation = control::AdaptationConfig{};
  s.controller.adaptation->P = Diag(20.0);
  s.controller.adaptation->P2 = Diag(0.01);
  s.controller.feedback = control::FeedbackConfig{"feedback", Diag(std::vector<double>{360, 105})};
  s.controller.integral = control::IntegralConfig{"feedback", Diag(1.0), Diag(0.0)};
  s.events.push_back(EventConfig{1.0, "m2", std::nullopt, 2.0, std::nullopt});
  s.noise.q = Diag(5e-4);
  s.noise.qd = Diag(5e-4);
  s.noise.type = "gaussian";
  s.disturbance.sine = model::SineDisturbanceConfig{Diag(1.0), 2, 0};
  return s;
}

TEST(Allocation, StepLoopDoesNotTouchTheHeap) {
  for (const char* method : {"rk45", "rk4"}) {
    Scenario s = busy_scenario();
    s.integrator.method = method;
    resolve(s);
    CountingSink sink;
    const RunResult r = simulate(s, &sink);
    ASSERT_EQ(r.status, Status::completed);
    ASSERT_GT(sink.rows, 900);
    EXPECT_GT(sink.at_begin, 0);  // the counter works: setup allocated
    EXPECT_EQ(sink.at_end - sink.at_begin, 0) << method << ": allocations inside the step loop";
  }
}

TEST(Allocation, FlexibleArmStepLoopWithAdaptiveSubStepsDoesNotTouchTheHeap) {
  // The chapter 6 loop: three tasks, the compensator, the 11-parameter regressor, noise and
  // payload events, integrated by rk45_adaptive (sub-steps at the friction corner).
  Scenario s;
  s.duration = 1;
  s.plant.type = "flexible2";
  s.trajectory[0].cos = {model::CosineTerm{0, -1, 3, 0}};
  s.trajectory[1].cos = {model::CosineTerm{0, -1, 2.5, 0}};
  s.controller = control::ControllerConfig::preset("flexible");
  s.controller.prestart = true;
  s.controller.lambda = Diag(18.0);
  s.controller.feedforward->rho = 0;
  s.controller.adaptation->P = Diag(2.0);
  s.controller.feedback->K1 = Diag(std::vector<double>{300, 120});
  s.controller.adaptive_feedback[0].K3 = Diag(50.0);
  s.controller.flexibility->Kcv = Diag(220.0);
  s.controller.flexibility->Kcp = Diag(9000.0);
  s.controller.flexibility->Knt = Diag(9001.0);
  s.events.push_back(EventConfig{0.5, "m2", std::nullopt, std::nullopt, 5.0});
  s.noise.q = Diag(5e-4);
  s.noise.qd = Diag(5e-4);
  s.saturation = Diag(700.0);
  s.integrator.step = 0.001;
  resolve(s);
  ASSERT_EQ(s.integrator.method, "rk45_adaptive");
  CountingSink sink;
  const RunResult r = simulate(s, &sink);
  ASSERT_EQ(r.status, Status::completed) << r.reason;
  ASSERT_GT(r.substeps, r.steps);  // the sub-stepping was exercised
  EXPECT_GT(sink.at_begin, 0);
  EXPECT_EQ(sink.at_end - sink.at_begin, 0) << "allocations inside the flexible step loop";
}

TEST(Allocation, SerialArmStepLoopsDoNotTouchTheHeapForAnyJointCount) {
  // The 6-DOF PUMA (recursive dynamics, base regressor from a QR, payload events, noise) and the
  // thesis's two-link arm as a serial plant, every rigid block on the way.
  for (const char* file : {"puma560_slotine_li.yaml", "two_link_thesis_slotine_li.yaml"}) {
    io::LoadOptions o;
    o.sets = {"duration=3", "noise={q: 5e-4, qd: 5e-4}", "controller.adaptation.P=0.2"};
    const Scenario s = io::load_scenario_file(std::string(RACSIM_SOURCE_DIR "/scenarios/serial/") + file, o);
    CountingSink sink;
    const RunResult r = simulate(s, &sink);
    ASSERT_EQ(r.status, Status::completed) << file << ": " << r.reason;
    EXPECT_GT(sink.at_begin, 0);
    EXPECT_EQ(sink.at_end - sink.at_begin, 0) << file << ": allocations inside the step loop";
  }
}

TEST(Allocation, TaskSpaceLawsDoNotTouchTheHeap) {
  // Impedance control of the PUMA's tool, and hybrid control pressing it on a table (the task
  // trajectory's IK, the task-space signals at every sample, the phases' selections, the force
  // block on the F/T sensor's wrench, the Jᵀ map; the touch is at 2.04 s).
  for (const char* file : {"puma560_impedance_free.yaml", "puma560_hybrid_press_circle.yaml"}) {
    io::LoadOptions o;
    o.sets = {"duration=2.5", "noise={q: 5e-4, qd: 5e-4}"};
    const Scenario s = io::load_scenario_file(std::string(RACSIM_SOURCE_DIR "/scenarios/contact/") + file, o);
    CountingSink sink;
    const RunResult r = simulate(s, &sink);
    ASSERT_EQ(r.status, Status::completed) << file << ": " << r.reason;
    EXPECT_GT(sink.at_begin, 0);
    EXPECT_EQ(sink.at_end - sink.at_begin, 0) << file << ": allocations inside the task-space step loop";
  }
}

TEST(Allocation, AContactRunWithItsSensorDoesNotTouchTheHeap) {
  // The PUMA pressed on a table (scenarios/contact): the contact in every stage, its transitions
  // located inside the steps, the F/T sensor's noise, filter and delay line (docs/contact.md).
  io::LoadOptions o;
  o.sets = {"duration=3", "expect={}"};
  const Scenario s = io::load_scenario_file(RACSIM_SOURCE_DIR "/scenarios/contact/puma560_press.yaml", o);
  CountingSink sink;
  const RunResult r = simulate(s, &sink);
  ASSERT_EQ(r.status, Status::completed) << r.reason;
  ASSERT_GT(r.substeps, r.steps);  // transitions were located (split steps)
  EXPECT_GT(sink.at_begin, 0);
  EXPECT_EQ(sink.at_end - sink.at_begin, 0) << "allocations inside the contact step loop";
}

TEST(Allocation, TaskTrajectoryStepLoopsDoNotTouchTheHeap) {
  // A task-space reference: the IK at every instant (Newton steps, the exact derivatives), the
  // task signals at every sample, the tool's logged channels at every row.
  for (const char* file : {"puma560_task_line_circle.yaml", "two_link_task_circle.yaml"}) {
    io::LoadOptions o;
    o.sets = {"duration=3", "noise={q: 5e-4, qd: 5e-4}"};
    const Scenario s = io::load_scenario_file(std::string(RACSIM_SOURCE_DIR "/scenarios/serial/") + file, o);
    ASSERT_TRUE(s.task_trajectory) << file;
    CountingSink sink;
    const RunResult r = simulate(s, &sink);
    ASSERT_EQ(r.status, Status::completed) << file << ": " << r.reason;
    EXPECT_GT(sink.at_begin, 0);
    EXPECT_EQ(sink.at_end - sink.at_begin, 0) << file << ": allocations inside the step loop";
  }
}

TEST(Allocation, KinematicsCallsDoNotTouchTheHeap) {
  // Every kinematics call (model/kinematics.h) at every link of the PUMA, with a tool offset.
  const Scenario s = io::load_scenario_file(RACSIM_SOURCE_DIR "/scenarios/serial/puma560_slotine_li.yaml");
  const model::SerialArm arm(s.plant.arm);
  JVec q(6), qd(6);
  q << 0.1, 0.7, 2.9, -0.4, 0.6, 0.2;
  qd << 0.5, -1.0, 0.3, 2.0, -1.5, 0.8;
  model::Jacobian J;
  model::Pose pose;
  double sum = 0;
  const long before = g_allocations.load();
  for (int link = 0; link < 6; ++link) {
    model::ToolFrame tool;
    tool.link = link;
    tool.p = Eigen::Vector3d(0, 0.01, 0.1);
    sum += model::frame_pose(arm, q, tool).p.sum();
    model::jacobian(arm, q, tool, J, &pose);
    sum += J.sum() + model::jacobian_dot_qdot(arm, q, qd, tool).sum() + model::frame_motion(arm, q, qd, tool).velocity.sum();
    for (auto rows : {model::JacobianRows::all, model::JacobianRows::linear, model::JacobianRows::angular})
      sum += model::sigma_min(J, rows);
  }
  const long after = g_allocations.load();
  EXPECT_TRUE(std::isfinite(sum));
  EXPECT_GT(before, 0);  // the counter works: loading the scenario allocated
  EXPECT_EQ(after - before, 0) << "allocations in the kinematics";
}

}  // namespace
}  // namespace racsim::sim
