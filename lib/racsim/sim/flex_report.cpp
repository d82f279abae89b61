#include "racsim/sim/flex_report.h"

#include <algorithm>
#include <cmath>

#include "racsim/model/trajectory.h"
#include "racsim/sim/events.h"

namespace racsim::sim {

namespace {
Mat2 diag(const Diag& d) { return d.expand<Vec2>(kJoints).asDiagonal(); }
}  // namespace

control::CoupledLoopModel coupled_model(const Scenario& s, const model::FlexibleArm& arm, const Vec2& q0,
                                        std::vector<std::string>* notes) {
  const auto& c = s.controller;
  const auto& f = *c.flexibility;
  const double h = s.integrator.step;
  control::CoupledLoopModel m;
  const model::RigidArm& link = arm.link();
  m.M0 = link.mass(q0);
  m.D = Vec2(link.x()(3), link.x()(4)).asDiagonal();
  // G = dg/dq at q0 by central differences (g is a few sines: 1e-6 rad is plenty).
  const double dq = 1e-6;
  for (int j = 0; j < kJoints; ++j) {
    Vec2 a = q0, b = q0;
    a(j) += dq;
    b(j) -= dq;
    m.G.col(j) = (link.gravity(a) - link.gravity(b)) / (2 * dq);
  }
  m.N = arm.N();
  m.Ja = arm.Ja();
  m.Ba = arm.Ba();
  m.Kc = arm.Kc();
  m.Knt = f.Knt.expand<Vec2>(kJoints);
  const auto* ft = c.tasks.find(f.task);
  m.flex_period = ticks(ft->period, h);
  m.flex_delay = ft->delay_samples;
  m.Kcv = f.Kcv.expand<Vec2>(kJoints);
  m.Kcp = f.Kcp.expand<Vec2>(kJoints);
  m.P6 = f.P6.expand<Vec2>(kJoints);
  m.tick = h;
  const Mat2 lambda = diag(c.lambda);
  auto add_link = [&](const std::string& task, const Mat2& gain_on_y) {  // gain * y, y = e' + Λ e
    const auto* t = c.tasks.find(task);
    control::LinkTask lt;
    lt.period = ticks(t->period, h);
    lt.delay = t->delay_samples;
    lt.Kd = gain_on_y;
    lt.Kp = gain_on_y * lambda;
    m.link.push_back(lt);
  };
  auto note = [&](const std::string& n) {
    if (notes) notes->push_back(n);
  };
  if (c.feedback) {
    add_link(c.feedback->task, diag(c.feedback->K1));
    if (!c.feedback->plain_gain()) note("the feedback filter O(s) is taken as its gain K1");
  }
  if (c.feedforward && c.feedforward->rho > 0)  // rho M y, with the true M(q0) for the estimate
    add_link(c.feedforward->rho_task.value_or(c.feedforward->task), c.feedforward->rho * m.M0);
  if (c.integral) note("the integral block K2 f is left out");
  if (!c.adaptive_feedback.empty()) note("the adaptive feedback blocks are left out");
  if (c.feedforward) note("the estimates are frozen");
  return m;
}

FlexReport flex_report(const Scenario& s) {
  const model::FlexibleArm arm(s.plant, s.disturbance);
  const auto& f = *s.controller.flexibility;
  FlexReport r;
  r.Knt = f.Knt.expand<Vec2>(kJoints);
  const Vec2 Kcv = f.Kcv.expand<Vec2>(kJoints), Kcp = f.Kcp.expand<Vec2>(kJoints), P6 = f.P6.expand<Vec2>(kJoints);
  r.design = model::flex_design(arm, Kcv, Kcp, r.Knt);
  const auto* t = s.controller.tasks.find(f.task);
  r.flex_period = t->period;
  r.flex_delay = t->delay_samples;
  for (int i = 0; i < kJoints; ++i)
    r.held[i] = control::analyze_flex_loop(arm.N()(i) * arm.Ja()(i), arm.N()(i) * arm.Ba()(i),
                                           arm.Kc()(i) / arm.N()(i), Kcv(i), Kcp(i), P6(i), t->period,
                                           t->delay_samples);
  const Vec2 q0(s.initial.q->at(0), s.initial.q->at(1));
  r.coupled_start = control::analyze_coupled_loop(coupled_model(s, arm, q0, &r.coupled_notes));
  r.coupled_worst = r.coupled_start;
  // Frozen-time: the reference's configurations, with the payload events due by then.
  model::FlexibleArm moving(s.plant, s.disturbance);
  EventQueue events(s.events, s.integrator.step);
  const model::Trajectory traj(s.trajectory);
  const double span = std::min(s.duration, 20.0);
  const int n = 80;
  long tick = -1;
  for (int k = 0; k <= n; ++k) {
    const double t = span * k / n;
    for (const long to = ticks(t, s.integrator.step); tick < to;) events.apply_due(++tick, moving);
    const auto rep = control::analyze_coupled_loop(coupled_model(s, moving, traj.at(t).r));
    if (rep.spectral_radius > r.coupled_worst.spectral_radius) {
      r.coupled_worst = rep;
      r.coupled_worst_time = t;
    }
  }
  r.coupled_samples = n + 1;
  return r;
}

}  // namespace racsim::sim
