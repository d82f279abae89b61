#pragma once
// The flexible-joint arm's design report (racsim check, issue 5): the
// quantities of (6.2.16)-(6.2.24), the flexibility loop of each joint with the
// link held (control/flex_loop.h), and the whole loop linearized at rest at
// q(0) and frozen at configurations along the reference (control/coupled_loop.h),
// all from a resolved scenario.
#include <string>
#include <vector>

#include "racsim/control/coupled_loop.h"
#include "racsim/control/flex_loop.h"
#include "racsim/model/flexible_arm.h"
#include "racsim/sim/scenario.h"

namespace racsim::sim {

struct FlexReport {
  model::FlexDesign design;
  Vec2 Knt;
  double flex_period = 0;  ///< s
  int flex_delay = 0;
  control::FlexLoopReport held[2];    ///< per joint, link held
  /// The whole loop (both joints, link side and compensator) frozen at configurations along the
  /// reference, r(t_k) for t_k evenly over the first 20 s (at most) with the events due by then:
  control::CoupledLoopReport coupled_start;  ///< at q(0)
  control::CoupledLoopReport coupled_worst;  ///< the largest spectral radius of the samples
  double coupled_worst_time = 0;             ///< s, its t_k
  int coupled_samples = 0;
  std::vector<std::string> coupled_notes;  ///< what the linear model leaves out
};

/// For plant type flexible2 with controller.flexibility.
FlexReport flex_report(const Scenario& s);

/// The linear model of the whole loop at rest at q (control/coupled_loop.h) for a resolved
/// scenario's controller, on the plant `arm` (the scenario's, or one with events applied).
control::CoupledLoopModel coupled_model(const Scenario& s, const model::FlexibleArm& arm, const Vec2& q,
                                        std::vector<std::string>* notes = nullptr);

}  // namespace racsim::sim
