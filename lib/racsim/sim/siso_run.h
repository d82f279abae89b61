#pragma once
// The chapter 2 loop: the mass-spring-damper under a single-input scheme (str,
// mrac) on one task (siso_run.cpp).

#include <memory>

#include "racsim/sim/loop.h"
#include "racsim/sim/simulation.h"

namespace racsim::sim {

/// Runs a resolved scenario of plant type msd with a chapter 2 scheme.
RunResult simulate_siso(const Scenario& scenario, LogSink* sink);
/// The same as a loop (sim/loop.h).
std::unique_ptr<Loop> siso_loop(const Scenario& scenario);

}  // namespace racsim::sim
