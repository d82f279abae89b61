#include "racsim/sim/expect.h"

#include <cmath>

#include "racsim/core/strings.h"

namespace racsim::sim {

namespace {

void check_bound(const char* name, const std::optional<Bound>& b, const double* v, int n,
                 std::vector<std::string>& fails) {
  if (!b) return;
  auto one = [&](const std::optional<Diag>& lim, bool below) {
    if (!lim) return;
    for (int i = 0; i < n; ++i) {
      const double l = lim->values.size() == 1 ? lim->values[0] : lim->values.at(i);
      const bool ok = below ? v[i] < l : v[i] > l;
      if (ok) continue;
      std::string who = n > 1 ? " joint " + std::to_string(i + 1) : "";
      fails.push_back(std::string("expect.") + name + (below ? ".below" : ".above") + ":" + who + " measured " +
                      format_number(v[i]) + ", expected " + (below ? "below " : "above ") + format_number(l));
    }
  };
  one(b->below, true);
  one(b->above, false);
}

}  // namespace

std::vector<std::string> check_expectations(const ExpectConfig& x, const RunResult& r) {
  std::vector<std::string> fails;
  if (x.status && *x.status != status_name(r.status)) {
    std::string got = status_name(r.status);
    if (r.status == Status::diverged) got += " at t = " + format_short(r.diverged_time, 6) + " s (" + r.reason + ")";
    fails.push_back("expect.status: expected " + *x.status + ", the run " + got);
  }
  const auto& m = r.metrics;
  check_bound("max_abs_e", x.max_abs_e, m.max_abs_e.data(), r.dof, fails);
  check_bound("rms_e", x.rms_e, m.rms_e.data(), r.dof, fails);
  check_bound("max_abs_u", x.max_abs_u, m.max_abs_u.data(), r.dof, fails);
  check_bound("peak_xbar_norm", x.peak_xbar_norm, &m.peak_xbar_norm, 1, fails);
  check_bound("max_integrator_error", x.max_integrator_error, &m.max_integrator_error, 1, fails);
  check_bound("drift", x.drift, &m.drift, 1, fails);
  check_bound("saturated", x.saturated, &m.saturated, 1, fails);
  check_bound("rms_u", x.rms_u, m.rms_u.data(), r.dof, fails);
  check_bound("int_e2", x.int_e2, m.int_e2.data(), r.dof, fails);
  check_bound("int_u2", x.int_u2, m.int_u2.data(), r.dof, fails);
  // A completed run never diverged: its divergence time is +inf.
  const double td = r.status == Status::diverged ? r.diverged_time : HUGE_VAL;
  check_bound("diverged_time", x.diverged_time, &td, 1, fails);
  if (m.contact) {  // the contact's (plant_checks refuses them without an environment)
    check_bound("force_error_max", x.force_error_max, &m.force_error_max, 1, fails);
    check_bound("force_error_rms", x.force_error_rms, &m.force_error_rms, 1, fails);
    check_bound("free_error_max", x.free_error_max, &m.free_error_max, 1, fails);
    check_bound("free_error_rms", x.free_error_rms, &m.free_error_rms, 1, fails);
    check_bound("impact_peak", x.impact_peak, &m.impact_peak, 1, fails);
    check_bound("contact_losses", x.contact_losses, &m.contact_losses, 1, fails);
  }
  return fails;
}

}  // namespace racsim::sim
