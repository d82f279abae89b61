#pragma once
// The instant loop of SPEC 8, once for every plant. At each tick n
// (t = n h, h = integrator.step), in this order:
//   1. events due at n act on the plant;
//   2. if a task samples at n: one measurement and the due tasks run;
//   3. the plant input (held outputs, saturation), the errors on the true
//      state, the divergence checks, the metrics;
//   4. a log row every log_every ticks, at divergence and at the end;
//   5. integrate to n + 1 with the input held (a fresh first stage after 1-2).
//
// A Run supplies: channels(), events(n, t) -> bool (something changed),
// sample(n, t, result) -> bool (a task ran), input_and_errors(t),
// diverged(t, result) -> bool, add_metrics(t), refresh_logged(), step(t),
// invalidate(), substeps() -> long, and metrics() -> Metrics.

#include <algorithm>

#include "racsim/sim/simulation.h"

namespace racsim::sim {

/// Steps 1-3 of tick n at t = n h: true when the run diverged there (recorded in r).
template <class Run>
bool run_instant(Run& run, long n, double t, RunResult& r) {
  bool changed = run.events(n, t);           // 1.
  changed = run.sample(n, t, r) || changed;  // 2.
  if (changed) run.invalidate();
  run.input_and_errors(t);                   // 3.
  const bool diverged = run.diverged(t, r);
  run.add_metrics(t);
  return diverged;
}

/// Runs the resolved scenario s on `run` (its plant has `dof` degrees of freedom).
template <class Run>
RunResult run_instants(Run& run, LogSink* sink, const Scenario& s, int dof) {
  const double h = s.integrator.step;
  const long n_end = ticks(s.duration, h), log_every = std::max(1L, ticks(*s.logging.period, h));
  RunResult r;
  r.seed = s.noise.seed;
  r.dof = dof;
  if (sink) {
    sink->begin(run.channels());
    if (sink->channels_only()) return r;
  }
  double t = 0;
  for (long n = 0;; ++n) {
    t = static_cast<double>(n) * h;
    const bool diverged = run_instant(run, n, t, r);  // 1.-3.
    if (sink && (n % log_every == 0 || diverged || n == n_end)) {  // 4.
      run.refresh_logged();
      sink->row();
    }
    if (diverged || n == n_end) break;
    run.step(t);                            // 5.
    ++r.steps;
  }
  r.end_time = t;
  r.substeps = run.substeps();
  r.metrics = run.metrics();
  if (sink) sink->end(r);
  return r;
}

}  // namespace racsim::sim
