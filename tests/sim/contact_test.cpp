// The compliant environment (model/environment.h), the event location at its transitions
// (sim/integrator.h), the arm against it (model::SerialArm) and the wrist F/T sensor
// (sim/ft_sensor.h), against independent facts: the contact law's own properties at random
// states; a bounce's analytic piecewise solution and the order of the error; the energy balance
// of the PUMA falling onto a table; its static equilibrium solved by Newton from the kinematics;
// the sensor's instants, delay and Tustin filter in closed form; the runs that use none of it
// bit for bit. docs/contact.md.
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "../support/capture_sink.h"
#include "racsim/io/scenario_yaml.h"
#include "racsim/model/environment.h"
#include "racsim/model/kinematics.h"
#include "racsim/model/serial_arm.h"
#include "racsim/sim/ft_sensor.h"
#include "racsim/sim/integrator.h"
#include "racsim/sim/simulation.h"

namespace racsim::sim {
namespace {

using Eigen::Vector3d;
using model::Contact;
using model::PlaneEnvironment;

const std::string kSerial = RACSIM_SOURCE_DIR "/scenarios/serial/";
const std::string kContact = RACSIM_SOURCE_DIR "/scenarios/contact/";

Scenario load(const std::string& file, std::vector<std::string> sets = {}) {
  io::LoadOptions o;
  o.sets = std::move(sets);
  return io::load_scenario_file(file, o);
}

// ---- The contact law ---------------------------------------------------------------------

TEST(ContactLaw, PushesNeverPullsAndItsFrictionOpposesTheSlip) {
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> U(-1, 1);
  const Vector3d n = Vector3d(0.3, -0.5, 0.8).normalized();
  const PlaneEnvironment env(Vector3d(0.1, 0.2, -0.3), Vector3d(0.3, -0.5, 0.8) * 4, 1e5, 300, 0.4, 1e-3);
  int pushing = 0, clamped = 0, slipping = 0;
  for (int k = 0; k < 20000; ++k) {
    const Vector3d p = env.point() + 0.01 * Vector3d(U(rng), U(rng), U(rng));
    const Vector3d v = 0.5 * Vector3d(U(rng), U(rng), U(rng));
    const Contact c = env.contact(p, v);
    const double delta = -n.dot(p - env.point()), ddelta = -n.dot(v);
    ASSERT_NEAR(c.penetration, delta, 1e-15);
    ASSERT_GE(c.normal_force, 0.0);
    ASSERT_GE(c.force.dot(n), 0.0);  // never pulls
    const double push = 1e5 * delta + 300 * ddelta;
    if (delta > 0 && push > 0) {
      ++pushing;
      ASSERT_NEAR(c.force.dot(n), push, 1e-9 * push);
      const Vector3d vt = v - n.dot(v) * n, ft = c.force - c.force.dot(n) * n;
      ASSERT_LE(ft.dot(vt), 0.0);                              // against the slip
      ASSERT_LE(ft.norm(), 0.4 * push * (1 + 1e-12));           // at most μ F_n
      ASSERT_LT(ft.cross(vt).norm(), 1e-9 * (1 + ft.norm()));  // along it
      if (vt.norm() > 0.01) {
        ++slipping;
        ASSERT_NEAR(ft.norm(), 0.4 * push * std::tanh(vt.norm() / 1e-3), 1e-9 * push);
      }
      ASSERT_LE(env.switching(p, v), 0.0);
    } else {
      if (delta > 0) ++clamped;  // pull-out: the damping would pull, the force is 0
      ASSERT_EQ(c.force, Vector3d::Zero());
      ASSERT_FALSE(c.active);
      ASSERT_GT(env.switching(p, v), 0.0);
    }
  }
  EXPECT_GT(pushing, 1000);
  EXPECT_GT(clamped, 200);
  EXPECT_GT(slipping, 1000);
}

// ---- A bounce: the analytic piecewise solution and the order of the error ---------------

// A point mass m under gravity over the plane z = 0 (the law of PlaneEnvironment): free flight,
// a damped spring m z'' + B z' + K z = −m g while it pushes, flight again after the force
// vanished (at K z + B z' = 0, below the surface).
struct Bounce {
  double m = 1, K = 1e4, B = 20, g = 9.81;

  // (z, z') at T from (z0, v0) at rest above the surface; `transitions` counts the touches and
  // lift-offs before T.
  Eigen::Vector2d exact(double z0, double v0, double T, int* transitions = nullptr) const {
    double t = 0, z = z0, v = v0;
    int count = 0;
    if (!transitions) transitions = &count;
    *transitions = 0;
    for (;;) {
      // Flight: down to z = 0 (the later root of z + v s − g s²/2 = 0).
      const double s_hit = (v + std::sqrt(v * v + 2 * g * z)) / g;
      if (t + s_hit >= T) {
        const double s = T - t;
        return {z + v * s - g * s * s / 2, v - g * s};
      }
      t += s_hit, v -= g * s_hit, z = 0;
      ++*transitions;
      // Contact: z = zp + e^{−ζ ω s} (A cos ω_d s + C sin ω_d s).
      const double wn = std::sqrt(K / m), zeta = B / (2 * std::sqrt(K * m)), wd = wn * std::sqrt(1 - zeta * zeta);
      const double zp = -m * g / K, A = z - zp, C = (v + zeta * wn * A) / wd;
      auto Z = [&](double s) { return zp + std::exp(-zeta * wn * s) * (A * std::cos(wd * s) + C * std::sin(wd * s)); };
      auto V = [&](double s) {
        const double e = std::exp(-zeta * wn * s);
        return e * ((C * wd - zeta * wn * A) * std::cos(wd * s) - (A * wd + zeta * wn * C) * std::sin(wd * s));
      };
      auto force = [&](double s) { return -K * Z(s) - B * V(s); };
      // The first zero of the force: bracketed on a fine scan, then bisected to round-off.
      double lo = 0, hi = 0;
      const double ds = M_PI / wd / 400;
      for (hi = ds; force(hi) > 0; hi += ds) lo = hi;
      for (int it = 0; it < 200; ++it) {
        const double mid = (lo + hi) / 2;
        if (mid <= lo || mid >= hi) break;
        (force(mid) > 0 ? lo : hi) = mid;
      }
      const double s_off = hi;
      if (t + s_off >= T) return {Z(T - t), V(T - t)};
      t += s_off, z = Z(s_off), v = V(s_off);
      ++*transitions;
    }
  }
};

// The bounce integrated over [0, T] in steps of h with the plane's law; with or without the event
// location. The error: |Δz| + |Δz'|/ω at T.
double bounce_error(Method m, double h, bool located, long* crossings = nullptr, int* transitions = nullptr) {
  const Bounce b;
  const PlaneEnvironment env(Vector3d::Zero(), Vector3d::UnitZ(), b.K, b.B, 0, 1e-3);
  using S = Eigen::Vector2d;
  model::ContactMode mode = model::ContactMode::law;
  auto f = [&](double, const S& x) {
    const Contact c = env.contact(Vector3d(0, 0, x(0)), Vector3d(0, 0, x(1)), mode);
    return S(x(1), -b.g + c.force(2) / b.m);
  };
  auto sw = [&](const S& x) { return env.switching(Vector3d(0, 0, x(0)), Vector3d(0, 0, x(1))); };
  auto hold = [&](int free) {
    mode = free < 0 ? model::ContactMode::law : free ? model::ContactMode::free : model::ContactMode::pushing;
  };
  const double T = 0.6, z0 = 0.05;
  S x(z0, 0);
  Stepper<S> st(m);
  const long n = std::lround(T / h);
  for (long k = 0; k < n; ++k) {
    const double t = static_cast<double>(k) * h;
    if (located) st.step_located(f, sw, hold, t, x, h);
    else st.step(f, t, x, h);
  }
  if (crossings) *crossings = st.crossings();
  const Eigen::Vector2d e = b.exact(z0, 0, T, transitions);
  return std::abs(x(0) - e(0)) + std::abs(x(1) - e(1)) / std::sqrt(b.K / b.m);
}

TEST(ContactEvents, TheBounceMatchesItsAnalyticSolution) {
  // Every touch and lift-off located (four in 0.6 s, at least), the end state to 1e-10.
  long crossings = 0;
  int transitions = 0;
  const double e = bounce_error(Method::rk45, 2.5e-4, true, &crossings, &transitions);
  EXPECT_GE(transitions, 4);
  EXPECT_EQ(crossings, transitions);
  EXPECT_LT(e, 1e-10);
}

TEST(ContactEvents, TheErrorFallsAtTheIntegratorsOrderOnlyWithTheEventLocated) {
  const double hs[] = {2e-3, 1e-3, 5e-4};
  double located[3], plain[3], rk4[3];
  for (int i = 0; i < 3; ++i) {
    located[i] = bounce_error(Method::rk45, hs[i], true);
    plain[i] = bounce_error(Method::rk45, hs[i], false);
    rk4[i] = bounce_error(Method::rk4, hs[i], true);
  }
  const double p_located = std::log2(located[0] / located[2]) / 2, p_plain = std::log2(plain[0] / plain[2]) / 2,
               p_rk4 = std::log2(rk4[0] / rk4[2]) / 2;
  RecordProperty("order_located", std::to_string(p_located));
  RecordProperty("order_plain", std::to_string(p_plain));
  std::printf("errors located %.3g %.3g %.3g (order %.2f); not located %.3g %.3g %.3g (order %.2f); rk4 %.3g %.3g %.3g (order %.2f)\n",
              located[0], located[1], located[2], p_located, plain[0], plain[1], plain[2], p_plain, rk4[0], rk4[1],
              rk4[2], p_rk4);
  EXPECT_GT(p_located, 4.5);  // DP45's 5th order
  EXPECT_LT(p_located, 5.8);
  EXPECT_GT(p_rk4, 3.5);      // rk4's 4th
  EXPECT_LT(p_plain, 2.5);    // the switch inside a step: first to second order
  EXPECT_LT(located[2], 1e-3 * plain[2]);
}

// ---- The PUMA against a table ------------------------------------------------------------

// The PUMA 560 without joint friction (armature kept, as in serial_simulation_test), a tool on
// link 6 10 cm along its z, over the plane z = z_table.
struct Table {
  Scenario s = load(kSerial + "puma560_slotine_li.yaml",
                    {"plant.drives={Jm: [200e-6, 200e-6, 200e-6, 33e-6, 33e-6, 33e-6], G: [-62.6111, 107.815, "
                     "-53.7063, 76.0364, 71.923, 76.686]}"});
  model::SerialArm arm{s.plant.arm};
  model::ToolFrame tool = model::tool_frame(*s.plant.arm, "link6", Vector3d(0, 0, 0.1), Vector3d::Zero());
  Table(double z_table, double K, double B, double mu) {
    arm.set_tool(tool);
    arm.set_environment(PlaneEnvironment(Vector3d(0, 0, z_table), Vector3d::UnitZ(), K, B, mu, 1e-3));
  }
};

using State = model::SerialArm::State;

// The side step_located holds: 1 free, 0 pushing, −1 the law.
model::ContactMode held(int free) {
  return free < 0 ? model::ContactMode::law : free ? model::ContactMode::free : model::ContactMode::pushing;
}

JVec qn() {
  JVec q(6);
  q << 0, M_PI / 4, M_PI, 0, M_PI / 4, 0;
  return q;
}

// The energy of the arm falling from rest (u = 0) onto a table 1 cm under its tool, over 0.6 s:
// E = the arm's (kinetic + potential) + ½ K δ² where δ > 0; returns E(0), E(T) and the
// dissipated energy ∫ P dt, integrated with the state (a 13th entry, the same located steps),
// P = B δ'² − F_t·v_t while it pushes and −K δ δ' in the pull-out clamp (the spring's energy
// that the clamp lets go).
struct Balance {
  double e0 = 0, e1 = 0, dissipated = 0, contact_time = 0;
  int losses = 0;
};
Balance fall(double B, double mu, double h) {
  const double z_tool = model::frame_pose(Table(0, 1, 0, 0).arm, qn(), Table(0, 1, 0, 0).tool).p(2);
  const double K = 1e5, z_table = z_tool - 0.01;
  Table tb(z_table, K, B, mu);
  const model::SerialArm& arm = tb.arm;
  State x(13);  // q, q', the dissipated energy
  x.head(6) = qn();
  x.tail(7).setZero();
  const JVec u = JVec::Zero(6);
  const Vector3d n = Vector3d::UnitZ();
  model::ContactMode mode = model::ContactMode::law;
  // The dissipated power at z in the side held (the same law the arm's derivatives use).
  auto power = [&](const State& z) {
    const JVec q = z.head(6), qd = z.segment(6, 6);
    model::Jacobian J;
    model::Pose pose;
    model::jacobian(arm, q, tb.tool, J, &pose);
    const Vector3d v = J.topRows<3>() * qd;
    const double delta = z_table - pose.p(2), dd = -n.dot(v);
    const Contact c = tb.arm.environment().contact(pose.p, v, mode);
    if (c.active) {
      const Vector3d vt = v - n.dot(v) * n, ft = c.force - c.force.dot(n) * n;
      return B * dd * dd - ft.dot(vt);
    }
    return delta > 0 ? -K * delta * dd : 0.0;
  };
  auto energy = [&](const State& z) {
    const double delta = z_table - model::frame_pose(arm, z.head(6), tb.tool).p(2);
    return arm.energy(z.head(6), z.segment(6, 6)) + (delta > 0 ? K * delta * delta / 2 : 0.0);
  };
  Stepper<State> st(Method::rk45);
  auto f = [&](double t, const State& z) {
    State k = arm.derivatives(t, z, u);  // reads q, q' only
    k.conservativeResize(13);
    k(12) = power(z);
    return k;
  };
  auto sw = [&](const State& z) { return arm.contact_switching(z); };
  auto hold = [&](int free) {
    mode = held(free);
    arm.hold_contact(mode);
  };
  Balance r;
  r.e0 = energy(x);
  bool was = false;
  const long steps = std::lround(0.6 / h);
  for (long k = 0; k < steps; ++k) {
    st.step_located(f, sw, hold, static_cast<double>(k) * h, x, h);
    const bool act = arm.contact(x).active;
    if (act) r.contact_time += h;
    if (was && !act) ++r.losses;
    was = act;
  }
  r.e1 = energy(x);
  r.dissipated = x(12);
  return r;
}

TEST(ContactArm, WithoutDampingOrFrictionTheEnergyIsConservedThroughTheBounces) {
  const Balance b = fall(0, 0, 1e-4);
  EXPECT_GT(b.contact_time, 0.01);
  EXPECT_GE(b.losses, 1);
  EXPECT_LT(std::abs(b.dissipated), 1e-9);
  EXPECT_LT(std::abs(b.e1 - b.e0), 1e-8 * std::abs(b.e0)) << b.e0 << " " << b.e1;
}

TEST(ContactArm, WithDampingAndFrictionTheLostEnergyIsTheDissipatedPower) {
  const Balance b = fall(400, 0.5, 1e-4);
  EXPECT_GT(b.contact_time, 0.01);
  EXPECT_GT(b.dissipated, 0.0);
  EXPECT_LT(b.e1, b.e0);
  EXPECT_NEAR(b.e0 - b.e1, b.dissipated, 1e-7 * b.dissipated) << "lost " << b.e0 - b.e1;
}

TEST(ContactArm, TheTorqueIsJTransposeTheForceAndTheInputResponseStaysExact) {
  // τ_ext = J_vᵀ F at random states in contact: the derivatives minus the free arm's, times M.
  const double z_tool = model::frame_pose(Table(0, 1, 0, 0).arm, qn(), Table(0, 1, 0, 0).tool).p(2);
  Table tb(z_tool + 0.005, 1e5, 300, 0.4);
  const model::SerialArm free_arm(tb.s.plant.arm);
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> U(-1, 1);
  int in_contact = 0;
  for (int k = 0; k < 50; ++k) {
    State x(12);
    for (int i = 0; i < 6; ++i) x(i) = qn()(i) + 0.02 * U(rng), x(6 + i) = 0.3 * U(rng);
    JVec u(6);
    for (int i = 0; i < 6; ++i) u(i) = 5 * U(rng);
    model::Jacobian J;
    model::jacobian(free_arm, x.head(6), tb.tool, J);
    const Contact c = tb.arm.contact(x);
    in_contact += c.active;
    const JVec tau = J.topRows<3>().transpose() * c.force;
    const State a = tb.arm.derivatives(0, x, u), b = free_arm.derivatives(0, x, JVec(u + tau));
    ASSERT_LT((a - b).cwiseAbs().maxCoeff(), 1e-10 * (1 + b.cwiseAbs().maxCoeff()));
    // The contact does not depend on u: the input response is the free arm's.
    State da = State::Zero(12);
    const JVec du = JVec::Constant(6, 1.0);
    tb.arm.derivatives(0, x, u);
    tb.arm.input_response(x, du, da);
    const State a2 = tb.arm.derivatives(0, x, JVec(u + du));
    ASSERT_LT((a + da - a2).cwiseAbs().maxCoeff(), 1e-9 * (1 + a2.cwiseAbs().maxCoeff()));
  }
  EXPECT_GT(in_contact, 10);
}

TEST(ContactArm, TheSettledPressSatisfiesJTransposeFEqualsGravityMinusTheInput) {
  // A joint-space PD (continuous, in this test) holds the tool 5 mm under the table's surface:
  // u = g(q_r) + Kp (q_r − q) − Kd q'. Settled, M q'' = 0 = u + Jᵀ F − g(q). The independent
  // solution: Newton on q for r(q) = g(q) − u(q) − J(q)ᵀ K_e δ(q) n, with δ and J from the
  // kinematics (not the plant's contact code), finite-difference Jacobian of r.
  const double K = 1e5;
  const JVec qr = qn();
  const double z_tool = model::frame_pose(Table(0, 1, 0, 0).arm, qr, Table(0, 1, 0, 0).tool).p(2);
  const double z_table = z_tool + 0.005;
  Table tb(z_table, K, 500, 0);
  const model::SerialArm& arm = tb.arm;
  JVec Kp(6), Kd(6);
  Kp << 2000, 4000, 1500, 100, 100, 50;
  Kd << 60, 120, 40, 2, 2, 1;
  const JVec g_r = arm.gravity_torque(qr);
  auto control = [&](const JVec& q, const JVec& qd) { return JVec(g_r + Kp.cwiseProduct(qr - q) - Kd.cwiseProduct(qd)); };
  State x(12);
  x.head(6) = qr;
  x.tail(6).setZero();
  Stepper<State> st(Method::rk45);
  auto f = [&](double t, const State& z) { return arm.derivatives(t, z, control(z.head(6), z.tail(6))); };
  auto sw = [&](const State& z) { return arm.contact_switching(z); };
  auto hold = [&](int free) { arm.hold_contact(held(free)); };
  const double h = 2e-4;
  for (long k = 0; k < 20000; ++k) st.step_located(f, sw, hold, k * h, x, h);
  ASSERT_LT(x.tail(6).cwiseAbs().maxCoeff(), 1e-9);

  auto residual = [&](const JVec& q) {
    model::Jacobian J;
    model::Pose pose;
    model::jacobian(arm, q, tb.tool, J, &pose);
    const double delta = z_table - pose.p(2);
    return JVec(arm.gravity_torque(q) - control(q, JVec::Zero(6)) - J.topRows<3>().transpose() * Vector3d(0, 0, K * delta));
  };
  JVec q = qr;
  for (int it = 0; it < 30; ++it) {
    const JVec r = residual(q);
    JMat D(6, 6);
    for (int j = 0; j < 6; ++j) {
      JVec qp = q, qm = q;
      qp(j) += 1e-7, qm(j) -= 1e-7;
      D.col(j) = (residual(qp) - residual(qm)) / 2e-7;
    }
    q -= D.lu().solve(r);
  }
  ASSERT_LT(residual(q).cwiseAbs().maxCoeff(), 1e-9);
  EXPECT_LT((x.head(6) - q).cwiseAbs().maxCoeff(), 1e-8) << x.head(6).transpose() << "\n" << q.transpose();
  // The settled force, and Jᵀ F = g(q) − u at the settled state.
  model::Vector6d w;
  const Contact c = arm.contact(x, &w);
  ASSERT_TRUE(c.active);
  EXPECT_GT(c.normal_force, 10.0);
  model::Jacobian J;
  model::jacobian(arm, x.head(6), tb.tool, J);
  const JVec lhs = J.transpose() * w, rhs = arm.gravity_torque(x.head(6)) - control(x.head(6), x.tail(6));
  EXPECT_LT((lhs - rhs).cwiseAbs().maxCoeff(), 1e-6 * (1 + rhs.cwiseAbs().maxCoeff()));
}

// ---- The F/T sensor ----------------------------------------------------------------------

TEST(FtSensor, DeliversEachSampleDelaySamplesLaterAndHoldsIt) {
  FtSensorConfig c;
  c.period = 0.003;
  c.delay_samples = 2;
  FtSensor ft(c, 0.001, 1);
  std::vector<double> delivered;
  for (long n = 0; n < 30; ++n) {
    if (!ft.due(n)) continue;
    ASSERT_EQ(n % 3, 0);
    FtSensor::Wrench w = FtSensor::Wrench::Constant(static_cast<double>(n / 3 + 1));  // sample k carries k + 1
    delivered.push_back(ft.sample(n, w)(0));
  }
  ASSERT_EQ(delivered.size(), 10u);
  EXPECT_EQ(delivered[0], 0.0);
  EXPECT_EQ(delivered[1], 0.0);
  for (std::size_t k = 2; k < delivered.size(); ++k) EXPECT_EQ(delivered[k], static_cast<double>(k - 2 + 1));
}

TEST(FtSensor, ItsFilterHasDcGainOneAndTustinsStepResponse) {
  // ω_c/(s + ω_c) by Tustin at P: y_k = 1 − fa^k/(1 + a), a = ω_c P/2, fa = (1 − a)/(1 + a), for
  // a unit step from k = 0 started at rest.
  FtSensorConfig c;
  c.period = 0.002;
  c.cutoff = 30;
  FtSensor ft(c, 0.001, 1);
  const double a = 2 * M_PI * 30 * 0.002 / 2, fa = (1 - a) / (1 + a);
  long k = 0;
  double y = 0;
  for (long n = 0; n < 4000; n += 2, ++k) {
    y = ft.sample(n, FtSensor::Wrench::Ones())(3);
    ASSERT_NEAR(y, 1 - std::pow(fa, static_cast<double>(k)) / (1 + a), 1e-14) << k;
  }
  EXPECT_NEAR(y, 1.0, 1e-14);  // DC gain 1
}

TEST(FtSensor, ItsNoiseIsItsOwnSeededStream) {
  FtSensorConfig c;
  c.noise.force = 0.5;
  c.noise.torque = 0.01;
  FtSensor a(c, 0.001, 5), b(c, 0.001, 5), other(c, 0.001, 6);
  const FtSensor::Wrench z = FtSensor::Wrench::Zero();
  for (long n = 0; n < 100; ++n) {
    const FtSensor::Wrench wa = a.sample(n, z), wb = b.sample(n, z), wo = other.sample(n, z);
    ASSERT_EQ(wa, wb);
    ASSERT_NE(wa, wo);
    ASSERT_LE(wa.head<3>().cwiseAbs().maxCoeff(), 0.5);
    ASSERT_LE(wa.tail<3>().cwiseAbs().maxCoeff(), 0.01);
  }
}

// ---- In a run ----------------------------------------------------------------------------

TEST(ContactRun, TheSensorDeliversTheLoggedContactForceAtItsInstants) {
  // Sensor every 2 ms, one sample of delay, no noise or filter, log every 1 ms: at a row of tick
  // n the delivered wrench is the contact force logged at the sensor's sample before the last.
  const Scenario s = load(kContact + "puma560_press.yaml",
                          {"duration=2", "ft_sensor={period: 0.002, delay_samples: 1}", "logging.period=0.001",
                           "expect={}"});
  testing::CaptureSink sink;
  ASSERT_EQ(simulate(s, &sink).status, Status::completed);
  const auto& t = sink["time"];
  const auto& w = sink["measurement/wrench"];
  const auto& f = sink["plant/contact_force"];
  ASSERT_GT(sink.rows(), 1900u);
  int pushing = 0;
  for (std::size_t r = 0; r < sink.rows(); ++r) {
    ASSERT_GE(f[r][2], 0.0) << "row " << r;  // the table's normal is +z: it never pulls
    ASSERT_EQ(sink["plant/in_contact"][r][0] > 0, f[r][2] > 0) << "row " << r;
    pushing += f[r][2] > 0;
    const long n = std::lround(t[r][0] / 0.001);
    const long k = n / 2;  // the sensor's last sample
    if (k < 1) {
      for (int i = 0; i < 6; ++i) ASSERT_EQ(w[r][i], 0.0);
      continue;
    }
    const std::size_t src = static_cast<std::size_t>(2 * (k - 1));  // its row (log every tick)
    for (int i = 0; i < 6; ++i) ASSERT_EQ(w[r][i], f[src][i]) << "row " << r << " col " << i;
  }
  EXPECT_GT(pushing, 300);
  EXPECT_GT(sink["plant/peak_contact_force"][sink.rows() - 1][0], 0.0);
}

TEST(ContactRun, TheSensorsNoiseLeavesTheJointSensorsDrawsAndTheToolFrameTurnsTheWrench) {
  const std::vector<std::string> base = {"duration=2", "noise={q: 1e-4, qd: 1e-3, seed: 4}", "expect={}",
                                         "ft_sensor={period: 0.001}"};
  std::vector<std::string> noisy = base;
  noisy.push_back("ft_sensor={period: 0.001, noise: {force: 0.5, torque: 0.05}}");
  std::vector<std::string> tool = base;
  tool.push_back("ft_sensor={period: 0.001, frame: tool}");
  testing::CaptureSink a, b, c;
  ASSERT_EQ(simulate(load(kContact + "puma560_press.yaml", base), &a).status, Status::completed);
  ASSERT_EQ(simulate(load(kContact + "puma560_press.yaml", noisy), &b).status, Status::completed);
  ASSERT_EQ(simulate(load(kContact + "puma560_press.yaml", tool), &c).status, Status::completed);
  // The controller does not read the wrench (a joint-space law): the same measurements and run.
  for (const char* ch : {"measurement/q", "measurement/qd", "plant/q", "input/u"}) EXPECT_EQ(a[ch], b[ch]) << ch;
  EXPECT_EQ(a["measurement/wrench"], a["plant/contact_force"]);  // no delay, noise or filter
  bool differs = false;
  for (std::size_t r = 0; r < b.rows(); ++r)
    for (int i = 0; i < 6; ++i) differs = differs || b["measurement/wrench"][r][i] != b["plant/contact_force"][r][i];
  EXPECT_TRUE(differs);
  // frame: tool, no delay: w = Rᵀ f at every row.
  for (std::size_t r = 0; r < c.rows(); ++r) {
    Eigen::Matrix3d R;
    for (int i = 0; i < 3; ++i)
      for (int k = 0; k < 3; ++k) R(i, k) = c["plant/tool_R"][r][3 * i + k];
    const Vector3d fb(c["plant/contact_force"][r][0], c["plant/contact_force"][r][1], c["plant/contact_force"][r][2]);
    const Vector3d ft = R.transpose() * fb;
    for (int i = 0; i < 3; ++i) ASSERT_NEAR(c["measurement/wrench"][r][i], ft(i), 1e-12 * (1 + fb.norm())) << r;
  }
}

TEST(ContactRun, ARunWithoutAnEnvironmentIsTheSameRunBitForBit) {
  // The press scenario without its environment and sensor is the plain tooled run of the PUMA.
  const std::vector<std::string> sets = {"duration=2", "expect={}"};
  Scenario with = load(kContact + "puma560_press.yaml", sets);
  Scenario without = with;
  without.environment.reset();
  without.ft_sensor.reset();
  testing::CaptureSink a, b;
  ASSERT_EQ(simulate(without, &a).status, Status::completed);
  ASSERT_EQ(simulate(with, &b).status, Status::completed);
  EXPECT_FALSE(a.has("plant/contact_force"));
  // Before the first touch the two runs agree bit for bit; after it they part.
  std::size_t first = b.rows();
  for (std::size_t r = 0; r < b.rows() && first == b.rows(); ++r)
    if (b["plant/in_contact"][r][0] > 0) first = r;
  ASSERT_GT(first, 0u);
  ASSERT_LT(first, b.rows());
  for (std::size_t r = 0; r + 1 < first; ++r) ASSERT_EQ(a["plant/q"][r], b["plant/q"][r]) << r;
  EXPECT_NE(a["plant/q"][b.rows() - 1], b["plant/q"][b.rows() - 1]);
}

}  // namespace
}  // namespace racsim::sim
