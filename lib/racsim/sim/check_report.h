#pragma once
// What `racsim check` prints for a resolved scenario: the plant (its type's
// report, sim/plants.h), the controller as built (tasks, blocks, regressor,
// true and initial estimates), integrator, logging, events, noise, saturation
// and limits. The CLI prints the lines.

#include <string>
#include <vector>

#include "racsim/sim/flex_report.h"
#include "racsim/sim/scenario.h"

namespace racsim::sim {

/// The report of a resolved scenario read from `source`.
std::vector<std::string> check_report(const Scenario& s, const std::string& source);

/// The flexible-joint design report as lines (any n): the arm's N, Kc, Ja, Ba, then r.
std::vector<std::string> flex_report_lines(const Scenario& s, const FlexReport& r, const JVec& N, const JVec& Kc,
                                           const JVec& Ja, const JVec& Ba);

/// The chapter 2 report (plant, ZOH model, scheme, integrator) of the mass-spring-damper.
std::vector<std::string> siso_report_lines(const Scenario& s);

}  // namespace racsim::sim
