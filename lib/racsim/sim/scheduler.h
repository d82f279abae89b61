#pragma once
// Sampled-data scheduler (SPEC 2, SPEC 8): tasks at integer multiples of a
// base tick, one-sample (configurable) delay, zero-order hold.
//
// Time is the integer tick counter n (t = n · tick, never a float sum). Task i
// has period p_i ticks and delay d_i samples. At a tick with n mod p_i = 0
// (sample k = n / p_i) the task computes u_{i,k} from the measurement at t_k,
// and its held output becomes
//
//   held_i = u_{i,k−d_i}       (k ≥ d_i)
//   held_i = 0                 (k < d_i; with prestart: u_{i,0})
//
// so an output is applied from t_{k+d_i} until replaced. The plant input is
// Σ_i held_i. Held outputs are kept per block, so the logged input parts
// (feedforward, feedback, integral) are exactly what the plant receives.

#include <limits>
#include <string>
#include <vector>

#include "racsim/control/controller.h"
#include "racsim/sim/delay_line.h"

namespace racsim::sim {


class Scheduler {
 public:
  /// `tick` must divide every task period (checked when the scenario is read);
  /// throws std::invalid_argument otherwise.
  Scheduler(control::Controller& controller, double tick);

  /// True when some task samples at tick n. Between two due ticks it is two comparisons: the
  /// next due tick after the last one asked is kept (any order of n is answered right).
  bool due(long n) const {
    if (n > asked_ && n < next_due_) {
      asked_ = n;
      return false;
    }
    return due_slow(n);
  }
  /// Runs every task due at tick n on signals s and updates the held outputs.
  void run(long n, const control::Signals& s);

  /// Σ of the held outputs (N·m), the plant input before saturation.
  const JVec& held_sum() const { return sum_; }
  /// Held output of block b (blocks numbered across tasks in order).
  const JVec& held(int b) const { return held_[b]; }
  int block_count() const { return static_cast<int>(held_.size()); }
  /// Block b.
  const control::Block& block(int b) const { return *blocks_[b]; }

  /// Period of task i in ticks.
  long period_ticks(int i) const { return tasks_[i].period; }
  /// The tasks' periods in ticks, in order.
  std::vector<long> periods() const;
  /// The first tick from which every task's held output is one it computed (max period × delay).
  long startup_ticks() const;

  /// Its state (core/state_visitor.h): each block's held output ("held/<block>") and the
  /// slots of its delay line ("delay/<block>"); the held sum follows.
  void visit_state(StateVisitor& v);
  /// The held outputs and delay lines of o, a scheduler of the same controller configuration.
  void copy_from(const Scheduler& o) {
    held_ = o.held_;
    lines_ = o.lines_;
    sum_ = o.sum_;
  }

 private:
  struct TaskState {
    control::Task* task;
    long period;              // ticks
    int first_block;          // index into held_ and lines_
    mutable long k = -1;      // its sample number at tick slow_n_, −1 if it does not sample there
  };
  bool due_slow(long n) const;

  control::Controller& controller_;
  std::vector<TaskState> tasks_;
  std::vector<JVec> held_;
  std::vector<DelayLine<JVec>> lines_;  // per block
  std::vector<const control::Block*> blocks_;
  std::vector<std::string> held_names_, line_names_;  // "held/<block>", "delay/<block>"
  JVec sum_;
  // due()'s memory: the last tick asked through due_slow() or since, and the first due tick after
  // it; the tick due_slow() last answered (for which the tasks' k hold).
  mutable long asked_ = -1, next_due_ = 0, slow_n_ = std::numeric_limits<long>::min();
};

}  // namespace racsim::sim
