#pragma once
// Expectations of a scenario's `expect:` section checked against a run.

#include <string>
#include <vector>

#include "racsim/sim/scenario.h"
#include "racsim/sim/simulation.h"

namespace racsim::sim {

/// One message per failed expectation, naming the metric ("expect.max_abs_e.below: ...").
std::vector<std::string> check_expectations(const ExpectConfig& expect, const RunResult& result);

}  // namespace racsim::sim
