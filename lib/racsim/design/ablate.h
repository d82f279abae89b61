#pragma once
// racsim ablate: which compensators of a composite law pay for themselves?
//
// The blocks of the scenario's controller (found in its resolved scenario):
//   feedforward          W x̄ with its adaptation (keys feedforward, adaptation, extra_adaptation)
//   adaptation           the adaptation only: x̄ held at x̄(0) (adaptation.P = 0, no extra filters)
//   rho                  the model feedback ρ M̄ y (feedforward.rho = 0), when ρ > 0
//   inertia, coriolis,   the parts of W x̄ (feedforward.compensate) of a serial arm's
//   gravity, friction    regressor (a regressor that has no such parts refuses them: not listed)
//   extra_adaptation_j   a further adaptation filter, j = 2, 3, ... (its estimate: the file's x_bar_j)
//   feedback             O(s) y (K1 y)
//   integral             K2 f
//   adaptive_feedback_j  K3 Y_f h, j = 1, 2, ... (the file's input/adaptive_feedback_j)
//   flexibility          the flexibility compensator (a flexible plant refuses to lose it)
// A variant removes a set of blocks from the resolved scenario and is run as
// scheme composite with the rest exactly as resolved (the full variant, with
// nothing removed, gives the original run's bits). A variant the scenario
// rules refuse (e.g. a flexible plant without its compensator) is listed with
// the reason and never run.
//
// First every block is removed alone. Then the greedy backward elimination:
// from the full law, among the blocks left, remove the one whose removal
// gives the smallest index while the variant completes and its index stays
// within `factor` times the full law's; stop when no removal meets that.
//
// The cost of a variant: whole runs, timed in this process (thread CPU time of sim::simulate,
// so that preemption by other processes does not count), `repeats` times: every repeat runs the
// full law, each variant reported, and the full law again, one after another. Per control step
// (RunResult::samples), a variant's saving in a repeat is the mean of that repeat's two full
// runs' time less its own; reported are the median over the repeats and its 90 % bootstrap
// interval. The resolution is the typical difference of the full law against itself: the median
// over the repeats of |its two runs' difference|, at least the clock's. A saving whose median is
// within it, or whose interval holds 0, is unresolved: NaN, and resolved = false. A variant that
// diverges is not timed (its run is shorter). docs/design.md.

#include <functional>
#include <string>
#include <vector>

#include "racsim/design/objective.h"
#include "racsim/sweep/sweep.h"

namespace racsim::design {

struct AblateBlock {
  std::string name;  ///< as above ("adaptive_feedback_1": the run file's name of the block)
  std::string what;  ///< for people
};

/// The removable blocks of a resolved scenario, in the order above.
std::vector<AblateBlock> removable_blocks(const sim::Scenario& s);
/// The resolved scenario `resolved_yaml` without the named blocks, as YAML (scheme composite).
/// Throws InputError for a name that is not a block of it.
std::string without_blocks(const std::string& resolved_yaml, const std::vector<std::string>& removed);

struct AblateSpec {
  sweep::SweepSpec base;  ///< scenario text, source, --set overrides, seed, limits (grid unused)
  Objective objective;    ///< what "hurts" means
  double factor = 2;      ///< the elimination keeps a removal whose index is at most factor · the full law's
  int repeats = 5;        ///< timing repeats (0: no timing)
  std::function<void(const sweep::Progress&)> on_timing_progress;  ///< the timing phase's progress (may be empty)
};

struct ControllerTime {
  double run_median = NAN;   ///< s of thread CPU time per control step of the whole run, median over the repeats
  double saved_median = NAN;  ///< s per step, the full law's less this variant's (NaN: unresolved, or the full law)
  double saved_lo = NAN, saved_hi = NAN;  ///< the median's 90 % bootstrap interval (NaN: unresolved)
  bool resolved = false;     ///< |median| > resolution and its interval on one side of 0
  double resolution = NAN;   ///< s per step: the full law against itself, the median |difference| over the repeats
  long samples = 0;          ///< control steps per run
  int repeats = 0;           ///< repeats timed
};

struct Variant {
  std::vector<std::string> removed;  ///< in the order removed
  std::string yaml;                  ///< the variant's scenario (empty when refused)
  std::string refused;               ///< why the scenario rules refuse it
  sweep::RunOutcome outcome;
  double objective = NAN;            ///< NaN unless completed
  ControllerTime time;
  std::string label() const;         ///< "full", "-feedback", "-integral-feedback"
};

struct AblateResult {
  std::string version, scenario_yaml;
  std::vector<AblateBlock> blocks;
  Variant full;
  std::vector<Variant> single;       ///< each block removed alone, in block order
  std::vector<Variant> elimination;  ///< the variant chosen at each step of the elimination
  std::string stop_reason;
  int joints = 0;
};

AblateResult ablate(const AblateSpec& spec, const sweep::PoolOptions& pool);

/// The table as CSV: one line per variant (full, each single removal, each elimination step).
std::string ablate_csv(const AblateResult& r);

}  // namespace racsim::design
