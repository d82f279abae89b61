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

#include <string_view>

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

}  // namespace racsim
