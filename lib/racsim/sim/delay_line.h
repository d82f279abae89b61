#pragma once
// One output's path through its task's delay (SPEC 2, 8): the output computed
// at sample k takes effect at sample k + d and is held (ZOH) until replaced;
// before the first one takes effect the held value is 0, or with prestart the
// output of sample 0 (the controller was running at rest before t = 0).
// The scheduler keeps one per block; the flexibility compensator and the SISO
// controllers, which sit outside the blocks, keep their own.

#include <cstddef>
#include <vector>

namespace racsim::sim {

template <class T>
class DelayLine {
 public:
  DelayLine() = default;
  /// `zero` is the held value before the first output (without prestart).
  DelayLine(int delay, bool prestart, const T& zero)
      : ring_(static_cast<std::size_t>(delay + 1), zero), zero_(zero), delay_(delay), prestart_(prestart) {}

  /// Stores the output of sample k (k = 0, 1, 2, ... in order); returns the value held from now on.
  const T& push(long k, const T& out) {
    const std::size_t slots = ring_.size();
    ring_[static_cast<std::size_t>(k) % slots] = out;
    if (k >= delay_) return ring_[static_cast<std::size_t>(k - delay_) % slots];
    return prestart_ ? ring_[0] : zero_;
  }

 private:
  std::vector<T> ring_;
  T zero_{};
  int delay_ = 0;
  bool prestart_ = false;
};

}  // namespace racsim::sim
