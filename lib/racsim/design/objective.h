#pragma once
// What a design search minimizes and what it must respect: a performance
// index from a run's metrics (sim/metrics.h), constraints on the run, and how
// K runs of one point under K noise seeds combine.
//
// The index is a weighted sum of terms, written as on the command line:
//   "rms_e", "quadratic", "max_abs_e + 0.1*rms_e", "2*rms_e + 1e-4*rms_u"
// Terms (per-joint metrics reduced over the joints):
//   max_abs_e   max_i max |e_i|                        rad
//   rms_e       sqrt(mean_i rms_e_i²)                  rad
//   max_abs_u   max_i max |u_i|                        N·m
//   rms_u       sqrt(mean_i rms_u_i²)                  N·m
//   quadratic   Σ_i Q_i ∫ e_i² dt + R_i ∫ u_i² dt      the thesis's ∫ (eᵀQe + uᵀRu) dt, Q and R
//                                                      diagonal (one value for all joints or one
//                                                      per joint)
// and a contact's (a plant with an environment: sim/metrics.h), each as its metric:
//   force_error_max, force_error_rms   N   (+inf for a run never in contact with a force direction)
//   free_error_max, free_error_rms     m
//   impact_peak                        N
//   contact_losses                     1
//
// Constraints: every member run completes; its input is clipped at most
// saturated_max of the time; its drift metric is at most drift_max (the
// criteria of racsim bound, sweep/bound.h).
//
// Over K members (seeds): worst = the largest index, and every member meets
// the constraints; mean = the mean index, the mean clipped fraction and the
// mean drift meet the constraints, and every member completes (a diverged run
// has no index to average).
//
// Infeasible points rank after every feasible one, among themselves by their
// violation v (larger is worse): a member that failed or timed out v = 2, one
// that diverged at t v = 1 + 1/(1 + t) (an earlier divergence is worse), one
// that completed v = x/(1 + x) summed over its violated constraints, x the
// excess relative to the limit (so 0 < v < 1 for a run that completes). Worst
// takes the largest member v, mean the mean v. The search only ranks points,
// so no penalty constant has to be chosen.

#include <cmath>
#include <optional>
#include <string>
#include <vector>

#include "racsim/sim/metrics.h"
#include "racsim/sweep/pool.h"

namespace racsim::design {

struct Objective {
  struct Term {
    double weight = 1;
    std::string name;
  };
  std::vector<Term> terms;
  std::vector<double> Q{1.0};  ///< per joint (one value: all joints)
  std::vector<double> R{0.0};  ///< per joint (one value: all joints)

  /// The index of one run's metrics (throws InputError when Q or R has the wrong width).
  double value(const sim::Metrics& m) const;
  /// A canonical text ("1*rms_e + 0.1*max_abs_e; Q = ...; R = ..."), stored in the output.
  std::string text() const;
};

/// The term names.
const std::vector<std::string>& objective_terms();
/// Parses "w*name + name + ..." (throws InputError naming the flag, with did-you-mean).
Objective parse_objective(const std::string& text);
/// Parses "1" or "1,0.5" (the --Q and --R values; throws InputError naming the flag).
std::vector<double> parse_weights(const std::string& flag, const std::string& text);

enum class Aggregate { worst, mean };
Aggregate parse_aggregate(const std::string& s);
const char* aggregate_name(Aggregate a);

struct Constraints {
  std::optional<double> saturated_max;  ///< fraction of instants, in [0, 1]
  std::optional<double> drift_max;      ///< |x_bar| per s
  std::string text() const;
};

/// A point's standing over its member runs.
struct Score {
  bool feasible = false;
  double objective = NAN;  ///< aggregated index; NaN when a member did not complete
  double violation = 0;    ///< 0 when feasible
  std::string reason;      ///< why it is infeasible (the first member's reason, or the mean's)
};

Score score(const std::vector<sweep::RunOutcome>& members, const Objective& obj, const Constraints& c, Aggregate a);

/// True when a ranks before b (feasible first; then by objective, or by violation).
bool better(const Score& a, const Score& b);

}  // namespace racsim::design
