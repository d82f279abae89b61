#pragma once
// Pieces every run shares (arm, flexible arm, mass-spring-damper): the
// divergence test of SPEC 6/8 and the log channels of a blocks controller
// (the sensors: sensors.h).

#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

#include "racsim/control/controller.h"
#include "racsim/core/strings.h"
#include "racsim/sim/scheduler.h"
#include "racsim/sim/simulation.h"

namespace racsim::sim {

/// The first divergence criterion met, in this order: non-finite state,
/// non-finite estimate, ‖estimates‖ above the limit, some |e_i| above e_max;
/// "" if none. `est` names the estimates ("x_bar"), `unit` follows the error
/// limit (" rad"); one error is written |e|, several |e1|, |e2|, ...
inline std::string divergence_reason(bool state_finite, double est_norm, const double* e, int n,
                                     const LimitsConfig& lim, const char* est, const char* unit) {
  if (!state_finite) return "non-finite plant state";
  if (!std::isfinite(est_norm)) return "non-finite parameter estimate";
  if (est_norm > lim.xbar_norm_max) return std::string("|") + est + "| > " + format_short(lim.xbar_norm_max);
  for (int i = 0; i < n; ++i)
    if (std::abs(e[i]) > lim.e_max)
      return "|e" + (n > 1 ? std::to_string(i + 1) : std::string()) + "| > " + format_short(lim.e_max) + unit;
  return "";
}

/// The quick test of every step: no divergence criterion is met (divergence_reason() would be "").
template <class State, class E>
bool within_limits(const State& x, double est_norm, const E& e, const LimitsConfig& lim) {
  if (!x.allFinite() || !std::isfinite(est_norm) || est_norm > lim.xbar_norm_max) return false;
  for (int i = 0; i < e.size(); ++i)
    if (std::abs(e(i)) > lim.e_max) return false;
  return true;
}

/// u clipped to [−umax, umax] (a NaN stays NaN, as Eigen's cwiseMax/cwiseMin keep it).
inline double saturate(double u, double umax) { return std::min(std::max(u, -umax), umax); }

/// Records a divergence in r; true when there is one.
inline bool mark_diverged(const std::string& why, double t, RunResult& r) {
  if (why.empty()) return false;
  r.status = Status::diverged;
  r.diverged_time = t;
  r.reason = why;
  return true;
}

/// The channels of a blocks controller: each block's held output ("input/<block>",
/// `held_what` describing it), each block's internal state, and the regressor's
/// true vector (described by `true_what`) when there is a feedforward.
inline void controller_channels(ChannelList& c, const Scheduler& sch, const control::Controller& ctl,
                                const std::vector<JVec>& parts, const control::FeedforwardBlock* ff,
                                const model::ParamVec& x_true, const std::string& held_what,
                                const std::string& true_what) {
  const int n = static_cast<int>(ctl.lambda.size());
  for (int b = 0; b < sch.block_count(); ++b) {
    const auto& blk = sch.block(b);
    if (!blk.has_output()) continue;
    c.push_back({"input/" + blk.name(), "N*m", held_what + " of the " + blk.name() + " block", n,
                 parts[static_cast<std::size_t>(b)].data(), {}});
  }
  for (const auto& t : ctl.tasks)
    for (const auto& b : t.blocks) b->channels(c);
  if (ff)
    c.push_back({"controller/feedforward/x_true", "parameter units (see columns)", true_what, ff->regressor().size(),
                 x_true.data(), ff->regressor().parameter_names()});
}

}  // namespace racsim::sim
