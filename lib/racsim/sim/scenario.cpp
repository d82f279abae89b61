#include "racsim/sim/scenario.h"

#include <algorithm>

namespace racsim::sim {

void resolve(Scenario& s) {
  // x̄(0)
  if (auto& ff = s.controller.feedforward) {
    auto W = model::make_regressor(ff->regressor);
    const model::RigidArm arm(s.plant, s.disturbance);
    const model::ParamVec xt = W->true_parameters(arm.x());
    auto& x0 = ff->x0;
    using K = control::InitialEstimate::Kind;
    std::vector<double> v(static_cast<std::size_t>(W->size()), 0.0);
    for (int i = 0; i < W->size(); ++i) {
      if (x0.kind == K::true_values) v[i] = xt(i);
      else if (x0.kind == K::fraction_of_true) v[i] = x0.values.at(i) * xt(i);
      else if (x0.kind == K::values) v[i] = x0.values.at(i);
    }
    x0.kind = K::values;
    x0.values = v;
  }
  // The mass-spring-damper has one degree of freedom: drop the arm's defaults.
  const bool msd = s.plant.type == "msd";
  if (msd) {
    s.trajectory.resize(1);
    s.initial.qd.resize(1);
  }
  // q(0) = r(0) unless given.
  if (!s.initial.q) {
    auto joints = s.trajectory;
    joints.resize(kJoints);  // the 1-DOF trajectory as joint 1 of an arm trajectory
    const auto ref = model::Trajectory(joints).at(0.0);
    s.initial.q = msd ? std::vector<double>{ref.r(0)} : std::vector<double>{ref.r(0), ref.r(1)};
  }
  // Logging at the fastest task by default.
  if (!s.logging.period) {
    double fastest = s.duration;
    for (const auto& [name, t] : s.controller.tasks.items) fastest = std::min(fastest, t.period);
    s.logging.period = fastest;
  }
}

}  // namespace racsim::sim
