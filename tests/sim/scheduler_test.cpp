// Scheduler timing: a counter-like block outputs the time of its sample; the
// held output must show it applied exactly delay_samples periods later and
// held in between, for 2 ms and 10 ms tasks together.
#include <gtest/gtest.h>

#include <cmath>

#include "racsim/sim/scheduler.h"

namespace racsim::sim {
namespace {

// Outputs (1 + t_k, 1 + 1000 t_k): never 0, so "nothing applied yet" is visible.
class SampleTimeBlock final : public control::Block {
 public:
  SampleTimeBlock() : Block("counter") {}
  const JVec& update(const control::Signals& s) override {
    out_ = Vec2(1 + s.t, 1 + 1000 * s.t);
    return out_;
  }
  void reset() override {}
  JVec out_;
};

control::Signals at(double t) {
  control::Signals s;
  s.t = t;
  return s;
}

std::unique_ptr<control::Controller> two_tasks(int delay_fast, int delay_slow, bool prestart) {
  auto c = std::make_unique<control::Controller>();
  c->lambda = Vec2(20, 20);  // two joints
  c->prestart = prestart;
  c->tasks.push_back({"fast", 0.002, delay_fast, {}});
  c->tasks.back().blocks.push_back(std::make_unique<SampleTimeBlock>());
  c->tasks.push_back({"slow", 0.010, delay_slow, {}});
  c->tasks.back().blocks.push_back(std::make_unique<SampleTimeBlock>());
  return c;
}

// Expected held output of a task at tick n: the output of sample k − d (k = ⌊n/p⌋).
double expected(long n, long p, int d, double T, bool prestart) {
  const long k = n / p;
  if (k >= d) return 1 + static_cast<double>(k - d) * T;
  return prestart ? 1.0 : 0.0;
}

void check(int d_fast, int d_slow, bool prestart) {
  const double tick = 0.0005;
  auto c = two_tasks(d_fast, d_slow, prestart);
  Scheduler s(*c, tick);
  ASSERT_EQ(s.period_ticks(0), 4);
  ASSERT_EQ(s.period_ticks(1), 20);
  for (long n = 0; n <= 400; ++n) {
    const double t = static_cast<double>(n) * tick;
    EXPECT_EQ(s.due(n), n % 4 == 0);
    if (s.due(n)) s.run(n, at(t));
    const double fast = expected(n, 4, d_fast, 0.002, prestart);
    const double slow = expected(n, 20, d_slow, 0.010, prestart);
    ASSERT_NEAR(s.held(0)(0), fast, 1e-12) << "fast task, tick " << n << " delay " << d_fast;
    ASSERT_NEAR(s.held(1)(0), slow, 1e-12) << "slow task, tick " << n << " delay " << d_slow;
    ASSERT_NEAR(s.held_sum()(0), fast + slow, 1e-12);
  }
}

TEST(Scheduler, OneSampleDelayForBothTasks) { check(1, 1, false); }
TEST(Scheduler, ZeroDelayAppliesAtTheSampleInstant) { check(0, 0, false); }
TEST(Scheduler, TwoSampleDelay) { check(2, 2, false); }
TEST(Scheduler, MixedDelays) { check(0, 2, false); }
TEST(Scheduler, PrestartHoldsTheFirstOutputFromTimeZero) { check(1, 2, true); }

TEST(Scheduler, OneSampleDelayInstantsSpelledOut) {
  // 2 ms task, delay 1, tick 0.5 ms: the output sampled at t = 0 acts on
  // [2 ms, 4 ms), the one sampled at 2 ms on [4 ms, 6 ms).
  auto c = two_tasks(1, 1, false);
  Scheduler s(*c, 0.0005);
  std::vector<double> held;
  for (long n = 0; n <= 12; ++n) {
    if (s.due(n)) s.run(n, at(n * 0.0005));
    held.push_back(s.held(0)(0));
  }
  const std::vector<double> want = {0, 0, 0, 0, 1, 1, 1, 1, 1.002, 1.002, 1.002, 1.002, 1.004};
  for (std::size_t i = 0; i < want.size(); ++i) EXPECT_NEAR(held[i], want[i], 1e-12) << "tick " << i;
}

TEST(Scheduler, DueInAnyOrderOfTicksIsTheRemainderTest) {
  // due() remembers the next due tick after the last one asked: asked in order, backwards, in
  // jumps and again, it must say what n mod p says, for periods 6 and 10 ticks (due at 0, 6, 10, 12, ...).
  auto c = std::make_unique<control::Controller>();
  c->lambda = Vec2(20, 20);
  c->tasks.push_back({"a", 0.003, 1, {}});
  c->tasks.back().blocks.push_back(std::make_unique<SampleTimeBlock>());
  c->tasks.push_back({"b", 0.005, 1, {}});
  c->tasks.back().blocks.push_back(std::make_unique<SampleTimeBlock>());
  const Scheduler s(*c, 0.0005);
  auto truth = [](long n) { return n % 6 == 0 || n % 10 == 0; };
  std::vector<long> order;
  for (long n = 0; n <= 70; ++n) order.push_back(n);
  for (long n = 70; n >= 0; --n) order.push_back(n);
  for (long n : {3L, 59L, 7L, 60L, 61L, 1L, 11L, 12L, 12L, 13L, 29L, 30L, 31L, 9L, 10L}) order.push_back(n);
  int due = 0;
  for (long n : order) {
    EXPECT_EQ(s.due(n), truth(n)) << "tick " << n;
    due += truth(n);
  }
  EXPECT_GT(due, 20);  // the sequence asks at due ticks too
}

TEST(Scheduler, RejectsAPeriodThatIsNotAMultipleOfTheTick) {
  auto c = two_tasks(1, 1, false);
  EXPECT_THROW(Scheduler(*c, 0.0007), std::invalid_argument);
}

}  // namespace
}  // namespace racsim::sim
