#pragma once
// Predicted critical values (racsim bound --predict, docs/analysis.md): the same
// search as bound.h, each value judged by the stability analysis of the loop
// (analysis/analyze.h) instead of a nonlinear run's runaway.
//
//   lyapunov  unstable when the largest non-neutral Lyapunov exponent over the run is
//             >= 0 (or the nominal run diverged): the loop's stability along the run;
//   frozen    unstable when the frozen-time spectral radius of some hyperperiod's map,
//             after the start-up, reaches 1: the first local loss of stability (the onset
//             of bursts).
//
// Each point bisects [lo, hi] to rtol, the points in parallel on the pool's threads.

#include <string>
#include <vector>

#include "racsim/analysis/analyze.h"
#include "racsim/sweep/bound.h"

namespace racsim::sweep {

enum class PredictCriterion { lyapunov, frozen };
PredictCriterion predict_criterion(const std::string& name);  ///< throws std::invalid_argument
const char* predict_criterion_name(PredictCriterion c);

struct PredictRow {
  double critical = NAN;   ///< the predicted transition (middle of the final bracket), NaN if none
  double stable = NAN;     ///< the bracket's end judged stable
  double unstable = NAN;   ///< and unstable
  double margin_lo = NAN;  ///< the criterion's value at lo and at hi (−λ* in 1/s, or 1 − ρ max)
  double margin_hi = NAN;
  int analyses = 0;
  long plant_steps = 0;    ///< integrator steps of every analysis of the point
  std::string note;
};

/// The criterion's margin of one analysis: −λ* (1/s) or 1 − ρ_max; negative is unstable.
double predicted_margin(const analysis::Analysis& a, PredictCriterion c);

/// One row per grid point of spec.sweep (the same order as find_bounds).
std::vector<PredictRow> predict_bounds(const BoundSpec& spec, PredictCriterion c, const analysis::AnalyzeOptions& opt,
                                       int jobs);

}  // namespace racsim::sweep
