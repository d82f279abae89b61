#include "racsim/sim/scenario.h"

#include <algorithm>

#include "racsim/core/strings.h"
#include "racsim/model/flexible_arm.h"
#include "racsim/model/regressor.h"

namespace racsim::sim {

void resolve(Scenario& s) {
  // x̄(0)
  if (auto& ff = s.controller.feedforward) {
    auto W = model::make_regressor(ff->regressor);
    // The flexible arm's vector has the reflected actuator terms (6.3.5) for the regressor that has them.
    const model::ParamVec xt =
        s.plant.type == "flexible2" && s.controller.flexibility
            ? model::flexible_true_parameters(*W, model::FlexibleArm(s.plant, s.disturbance),
                                              s.controller.flexibility->Kcp.expand<Vec2>(kJoints))
            : W->true_parameters(model::RigidArm(s.plant, s.disturbance).x());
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
  // K_nt from a nominal stiffness (6.2.16): K_nt = (N⁻¹ K_nc + K_cp) K_nc⁻¹ N.
  if (auto& f = s.controller.flexibility; f && f->Knt.empty() && !f->Knc.empty()) {
    const Vec2 Knt = model::torque_gain(s.plant.N.expand<Vec2>(kJoints), f->Knc.expand<Vec2>(kJoints),
                                        f->Kcp.expand<Vec2>(kJoints));
    f->Knt = Diag(std::vector<double>{Knt(0), Knt(1)});
    f->Knc = Diag();  // the resolved scenario states K_nt, the value used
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
  if (s.integrator.method == "auto") s.integrator.method = s.plant.type == "flexible2" ? "rk45_adaptive" : "rk45";
  // Logging at the fastest task by default.
  if (!s.logging.period) {
    double fastest = s.duration;
    for (const auto& [name, t] : s.controller.tasks.items) fastest = std::min(fastest, t.period);
    s.logging.period = fastest;
  }
}

std::string stiffness_warning(const Scenario& s) {
  if (s.plant.type != "flexible2" || s.integrator.method == "rk45_adaptive") return {};
  // An explicit Runge-Kutta step is stable on a real pole -a while h a < ~3
  // (Dormand-Prince 3.3, RK4 2.8): above that the friction corner is not resolved.
  const double rate = model::FlexibleArm(s.plant, s.disturbance).stiffest_rate();
  if (s.integrator.step * rate <= 3.0) return {};
  return "the actuator friction's rate Fc kf/Ja = " + format_short(rate, 3) + " 1/s needs an explicit step below ~" +
         format_short(3.0 / rate, 2) + " s; integrator.step is " + format_number(s.integrator.step) + " s with " +
         s.integrator.method + ": use integrator.method rk45_adaptive (the default for this plant)";
}

}  // namespace racsim::sim
