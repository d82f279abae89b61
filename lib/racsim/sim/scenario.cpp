#include "racsim/sim/scenario.h"

#include <algorithm>

#include "racsim/core/strings.h"
#include "racsim/model/flexible_arm.h"
#include "racsim/model/regressor.h"
#include "racsim/sim/plants.h"
#include "racsim/sim/task_reference.h"

namespace racsim::sim {

int joints(const Scenario& s) { return plant_kind(s.plant.type).joints(s); }

namespace {
// A per-joint value written as one value per joint.
void per_joint(Diag& d, int n) {
  if (d.values.size() == 1) d.values.assign(static_cast<std::size_t>(n), d.values[0]);
}
}  // namespace

void resolve(Scenario& s) {
  const PlantKind& kind = plant_kind(s.plant.type);
  const int n = kind.joints(s);
  // The regressor and x̄(0).
  if (auto& ff = s.controller.feedforward) {
    const auto family = kind.regressors(s);
    if (ff->regressor == "auto") ff->regressor = family->default_for(s.controller.scheme);
    const auto W = family->make(ff->regressor);
    const model::ParamVec xt = W->true_parameters(kind.parameters(s));
    auto& x0 = ff->x0;
    using K = control::InitialEstimate::Kind;
    std::vector<double> v(static_cast<std::size_t>(W->size()), 0.0);
    for (std::size_t i = 0; i < v.size(); ++i) {
      const double fraction = x0.values.empty() ? 0.0 : x0.values[x0.values.size() == 1 ? 0 : i % x0.values.size()];
      if (x0.kind == K::true_values) v[i] = xt(static_cast<int>(i));
      else if (x0.kind == K::fraction_of_true) v[i] = fraction * xt(static_cast<int>(i));
      else if (x0.kind == K::values) v[i] = x0.values.at(i);
    }
    x0.kind = K::values;
    x0.values = v;
    x0.cyclic = false;
    // P normalized by the regressor's column scale along the reference.
    auto& ad = s.controller.adaptation;
    if (ad && ad->normalize.value_or(false)) {
      const int m = W->size();
      const model::Trajectory traj(s.trajectory.empty() ? std::vector<model::JointTrajectoryConfig>(static_cast<std::size_t>(n))
                                                        : s.trajectory);
      // A task trajectory: its joint reference, through the IK.
      const auto task = s.task_trajectory ? make_task_reference(s, task_start(s)) : nullptr;
      std::vector<double> scale(static_cast<std::size_t>(m), 0.0);
      const int samples = 400;
      model::RegressorMat Wk;
      for (int k = 0; k < samples; ++k) {
        model::Reference ref;
        if (task) {
          ref = {JVec(n), JVec(n), JVec(n)};
          task->at(s.duration * k / samples, ref.r, ref.rd, ref.rdd);
        } else {
          ref = traj.at(s.duration * k / samples);
        }
        W->evaluate(ref.r, ref.rd, ref.rd, ref.rdd, Wk);
        for (int i = 0; i < m; ++i) scale[static_cast<std::size_t>(i)] += Wk.col(i).squaredNorm() / samples;
      }
      const auto P = ad->P.expand<model::ParamVec>(m);
      const double top = *std::max_element(scale.begin(), scale.end());
      std::vector<double> Pn(static_cast<std::size_t>(m));
      for (int i = 0; i < m; ++i) {
        // A column the reference does not excite (round-off against the largest): not adapted.
        const double si = scale[static_cast<std::size_t>(i)];
        Pn[static_cast<std::size_t>(i)] = si > 1e-12 * top ? P(i) / si : 0.0;
      }
      ad->P = Diag(Pn);
      ad->normalize.reset();  // the resolved scenario states the gains used
    }
  }
  // K_nt from a nominal stiffness (6.2.16): K_nt = (N⁻¹ K_nc + K_cp) K_nc⁻¹ N.
  if (auto& f = s.controller.flexibility; f && f->Knt.empty() && !f->Knc.empty()) {
    const JVec Knt = model::torque_gain(s.plant.N.expand<JVec>(n), f->Knc.expand<JVec>(n), f->Kcp.expand<JVec>(n));
    f->Knt = Diag(std::vector<double>(Knt.data(), Knt.data() + n));
    f->Knc = Diag();  // the resolved scenario states K_nt, the value used
  }
  // One entry per joint where the output states one: the reference (zero if not given),
  // the initial velocities (at rest), the disturbance.
  const bool zero_reference = std::all_of(s.trajectory.begin(), s.trajectory.end(), [](const auto& j) {
    return j.cos.empty() && !j.quintic && j.steps.empty();
  });
  if (zero_reference) s.trajectory.resize(static_cast<std::size_t>(n));
  if (s.initial.qd.empty()) s.initial.qd.assign(static_cast<std::size_t>(n), 0.0);
  per_joint(s.disturbance.constant, n);
  if (s.disturbance.sine) per_joint(s.disturbance.sine->amplitude, n);
  // q(0) = r(0) unless given (a task trajectory's: the IK's at t = 0 from ik.q_seed).
  if (!s.initial.q && s.task_trajectory) {
    JVec r(n), rd(n), rdd(n);
    make_task_reference(s, task_start(s))->at(0.0, r, rd, rdd);
    s.initial.q = std::vector<double>(r.data(), r.data() + n);
  }
  if (!s.initial.q) {
    const auto ref = model::Trajectory(s.trajectory).at(0.0);
    s.initial.q = std::vector<double>(ref.r.data(), ref.r.data() + n);
  }
  if (s.integrator.method == "auto") s.integrator.method = kind.default_method;
  // Logging at the fastest task by default.
  if (!s.logging.period) {
    double fastest = s.duration;
    for (const auto& [name, t] : s.controller.tasks.items) fastest = std::min(fastest, t.period);
    s.logging.period = fastest;
  }
}

std::string stiffness_warning(const Scenario& s) {
  const PlantKind& kind = plant_kind(s.plant.type);
  return kind.stiffness_warning ? kind.stiffness_warning(s) : std::string();
}

}  // namespace racsim::sim
