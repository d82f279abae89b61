#pragma once
// racsim tune: minimizes a performance index (design/objective.h) over chosen
// scenario keys within bounds, by CMA-ES (design/cmaes.h) on the unit cube of
// the (log-)scaled keys.
//
// A point is evaluated by K member runs, member k with noise seed
// derived_seed(base_seed, k) (sweep/grid.h: the seeds of runs 0..K−1 of a
// sweep, so any member can be re-run alone with racsim run --seed); every
// point uses the same K seeds. A generation's λ points × K members run at once
// on the sweep's worker pool (sweep/pool.h).
//
// Journal: every finished member run is appended to <out>.journal.csv as a
// sweep's journal row (index = point·K + member, values = the keys' values).
// A resumed tune replays the journaled runs instead of running them: CMA-ES
// gets the same rankings, so it takes the same path and ends at the same
// result; a journaled row whose values differ from the replayed point's
// belongs to another tune and is refused.

#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include "racsim/design/objective.h"
#include "racsim/sweep/sweep.h"

namespace racsim::design {

/// A tuned key: PATH=lin(lo,hi) or PATH=log(lo,hi).
struct Param {
  std::string path;
  double lo = 0, hi = 1;
  bool log = false;
  /// The value at u in [0, 1] (lo at 0, hi at 1, geometric when log), 12 significant digits.
  double value(double u) const;
  /// Where value v lies in [0, 1] (clipped).
  double unit(double v) const;
  std::string text() const;  ///< "PATH=log(1,100)"
};

/// Parses "PATH=lin(a,b)" or "PATH=log(a,b)" (throws InputError naming the argument).
Param parse_param(const std::string& arg);

struct TuneSpec {
  sweep::SweepSpec base;  ///< scenario text, source, --set overrides, base seed, limits (its grid is unused)
  std::vector<Param> params;
  Objective objective;
  Constraints constraints;
  Aggregate aggregate = Aggregate::worst;
  int seeds = 1;             ///< K member runs per point
  int max_evals = 200;       ///< points evaluated at most (runs = points · K)
  int popsize = 0;           ///< λ; 0: 4 + ⌊3 ln d⌋
  double sigma0 = 0.3;       ///< initial step, in units of the cube
  double xtol = 1e-3;        ///< stop when every standard deviation of the search is below this (cube units)
  std::uint64_t opt_seed = 1;  ///< CMA-ES's sampling seed
  /// The first mean: the scenario's values of the keys (in the cube), else the cube's centre.
  std::vector<double> start;
};

/// One evaluated point.
struct Evaluation {
  std::size_t point = 0;
  int generation = 0;
  std::vector<double> unit;          ///< in [0, 1]^d
  std::vector<double> values;        ///< the keys' values
  std::vector<sweep::RunOutcome> members;
  Score score;
};

struct TuneResult {
  std::string id, version, scenario_yaml, stop_reason;
  int joints = 0;
  bool contact = false;          ///< the plant has an environment: its runs' contact metrics are journaled too
  std::vector<Evaluation> evals;
  std::size_t best = 0;          ///< index into evals
  std::size_t runs_run = 0;      ///< member runs this process ran
  std::size_t runs_replayed = 0; ///< from the journal
  int generations = 0;
};

struct TuneProgress {
  int generation = 0;
  std::size_t evals_done = 0, max_evals = 0;
  sweep::Progress batch;  ///< the generation's runs
  double best = NAN;      ///< best feasible index so far (NaN: none)
  double elapsed = 0;     ///< s since the start
};

struct TuneOptions {
  std::string out;  ///< the journal is journal_path(out)
  bool resume = false;
  sweep::PoolOptions pool;  ///< its on_progress and on_done are replaced
  std::function<void(const TuneProgress&)> on_progress;
  std::function<void(const std::string&)> on_warning;
};

/// The tune's identity: the scenario text, --set overrides, base seed and every option.
std::string tune_id(const TuneSpec& spec);
/// The --set assignments of point `values` (the base's --set overrides not included).
std::vector<std::string> assignments(const TuneSpec& spec, const std::vector<double>& values);
/// The scenario of member k of a point (loaded and resolved; throws InputError).
sim::Scenario member_scenario(const TuneSpec& spec, const std::vector<double>& values, int k);
/// Loads the scenario at the centre and at the corners of every key's range, so a misspelt key
/// or an out-of-range bound is an InputError before the first run.
void validate(const TuneSpec& spec);

/// The scenario's values of the keys, in the unit cube (clipped; 0.5 for a key it has no number at).
std::vector<double> scenario_start(const TuneSpec& spec);

/// Runs the search; throws InputError (bad input, a journal of another tune).
TuneResult tune(const TuneSpec& spec, const TuneOptions& opt);

/// The tune's file (layout in docs/design.md), written through an AtomicFile.
void write_tune_h5(const std::string& path, const TuneSpec& spec, const TuneResult& r);
/// The scenario with the best point's values written in, resolved, as YAML (loads with racsim check).
std::string tuned_scenario_yaml(const TuneSpec& spec, const TuneResult& r);

}  // namespace racsim::design
