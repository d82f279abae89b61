#pragma once
// Plant-parameter events (SPEC 1.4) at integer ticks: applied at the start of
// their instant, before that instant's sample (SPEC 8), in time order (and in
// file order at equal times).

#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

#include "racsim/sim/scenario.h"

namespace racsim::sim {

class EventQueue {
 public:
  /// Events after `duration` never act (a sweep may shorten a run below its events).
  EventQueue(const std::vector<EventConfig>& events, double tick, double duration) {
    for (const auto& e : events) {
      if (e.t > duration) continue;
      const ParamOp op = e.set ? ParamOp::set : e.scale ? ParamOp::scale : ParamOp::add;
      pending_.push_back({ticks(e.t, tick), e.param, op, e.set ? *e.set : e.scale ? *e.scale : *e.add});
    }
    std::stable_sort(pending_.begin(), pending_.end(), [](const Item& a, const Item& b) { return a.tick < b.tick; });
  }
  /// Applies every event due at tick n to the plant (plant.apply(name, op, value)); true if any.
  template <class Plant>
  bool apply_due(long n, Plant& plant) {
    bool any = false;
    while (next_ < pending_.size() && pending_[next_].tick == n) {
      const auto& e = pending_[next_++];
      plant.apply(e.param, e.op, e.value);
      any = true;
    }
    return any;
  }
  /// How many events have acted: two queues of one scenario at the same cursor left their
  /// plants alike.
  std::size_t cursor() const { return next_; }
  void set_cursor(std::size_t c) { next_ = c; }

 private:
  struct Item {
    long tick;
    std::string param;
    ParamOp op;
    double value;
  };
  std::vector<Item> pending_;
  std::size_t next_ = 0;
};

}  // namespace racsim::sim
