#pragma once
// The dynamic state of a loop, visited piece by piece: every object that holds
// state across instants (the plant's integrator state, a filter's last input
// and output, an estimate, a held output, a delay line's slots) hands each of
// its arrays of doubles to a StateVisitor, in a fixed order. One visitor reads
// them (to stack the loop's state vector), another writes them (to set it);
// the analysis layer (analysis/) perturbs and linearizes the loop through it.
//
// Names: `owner` is the block or part ("plant", "feedforward", "held/feedback"),
// `field` the array ("x_bar", "u_prev"). Views only: visiting allocates nothing.

#include <algorithm>
#include <string_view>
#include <vector>

namespace racsim {

/// What an array is: a per-joint vector (entry i belongs to joint i), a parameter estimate or
/// the adaptation filter's own memory (its neutral directions are told apart, analysis/), or
/// anything else.
enum class StateKind { joints, estimate, other };

class StateVisitor {
 public:
  virtual ~StateVisitor() = default;
  /// n doubles at p, of the given kind.
  virtual void operator()(std::string_view owner, std::string_view field, double* p, int n, StateKind kind) = 0;
};

/// Copies the state out to `at`, advancing it.
struct StateCopyOut final : StateVisitor {
  double* at = nullptr;
  void operator()(std::string_view, std::string_view, double* p, int n, StateKind) override {
    at = std::copy(p, p + n, at);
  }
};
/// Writes the state from `at`, advancing it.
struct StateCopyIn final : StateVisitor {
  const double* at = nullptr;
  void operator()(std::string_view, std::string_view, double* p, int n, StateKind) override {
    std::copy(at, at + n, p);
    at += n;
  }
};
/// Appends the state to `out`.
struct StateAppend final : StateVisitor {
  std::vector<double>* out = nullptr;
  void operator()(std::string_view, std::string_view, double* p, int n, StateKind) override {
    out->insert(out->end(), p, p + n);
  }
};

}  // namespace racsim
