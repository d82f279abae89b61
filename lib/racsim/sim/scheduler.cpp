#include "racsim/sim/scheduler.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>

namespace racsim::sim {

Scheduler::Scheduler(control::Controller& controller, double tick) : controller_(controller) {
  const JVec zero = JVec::Zero(controller_.lambda.size());
  int first = 0;
  for (auto& t : controller_.tasks) {
    const double ratio = t.period / tick;
    const long p = std::lround(ratio);
    if (p < 1 || std::abs(ratio - static_cast<double>(p)) > 1e-9 * ratio)
      throw std::invalid_argument("task " + t.name + ": period is not a multiple of the tick");
    const int nb = static_cast<int>(t.blocks.size());
    tasks_.push_back(TaskState{&t, p, first});
    for (const auto& b : t.blocks) {
      blocks_.push_back(b.get());
      lines_.emplace_back(t.delay_samples, controller_.prestart, zero);
      held_names_.push_back("held/" + b->name());
      line_names_.push_back("delay/" + b->name());
    }
    first += nb;
  }
  held_.assign(static_cast<std::size_t>(first), zero);
  sum_ = zero;
}

std::vector<long> Scheduler::periods() const {
  std::vector<long> p;
  for (const auto& t : tasks_) p.push_back(t.period);
  return p;
}

long Scheduler::startup_ticks() const {
  long n = 0;
  for (const auto& t : tasks_) n = std::max(n, t.period * t.task->delay_samples);
  return n;
}

void Scheduler::visit_state(StateVisitor& v) {
  for (std::size_t i = 0; i < held_.size(); ++i) {
    v(held_names_[i], "u", held_[i].data(), static_cast<int>(held_[i].size()), StateKind::joints);
    lines_[i].visit_state(v, line_names_[i]);
  }
  // The held sum, as compute() forms it.
  for (Eigen::Index i = 0; i < sum_.size(); ++i) {
    double s = 0;
    for (const auto& h : held_) s += h(i);
    sum_(i) = s;
  }
}

bool Scheduler::due_slow(long n) const {
  bool due = false;
  long next = std::numeric_limits<long>::max();
  for (auto& t : tasks_) {
    const long k = n / t.period - (n % t.period < 0);  // floor(n / period), n may be negative
    t.k = k * t.period == n ? k : -1;
    if (t.k >= 0) due = true;
    next = std::min(next, (k + 1) * t.period);
  }
  asked_ = n;
  slow_n_ = n;
  next_due_ = next;
  return due;
}

void Scheduler::run(long n, const control::Signals& s) {
  bool changed = false;
  if (n != slow_n_) due_slow(n);  // each task's sample number at n (due() asked at n already: no division)
  for (auto& ts : tasks_) {
    if (ts.k < 0) continue;
    const long k = ts.k;
    const int nb = static_cast<int>(ts.task->blocks.size());
    // Compute u_k for every block of the task; each holds u_{k−d} (or 0 / u_0 before the first one).
    for (int b = 0; b < nb; ++b) {
      const auto i = static_cast<std::size_t>(ts.first_block + b);
      held_[i] = lines_[i].push(k, ts.task->blocks[b]->update(s));
    }
    changed = true;
  }
  if (changed) {
    const auto n = sum_.size();
    for (Eigen::Index i = 0; i < n; ++i) {
      double s = 0;
      for (const auto& h : held_) s += h(i);
      sum_(i) = s;
    }
  }
}

}  // namespace racsim::sim
