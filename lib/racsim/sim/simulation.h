#pragma once
// One run: the plant integrated between instants, the controller sampled at
// them, in the order of SPEC 8 that sim/instant_loop.h states once for every
// plant: events, sample (true state + one noise draw per signal, then
// quantization) and the due tasks (scheduler.h), u = sat(Σ held outputs),
// metrics and divergence on the true state, a log row, integrate with u held.
// Divergence (non-finite state, |e_i| > e_max, ‖x̄‖ > xbar_norm_max) ends the
// run early with status diverged: a result, not an error.

#include <cstdint>
#include <string>

#include "racsim/core/channel.h"
#include "racsim/sim/metrics.h"
#include "racsim/sim/scenario.h"

namespace racsim::sim {

enum class Status { completed, diverged };
inline const char* status_name(Status s) { return s == Status::completed ? "completed" : "diverged"; }

struct RunResult {
  Status status = Status::completed;
  double end_time = 0;         ///< s, last instant simulated
  double diverged_time = 0;    ///< s, when status is diverged
  std::string reason;          ///< why it diverged
  Metrics metrics;
  long steps = 0;              ///< integrator steps taken
  long substeps = 0;           ///< accepted integrator sub-steps (rk45_adaptive; equal to steps otherwise)
  long samples = 0;            ///< instants at which some task sampled
  std::uint64_t seed = 0;
  int dof = 0;                 ///< joints: entries of the per-joint metrics (1 for the mass-spring-damper)
};

/// Receives the logged channels: begin() once, row() at each log instant
/// (copy the channels' current values), end() once with the result.
class LogSink {
 public:
  virtual ~LogSink() = default;
  virtual void begin(const ChannelList& channels) = 0;
  /// True for a sink that only wants the channel list: the run returns right
  /// after begin(), before its first instant, and end() is not called.
  virtual bool channels_only() const { return false; }
  virtual void row() = 0;
  virtual void end(const RunResult& result) = 0;
};

/// Runs a resolved scenario (see resolve()) on its plant type's loop (sim/plants.h).
/// `sink` may be null (metrics only).
RunResult simulate(const Scenario& scenario, LogSink* sink);

}  // namespace racsim::sim
