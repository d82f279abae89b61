#include "racsim/sim/scheduler.h"

#include <cmath>
#include <stdexcept>
#include <string>

namespace racsim::sim {

Scheduler::Scheduler(control::Controller& controller, double tick) : controller_(controller) {
  int first = 0;
  for (auto& t : controller_.tasks) {
    const double ratio = t.period / tick;
    const long p = std::lround(ratio);
    if (p < 1 || std::abs(ratio - static_cast<double>(p)) > 1e-9 * ratio)
      throw std::invalid_argument("task " + t.name + ": period is not a multiple of the tick");
    const int nb = static_cast<int>(t.blocks.size());
    tasks_.push_back(TaskState{&t, p, t.delay_samples, first,
                               std::vector<Vec2>(static_cast<std::size_t>((t.delay_samples + 1) * nb), Vec2::Zero())});
    for (const auto& b : t.blocks) blocks_.push_back(b.get());
    first += nb;
  }
  held_.assign(static_cast<std::size_t>(first), Vec2::Zero());
}

bool Scheduler::due(long n) const {
  for (const auto& t : tasks_)
    if (n % t.period == 0) return true;
  return false;
}

void Scheduler::run(long n, const control::Signals& s) {
  bool changed = false;
  for (auto& ts : tasks_) {
    if (n % ts.period != 0) continue;
    const long k = n / ts.period;
    const int nb = static_cast<int>(ts.task->blocks.size());
    const int slots = ts.delay + 1;
    // Compute u_k for every block of the task into its ring slot.
    Vec2* out = &ts.line[static_cast<std::size_t>((k % slots) * nb)];
    for (int b = 0; b < nb; ++b) out[b] = ts.task->blocks[b]->update(s);
    // The output that takes effect now: u_{k−d}, or 0 / u_0 before the first one.
    const Vec2* src = nullptr;
    if (k >= ts.delay) src = &ts.line[static_cast<std::size_t>(((k - ts.delay) % slots) * nb)];
    else if (controller_.prestart) src = &ts.line[0];
    for (int b = 0; b < nb; ++b) held_[ts.first_block + b] = src ? src[b] : Vec2::Zero();
    changed = true;
  }
  if (changed) {
    sum_.setZero();
    for (const auto& h : held_) sum_ += h;
  }
}

}  // namespace racsim::sim
