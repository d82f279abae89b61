#pragma once
// Statistics of a seed ensemble: one scenario run with N noise seeds.
//
//   P(diverged)   the fraction of the members (completed or diverged; a member that failed or
//                 timed out is not a result and is left out) that diverged, with its Wilson
//                 95 % score interval
//   quantiles     min, 5 %, 50 %, 95 %, max of each metric over the completed members (a
//                 diverged run's metrics stop at its divergence), and of the divergence time
//                 over all members (a completed member never diverged: +inf); NaN when no
//                 member enters
//
// Quantiles are Hyndman and Fan's type 7 (R's and numpy's default): for n sorted values
// x_0..x_{n-1}, q(p) = x_j + (h − j)(x_{j+1} − x_j) with h = (n − 1) p, j = floor(h).

#include <array>
#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

#include "racsim/sim/metrics.h"
#include "racsim/sim/scenario.h"

namespace racsim::sim {

/// The standard normal's 97.5 % quantile: a two-sided 95 % interval.
constexpr double kZ95 = 1.959963984540054;

struct Interval {
  double lo = 0, hi = 1;
};

/// Wilson's score interval for k successes in n trials (n > 0) at the normal quantile z:
/// (k + z²/2 ± z sqrt(k (n − k)/n + z²/4)) / (n + z²). n = 0 gives [0, 1].
Interval wilson_interval(std::size_t k, std::size_t n, double z = kZ95);

/// Quantile p ∈ [0, 1] of ascending `sorted` values (type 7, above); NaN when empty.
double quantile_sorted(const std::vector<double>& sorted, double p);

/// The quantiles every ensemble reports, and their names (the keys of expect.ensemble,
/// the groups of a sweep summary's /points).
constexpr std::array<double, 5> kQuantileLevels = {0.0, 0.05, 0.5, 0.95, 1.0};
constexpr std::array<const char*, 5> kQuantileNames = {"min", "q05", "q50", "q95", "max"};

/// One member as the statistics see it.
struct Member {
  enum Kind { completed, diverged, failed } kind = failed;
  Metrics metrics;
  double diverged_time = 0;  ///< s, when diverged
};

struct EnsembleStats {
  int joints = 0;
  std::size_t completed = 0, diverged = 0, failed = 0;
  double p_diverged = NAN;  ///< diverged / (completed + diverged); NaN with neither
  Interval p_interval;      ///< Wilson 95 %
  /// quantile[q]: every metric's kQuantileLevels[q] quantile, entry by entry (NaN: no completed member)
  std::array<Metrics, kQuantileLevels.size()> quantile;
  std::array<double, kQuantileLevels.size()> diverged_time{};  ///< s (+inf: completed members)
  std::size_t members() const { return completed + diverged; }
};

/// The statistics of members whose metrics have `shape` (the table's: the quantiles have it too,
/// NaN-filled when no member completed).
EnsembleStats ensemble_stats(const std::vector<Member>& members, MetricShape shape);

/// Checks expect.ensemble against the statistics: one message per failed statement.
/// P(diverged) bounds are stated on the whole Wilson interval (below: its upper end is below,
/// above: its lower end is above), so that a passing check is a 95 % statement about the
/// scenario, not about these N seeds; expect.ensemble.seeds asks for at least that many members.
std::vector<std::string> check_ensemble(const EnsembleExpect& x, const EnsembleStats& s);

}  // namespace racsim::sim
