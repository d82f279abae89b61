#include "racsim/sim/check_report.h"

#include "racsim/control/config.h"

#include "racsim/sim/run_size.h"

#include <cmath>
#include <sstream>

#include "racsim/control/controller.h"
#include "racsim/control/siso.h"
#include "racsim/core/strings.h"
#include "racsim/model/msd.h"
#include "racsim/sim/plants.h"

namespace racsim::sim {

namespace {

std::string vec(const JVec& v, int prec = 4) { return format_vector(v.data(), static_cast<int>(v.size()), prec); }
std::string vec(const std::vector<double>& v, int prec = 4) {
  return format_vector(v.data(), static_cast<int>(v.size()), prec);
}

}  // namespace

std::vector<std::string> flex_report_lines(const Scenario& s, const FlexReport& r, const JVec& N, const JVec& Kc,
                                           const JVec& Ja, const JVec& Ba) {
  std::vector<std::string> out;
  const auto& d = r.design;
  out.push_back("flexible    N = " + vec(N) + ", Kc = " + vec(Kc) + " N*m/rad, Ja = " + vec(Ja) + ", Ba = " + vec(Ba));
  out.push_back("  K_t = " + vec(d.Kt, 6) + ", P_u = K_nt K_t^-1 = " + vec(d.Pu, 6) + ", K_nt = " + vec(r.Knt, 6));
  out.push_back("  prefilter: uncompensated wn = " + vec(d.wn_uncompensated) + " rad/s; compensated wn = " + vec(d.wn) +
                " rad/s, zeta = " + vec(d.zeta));
  out.push_back("  compensator task " + s.controller.flexibility->task + ": " + format_number(r.flex_period * 1e3) +
                " ms, Nyquist " + format_short(M_PI / r.flex_period, 4) + " rad/s, delay " +
                std::to_string(r.flex_delay));
  for (std::size_t k = 0; k < r.held.size(); ++k) {
    const int i = static_cast<int>(k);
    const std::string joint = "joint " + std::to_string(i + 1);
    const auto& L = r.held[k];
    out.push_back("  " + joint + " flexibility loop (link held, ZOH and delay): crossover " +
                  format_short(L.crossover, 4) + " rad/s, phase margin " + format_short(L.phase_margin, 3) +
                  " deg, closed-loop spectral radius " + format_short(L.spectral_radius, 5) + " (dominant eigenvalue " +
                  format_short(L.dominant.real(), 5) + (L.dominant.imag() < 0 ? " - " : " + ") +
                  format_short(std::abs(L.dominant.imag()), 5) + "j, " + format_short(L.dominant_frequency, 4) +
                  " rad/s): " + (L.stable() ? "stable" : "UNSTABLE"));
    if (!L.stable())
      out.push_back("  warning: " + joint +
                    ": the flexibility loop is unstable in discrete time; the run diverges, or rings at the saturation limits");
    if (!(d.zeta(i) > 1 / std::sqrt(3.0)))
      out.push_back("  warning: " + joint + ": zeta = " + format_short(d.zeta(i), 3) +
                    " is not above 1/sqrt(3) (6.4 remark 5)");
    if (d.wn(i) > M_PI / r.flex_period)
      out.push_back("  warning: " + joint +
                    ": the compensated prefilter's wn is above the compensator's Nyquist frequency");
  }
  const auto& C0 = r.coupled_start;
  const auto& C = r.coupled_worst;
  out.push_back("  whole loop (link side + compensated actuators, linearized at rest, ZOH and delays): spectral radius " +
                format_short(C0.spectral_radius, 6) + " per " + format_number(C0.hyperperiod * 1e3) +
                " ms at q(0) (rate " + format_short(C0.rate(), 3) + " 1/s); worst along the reference " +
                format_short(C.spectral_radius, 6) + " (rate " + format_short(C.rate(), 3) + " 1/s) at t = " +
                format_short(r.coupled_worst_time, 4) + " s of " + std::to_string(r.coupled_samples) +
                " configurations: " + (C.stable() ? "stable" : "UNSTABLE"));
  if (!r.coupled_notes.empty()) out.push_back("    (" + join(r.coupled_notes, "; ") + ")");
  if (!C.stable())
    out.push_back(std::string("  warning: the link side and the compensated actuators together are unstable") +
                  (C0.stable() ? " at some configurations of the reference" : " at q(0)") + ": expect divergence");
  if (const std::string w = stiffness_warning(s); !w.empty()) out.push_back("  warning: " + w);
  return out;
}

std::vector<std::string> siso_report_lines(const Scenario& s) {
  std::vector<std::string> out;
  const auto& c = s.controller;
  if (!c.str && !c.mrac) {  // a blocks scheme on the mass-spring-damper: the general report follows
    out.push_back("plant       mass-spring-damper m = " + format_number(s.plant.m) + " kg, d = " +
                  format_number(s.plant.d) + " N*s/m, k = " + format_number(s.plant.k) + " N/m, as a one-joint arm");
    return out;
  }
  const std::string task = c.str ? c.str->task : c.mrac->task;
  const auto* t = c.tasks.find(task);
  const double T = t->period;
  out.push_back("plant       mass-spring-damper m = " + format_number(s.plant.m) + " kg, d = " +
                format_number(s.plant.d) + " N*s/m, k = " + format_number(s.plant.k) + " N/m");
  const auto a = model::zoh_arma(s.plant.m, s.plant.d, s.plant.k, T);
  out.push_back("  ZOH model at T = " + format_number(T * 1e3) + " ms (2.2.2): alpha = " + format_vector(a.data(), 4, 8));
  out.push_back("controller  scheme " + c.scheme + ", task " + task + ": period " + format_number(T * 1e3) +
                " ms, delay " + std::to_string(t->delay_samples) + " sample(s)");
  if (c.str) {
    const Eigen::Vector4d th0(c.str->theta0[0], c.str->theta0[1], c.str->theta0[2], c.str->theta0[3]);
    const Eigen::Vector4d tht(a[0], a[1], a[2], a[3]);
    const auto p0 = control::SelfTuningRegulator::closed_loop_poles(th0, c.str->lambda);
    const auto pt = control::SelfTuningRegulator::closed_loop_poles(tht, c.str->lambda);
    out.push_back("  lambda = " + format_number(c.str->lambda) + "; closed-loop poles (2.2.24) with theta0: " +
                  format_vector(p0.data(), 4) + ", with the true model: " + format_vector(pt.data(), 4) +
                  " (re, im pairs)");
    if (t->delay_samples != 0)
      out.push_back("  warning: the one-step-ahead law assumes delay_samples 0; with a delay it is mis-specified");
  } else {
    const auto& m = *c.mrac;
    const control::MracLyapunov law(m.design == "acceleration", m.ka, m.kv, m.kp,
                                    m.Q.expand<Eigen::Vector2d>(2).asDiagonal(), m.beta.expand<Eigen::Vector3d>(3),
                                    Eigen::Vector3d::Zero(), T);
    const auto& P = law.P();
    out.push_back("  design " + m.design + ", P (2.3.19) = [[" + format_short(P(0, 0), 6) + ", " +
                  format_short(P(0, 1), 6) + "], [" + format_short(P(1, 0), 6) + ", " + format_short(P(1, 1), 6) +
                  "]], rho1 = " + format_short(P(1, 1) / m.ka, 6) + ", rho2 = " + format_short(P(0, 1) / P(1, 1), 6));
    out.push_back("  estimates tend to (m - ka, d, k) = (" + format_number(s.plant.m - m.ka) + ", " +
                  format_number(s.plant.d) + ", " + format_number(s.plant.k) + ")");
    if (!(m.ka < s.plant.m)) out.push_back("  warning: the design needs 0 < ka < m");
  }
  const long steps = std::lround(s.duration / s.integrator.step);
  out.push_back("integrator  " + s.integrator.method + ", step " + format_number(s.integrator.step * 1e3) + " ms, " +
                std::to_string(steps) + " steps over " + format_number(s.duration) + " s");
  return out;
}

namespace {
std::vector<std::string> report_lines(const Scenario& s, const std::string& source);
}  // namespace

std::vector<std::string> check_report(const Scenario& s, const std::string& source) {
  auto out = report_lines(s, source);
  const RunSize z = estimate_run_size(s);
  out.push_back("size        " + run_size_text(z));
  const RunLimits lim;
  if (z.steps > lim.max_steps)
    out.push_back("  warning: more steps than racsim run takes by default (" + format_short(lim.max_steps, 3) +
                  "): run it with --max-steps");
  if (z.bytes() > lim.max_log_bytes)
    out.push_back("  warning: more logged data than racsim run writes by default (" + byte_size_text(lim.max_log_bytes) +
                  "): raise logging.period, or run it with --max-log-bytes");
  return out;
}

namespace {
std::vector<std::string> report_lines(const Scenario& s, const std::string& source) {
  const PlantKind& kind = plant_kind(s.plant.type);
  std::vector<std::string> out;
  out.push_back(source + ": valid");
  out.push_back("scenario    " + s.name + (s.description.empty() ? "" : " — " + s.description));
  for (auto& line : kind.report(s)) out.push_back(line);
  for (const auto& w : s.warnings) out.push_back("  warning: " + w);
  // The chapter 2 report covers its controller and integrator.
  if (kind.siso && control::is_siso_scheme(s.controller.scheme)) return out;
  const int n = kind.joints(s);
  const double h = s.integrator.step;
  const auto& ctl = s.controller;
  out.push_back("controller  scheme " + ctl.scheme + ", lambda = " + vec(ctl.lambda.expand<JVec>(n)) + " 1/s" +
                (ctl.prestart ? ", prestart" : ""));
  // The blocks as the controller is built, task by task (tasks without blocks are not run).
  const auto family = kind.regressors ? kind.regressors(s) : nullptr;
  const auto built = control::build_controller(ctl, n, family.get());
  for (const auto& [name, t] : ctl.tasks.items) {
    std::vector<std::string> blocks;
    for (const auto& bt : built->tasks)
      if (bt.name == name)
        for (const auto& b : bt.blocks) blocks.push_back(b->name());
    if (ctl.flexibility && ctl.flexibility->task == name) blocks.push_back("flexibility compensator uc");
    out.push_back("  task " + name + ": period " + format_number(t.period * 1e3) + " ms = " +
                  std::to_string(std::lround(t.period / h)) + " steps, delay " + std::to_string(t.delay_samples) +
                  " sample(s), blocks: " + (blocks.empty() ? "none (not run)" : join(blocks, ", ")));
  }
  if (ctl.feedforward) {
    const auto W = family->make(ctl.feedforward->regressor);
    const auto xt = W->true_parameters(kind.parameters(s));
    std::ostringstream rho;
    rho << ctl.feedforward->rho;
    out.push_back("  regressor " + std::string(W->name()) + " (" + std::to_string(W->size()) + " parameters), rho = " +
                  rho.str());
    const auto& ad = *ctl.adaptation;
    out.push_back("  adaptation law " + ad.law + ", P = " + vec(ad.P.values) +
                  (ad.law == "sigma" ? ", P2 = " + vec(ad.P2.values) : "") + ", updated on task " +
                  ad.task.value_or(ctl.feedforward->task) +
                  (ctl.extra_adaptation.empty()
                       ? ""
                       : ", plus " + std::to_string(ctl.extra_adaptation.size()) + " extra estimate(s)"));
    out.push_back("  true parameters (t = 0) = " + format_vector(xt.data(), W->size()));
    out.push_back("  which are                 [" + join(W->parameter_names(), ", ") + "]");
    out.push_back("  x_bar(0)               = " + vec(ctl.feedforward->x0.values));
  }
  const long steps = std::lround(s.duration / h);
  out.push_back("integrator  " + s.integrator.method + ", step " + format_number(h * 1e3) + " ms, " +
                std::to_string(steps) + " steps over " + format_number(s.duration) + " s");
  out.push_back("logging     every " + format_number(*s.logging.period * 1e3) + " ms, " +
                std::to_string(steps / std::lround(*s.logging.period / h) + 1) + " rows");
  for (const auto& e : s.events) {
    const char* op = e.set ? "set to" : e.scale ? "scaled by" : "plus";
    const double v = e.set ? *e.set : e.scale ? *e.scale : *e.add;
    out.push_back("event       t = " + format_number(e.t) + " s: " + e.param + " " + op + " " + format_number(v));
  }
  const JVec nq = s.noise.q.expand<JVec>(n), nqd = s.noise.qd.expand<JVec>(n);
  if (nq.isZero() && nqd.isZero()) out.push_back("noise       none (seed " + std::to_string(s.noise.seed) + ")");
  else
    out.push_back("noise       " + s.noise.type + ", q " + vec(nq) + " rad, qd " + vec(nqd) + " rad/s, seed " +
                  std::to_string(s.noise.seed));
  const JVec sat = s.saturation.expand<JVec>(n);
  out.push_back("saturation  " + (sat.array().isInf().all() ? std::string("none") : vec(sat) + " N*m"));
  out.push_back("limits      |e| <= " + format_number(s.limits.e_max) + " rad, |x_bar| <= " +
                format_number(s.limits.xbar_norm_max));
  return out;
}

}  // namespace

}  // namespace racsim::sim
