#pragma once
// Critical-value search: the value of one scenario key where a run turns
// from bounded to unbounded, by bisection, for every point of an outer grid.
//
// A run is bounded when it completes (and, with drift_max, when its drift
// metric stays below it; with saturated_max, when its input is clipped at most
// that fraction of the time: a loop ringing at the limits is not stable);
// diverged, failed or timed-out runs are unbounded.
// Each point first runs lo and hi: a transition must lie between (bounded at
// lo, unbounded at hi, or the reverse). Then it halves the bracket — in log
// when `log` — until hi − lo <= rtol · |hi|. All points advance together, each
// step's runs in parallel. A point keeps one noise seed across its steps.
//
// Over seeds (sweep.seeds = N and `probability` p): every value runs the same N members
// (member k's seed derived_seed(base, k), as `racsim run --seeds N`), and the searched
// transition is where P(unbounded) crosses p. Three bisections run side by side on each
// point, each on its own statistic of the N members: the estimate k/N (the critical value),
// and the upper and the lower end of its Wilson 95 % interval. Where the upper end crosses p,
// P < p stops being established; where the lower end crosses, P > p starts to be: between
// the two (critical_lo, critical_hi) the N seeds cannot tell P from p.

#include <cmath>
#include <optional>
#include <string>
#include <vector>

#include "racsim/sweep/sweep.h"

namespace racsim::sweep {

struct BoundSpec {
  SweepSpec sweep;                  ///< scenario, fixed sets, and the outer grid (may be empty: one point)
  std::vector<std::string> params;  ///< the keys searched, all set to the same value (e.g. noise.q and noise.qd)
  double lo = 0, hi = 1;
  bool log = false;
  double rtol = 0.01;
  int max_bisections = 200;         ///< rounds of bisection at most (a bracket also stops when its middle is an end)
  std::optional<double> drift_max;      ///< drift above this is unbounded too
  std::optional<double> saturated_max;  ///< a clipped fraction above this is unbounded too
  std::optional<double> probability;    ///< with sweep.seeds: the P(unbounded) whose crossing is searched
  /// The onset of instability, not only the runaway: a run whose max |u_i| exceeds u_max, or
  /// u_ratio times the max |u_i| of the point's run at lo (the stable end), is unbounded too.
  std::optional<double> u_max, u_ratio;
  /// The same on the input's high-frequency power (the metric hf_u, (N*m)^2/s, its largest
  /// joint): above hf_max, or above hf_ratio times that of the point's run at lo.
  std::optional<double> hf_max, hf_ratio;
  /// A run whose tool loses contact more than this many times (the metric contact_losses) is
  /// unbounded too: a force loop's instability shows first as bouncing (a plant with an environment).
  std::optional<double> losses_max;
};

/// A point's onset thresholds (u_max, u_ratio; hf_max, hf_ratio resolved against its run at lo).
struct OnsetBounds {
  double u = HUGE_VAL;   ///< max over joints of max |u_i| above it: unbounded
  double hf = HUGE_VAL;  ///< max over joints of hf_u above it: unbounded
};

struct BoundRow {
  std::size_t index = 0;             ///< outer grid point
  std::vector<std::string> values;   ///< outer grid values
  double critical = NAN;             ///< the transition (middle of the final bracket), NaN if none
  double bounded = NAN;              ///< the value of the bracket that stayed bounded
  double unbounded = NAN;            ///< the value of the bracket that did not
  bool rising = true;                ///< bounded below the transition (else above)
  double critical_lo = NAN;          ///< over seeds: the 95 % interval of the crossing (NaN: that end not in [lo, hi])
  double critical_hi = NAN;
  int runs = 0;
  int failed = 0;                    ///< runs that failed or timed out (counted unbounded: the value is suspect)
  std::string note;                  ///< "bounded over [lo, hi]", "unbounded over [lo, hi]", or the last unbounded run's reason
};

/// Why a run counts as unbounded under the spec's criteria; empty when it is bounded.
std::string unbounded_reason(const RunOutcome& o, const BoundSpec& spec);
/// The same with a point's onset thresholds.
std::string unbounded_reason(const RunOutcome& o, const BoundSpec& spec, const OnsetBounds& onset);
/// The same criteria given one by one (racsim tune's constraints).
std::string unbounded_reason(const RunOutcome& o, std::optional<double> drift_max, std::optional<double> saturated_max);

std::vector<BoundRow> find_bounds(const BoundSpec& spec, const PoolOptions& pool);

}  // namespace racsim::sweep
