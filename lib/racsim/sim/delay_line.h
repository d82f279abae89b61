#pragma once
// One output's path through its task's delay (SPEC 2, 8): the output computed
// at sample k takes effect at sample k + d and is held (ZOH) until replaced;
// before the first one takes effect the held value is 0, or with prestart the
// output of sample 0 (the controller was running at rest before t = 0).
// The scheduler keeps one per block; the flexibility compensator and the SISO
// controllers, which sit outside the blocks, keep their own.

#include <cstddef>
#include <string_view>
#include <type_traits>
#include <vector>

#include "racsim/core/state_visitor.h"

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
    last_ = k;
    ring_[slot(k)] = out;
    if (k >= delay_) return ring_[slot(k - delay_)];
    return prestart_ ? ring_[0] : zero_;
  }

  int delay() const { return delay_; }

  /// Its state (core/state_visitor.h): the d outputs waiting to take effect, newest first
  /// ("u_k-1", ..., "u_k-d" for the next sample k); the slot the next sample overwrites is
  /// not state. T is a double or an Eigen vector (of the given kind: per joint by default).
  void visit_state(StateVisitor& v, std::string_view owner, StateKind kind = StateKind::joints) {
    static constexpr const char* kAges[] = {"u_k-1", "u_k-2", "u_k-3", "u_k-4", "u_k-5", "u_k-6", "u_k-7", "u_k-8"};
    const long slots = static_cast<long>(ring_.size());
    for (long i = 0; i < delay_; ++i) {
      const auto at = static_cast<std::size_t>((((last_ - i) % slots) + slots) % slots);
      const std::string_view f = i < 8 ? std::string_view(kAges[i]) : std::string_view("u_k-older");
      if constexpr (std::is_arithmetic_v<T>) v(owner, f, &ring_[at], 1, StateKind::other);
      else v(owner, f, ring_[at].data(), static_cast<int>(ring_[at].size()), kind);
    }
  }

 private:
  // Sample k's slot: k mod the slot count (a mask for 1, 2, 4, ... slots: no division).
  std::size_t slot(long k) const {
    const std::size_t slots = ring_.size(), u = static_cast<std::size_t>(k);
    return (slots & (slots - 1)) == 0 ? u & (slots - 1) : u % slots;
  }

  std::vector<T> ring_;
  T zero_{};
  int delay_ = 0;
  bool prestart_ = false;
  long last_ = -1;  // the last sample stored
};

}  // namespace racsim::sim
