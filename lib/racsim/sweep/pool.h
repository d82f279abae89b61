#pragma once
// Runs a batch of independent jobs in `jobs` worker processes, forked once
// and fed job indices through pipes (a fork per job cost 2-4 ms of kernel
// time: docs/performance.md). A worker that crashes during a job (signal,
// abort) records that job as failed; a job that exceeds the timeout is
// killed with its worker and recorded as timed out; a fresh worker takes
// over and the others go on. The parent stays single-threaded (fork is safe).

#include <cmath>
#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include "racsim/sim/metrics.h"
#include "racsim/sweep/run_list.h"

namespace racsim::sweep {

enum class RunStatus { completed, diverged, failed, timed_out };
const char* run_status_name(RunStatus s);
/// Parses a name back (throws std::invalid_argument).
RunStatus run_status_from_name(const std::string& s);

/// What one run gives back.
struct RunOutcome {
  RunStatus status = RunStatus::failed;
  double diverged_time = 0;  ///< s, when diverged
  std::string reason;        ///< divergence reason, or why it failed
  sim::Metrics metrics;
  std::uint64_t seed = 0;
  double wall_time = 0;      ///< s
  /// With a sweep's margin (SweepSpec::margin): the run's stability analysis (analysis/analyze.h,
  /// its defaults): λ* (1/s; the margin is −λ*), the window's resolution (1/s) and the largest
  /// frozen-time ρ. NaN otherwise.
  double lambda_star = NAN, resolution = NAN, rho_max = NAN;
};

/// The work of one job, executed in the child: returns the outcome or throws.
using JobFn = std::function<RunOutcome(std::size_t index)>;

struct Progress {
  std::size_t total = 0, done = 0, running = 0, failed = 0;  ///< failed: or timed out
  std::size_t diverged = 0;                                  ///< of done
  double elapsed = 0;  ///< s
};

struct PoolOptions {
  int jobs = 1;
  double timeout = 0;  ///< s per job; 0 = none
  std::function<void(const Progress&)> on_progress;                   ///< after each change
  std::function<void(std::size_t, const RunOutcome&)> on_done;         ///< each result, as it arrives
  /// false: the outcomes go to on_done only, and run_pool returns none (a sweep keeps its rows
  /// itself: 600 bytes a run less, docs/scale.md).
  bool keep = true;
};

/// Runs fn(i) for every i in `indices`; the outcomes in the same order (none without opt.keep).
std::vector<RunOutcome> run_pool(const RunList& indices, const JobFn& fn, const PoolOptions& opt);

}  // namespace racsim::sweep
