#pragma once
// The digital controller: tasks, each a period, a delay and its share of the
// composite law (a list of blocks). Built from a resolved ControllerConfig.
// The scheduler (sim/scheduler.h) decides when each task runs and holds its
// outputs; the controller only computes.

#include <memory>
#include <string>
#include <vector>

#include "racsim/control/blocks.h"
#include "racsim/control/config.h"

namespace racsim::control {

struct Task {
  std::string name;
  double period = 0;       ///< s
  int delay_samples = 1;
  std::vector<std::unique_ptr<Block>> blocks;
};

class Controller {
 public:
  JVec lambda;             ///< Λ diagonal, 1/s
  bool prestart = false;
  std::vector<Task> tasks;  ///< only tasks that own at least one block

  /// ‖x̄‖ over every block with estimates.
  double estimate_norm() const;
  /// The first feedforward block, or nullptr.
  const FeedforwardBlock* feedforward() const;
  /// Every block's state (Block::visit_state), in task and block order.
  void visit_state(StateVisitor& v) {
    for (auto& t : tasks)
      for (auto& b : t.blocks) b->visit_state(v);
  }
};

/// Builds the controller of an arm of n joints, whose regressors come from `family`
/// (may be null without a feedforward). `cfg` must be resolved (x0 as values, the
/// regressor named).
std::unique_ptr<Controller> build_controller(const ControllerConfig& cfg, int n, const model::RegressorFamily* family);

}  // namespace racsim::control
