// The analysis layer against independent facts: the Jacobian of the loop's
// base-period map is the map's derivative (error of J·δ against two nonlinear
// runs is second order in δ) on every plant type; on a linear time-invariant
// loop (the mass-spring-damper under sampled PD with ZOH and a one-sample delay,
// solved here in closed form) the frozen-time eigenvalues and the Lyapunov
// exponents are the logs of the discrete loop's eigenvalues; the two-link arm's
// plant block equals its analytic Jacobian propagated through the stages of the
// integrator; noise is left out; bad windows are input errors.
#include <gtest/gtest.h>

#include <algorithm>
#include <complex>
#include <random>

#include <unsupported/Eigen/MatrixFunctions>

#include "racsim/analysis/analyze.h"
#include "racsim/analysis/linearize.h"
#include "racsim/core/error.h"
#include "racsim/io/scenario_yaml.h"
#include "racsim/model/rigid_arm.h"
#include "racsim/sim/plants.h"
#include "racsim/sweep/predict.h"

namespace racsim::analysis {
namespace {

std::string path(const char* rel) { return std::string(RACSIM_SOURCE_DIR) + "/" + rel; }

sim::Scenario load(const std::string& file, std::vector<std::string> sets = {}) {
  io::LoadOptions o;
  o.sets = std::move(sets);
  return io::load_scenario_file(file, o);
}

sim::Scenario msd_pd(double m, double d, double k, double K1, double lambda, double T, double duration) {
  const std::string text = "name: msd_pd\nduration: " + std::to_string(duration) +
                           "\nplant: {type: msd, m: " + std::to_string(m) + ", d: " + std::to_string(d) +
                           ", k: " + std::to_string(k) +
                           "}\ntrajectory:\n  - cos: [{b: 0.5, omega: 1}]\ncontroller:\n  scheme: pd\n  lambda: " +
                           std::to_string(lambda) + "\n  tasks:\n    feedback: {period: " + std::to_string(T) +
                           ", delay_samples: 1}\n  feedback: {K1: " + std::to_string(K1) +
                           "}\nintegrator: {method: rk45, step: 0.0005}\nlogging: {period: 0.01}\n";
  return io::load_scenario_text(text, "<test>");
}

// The closed loop of the mass-spring-damper under u_k = -K1 (y'_k + lambda y_k), applied one
// sample later and held: z = (y, y', u_{k-1}), z_{k+1} = A z_k, with the exact ZOH (Phi, Gamma).
Eigen::Matrix3d msd_pd_loop(double m, double d, double k, double K1, double lambda, double T) {
  Eigen::Matrix2d Ac;
  Ac << 0, 1, -k / m, -d / m;
  Eigen::Matrix3d aug = Eigen::Matrix3d::Zero();  // exp([[A, B], [0, 0]] T) = [[Phi, Gamma], [0, 1]]
  aug.topLeftCorner<2, 2>() = Ac * T;
  aug(1, 2) = T / m;
  const Eigen::Matrix3d E = aug.exp();
  Eigen::Matrix3d L = Eigen::Matrix3d::Zero();
  L.topLeftCorner<2, 2>() = E.topLeftCorner<2, 2>();
  L.block<2, 1>(0, 2) = E.block<2, 1>(0, 2);
  L(2, 0) = -K1 * lambda;
  L(2, 1) = -K1;
  return L;
}

std::vector<double> sorted_moduli(const Eigen::VectorXcd& ev) {
  std::vector<double> v;
  for (int i = 0; i < ev.size(); ++i) v.push_back(std::abs(ev(i)));
  std::sort(v.rbegin(), v.rend());
  return v;
}

// |F(x + s d) - F(x) - J s d| for s and s/2: the ratio is ~4 when J is F's derivative.
void expect_second_order(const sim::Scenario& s, double t, double s0) {
  Linearization lin(s);
  ASSERT_TRUE(lin.skip(sim::ticks(t, s.integrator.step) / lin.base() * lin.base()));
  const Eigen::VectorXd x = lin.state();
  std::mt19937_64 rng(7);
  std::normal_distribution<double> g;
  Eigen::VectorXd dir(x.size());
  const Eigen::VectorXd sigma = lin.scales(x);
  for (int i = 0; i < x.size(); ++i) dir(i) = g(rng) * sigma(i);
  const Eigen::VectorXd f0 = lin.propagate(Eigen::VectorXd::Zero(x.size()));
  Eigen::MatrixXd J;
  // J at the same state: a copy of the linearization (step() advances it).
  Linearization lin2(s);
  ASSERT_TRUE(lin2.skip(lin.now()));
  lin2.step(J);
  double err[2];
  for (int i = 0; i < 2; ++i) {
    const double sc = s0 / (1 << i);
    const Eigen::VectorXd f1 = lin.propagate(sc * dir);
    err[i] = (f1 - f0 - J * (sc * dir)).norm();
    if (i == 0) {
      EXPECT_LT(err[0], 1e-2 * (J * (sc * dir)).norm()) << s.name;
    }
  }
  // Second order: halving the step quarters the error (allow 3..5.5, or both at round-off).
  if (err[0] > 1e-9 * (J * dir).norm() * s0) {
    EXPECT_GT(err[0] / err[1], 3.0) << s.name << " errors " << err[0] << ", " << err[1];
    EXPECT_LT(err[0] / err[1], 5.5) << s.name << " errors " << err[0] << ", " << err[1];
  } else {
    EXPECT_LT(err[1], 1e-9 * (J * dir).norm() * s0) << s.name;
  }
}

// Every state the loop carries is in its state vector: a loop started elsewhere (initial q off
// by 0.01 rad), brought to the same tick and set to the nominal's state by set() alone, takes
// the nominal's next base period to round-off. A state left out of visit_state keeps the
// other start's value and shows here.
void expect_state_is_complete(const sim::Scenario& s, double t) {
  auto a = sim::make_loop(s);
  sim::Scenario off = s;
  for (auto& q : *off.initial.q) q += 0.01;
  auto b = sim::make_loop(off);
  const long n = sim::ticks(t, s.integrator.step) / 10 * 10;
  ASSERT_TRUE(a->advance(0, n, true)) << s.name;
  b->advance(0, n, false);
  Eigen::VectorXd xa(a->size()), xb(a->size());
  a->get(xa.data());
  b->get(xb.data());
  ASSERT_GT((xa - xb).norm(), 1e-6) << s.name << ": the other start left no trace";
  b->set(xa.data());
  a->advance(n, 10, false);
  b->advance(n, 10, false);
  a->get(xa.data());
  b->get(xb.data());
  EXPECT_LT((xa - xb).cwiseAbs().maxCoeff(), 1e-9 * (1 + xa.cwiseAbs().maxCoeff())) << s.name;
}

TEST(Linearization, TheStateVectorIsTheWholeStateOnEveryPlantKind) {
  expect_state_is_complete(load(path("scenarios/thesis/ch3_slotine_single_zero.yaml")), 1.0);
  expect_state_is_complete(load(path("scenarios/thesis/ch4_present_P50.yaml")), 2.5);
  expect_state_is_complete(load(path("scenarios/thesis/ch3_two_norm_dual_zero_P5_rhofb.yaml"), {"duration=1.5"}), 1.0);
  expect_state_is_complete(load(path("scenarios/thesis/ch6_case_a_tuned.yaml"), {"duration=1"}), 0.5);
  expect_state_is_complete(load(path("scenarios/thesis/ch2_mrac_acceleration.yaml"), {"duration=2", "metrics.settle_time=1"}), 1.0);
  expect_state_is_complete(load(path("scenarios/thesis/ch2_str.yaml")), 1.0);
  expect_state_is_complete(load(path("scenarios/analysis/msd_pd_delay.yaml")), 1.0);
  expect_state_is_complete(load(path("scenarios/serial/puma560_slotine_li.yaml"), {"duration=0.5"}), 0.2);
  expect_state_is_complete(load(path("scenarios/serial/two_link_flexible.yaml"), {"duration=0.5"}), 0.2);
  // The F/T sensor's filter, delay line and held delivery, at a period of its own (4 ms, twice the
  // controller's: the loop's hyperperiod is its).
  expect_state_is_complete(load(path("scenarios/contact/slider_force_loop.yaml"),
                                {"ft_sensor={period: 0.004, delay_samples: 1, cutoff: 40}", "duration=0.5"}),
                           0.2);
}

TEST(Linearization, SecondOrderOnEveryPlantKind) {
  expect_second_order(load(path("scenarios/thesis/ch3_slotine_single_zero.yaml")), 1.0, 1e-3);     // rigid2
  expect_second_order(load(path("scenarios/thesis/ch4_present_P50.yaml")), 2.5, 1e-3);             // rigid2, dual timing, after the mass step
  expect_second_order(load(path("scenarios/thesis/ch6_case_a_tuned.yaml"), {"duration=1"}), 0.5, 1e-4);  // flexible2
  expect_second_order(load(path("scenarios/thesis/ch2_mrac_acceleration.yaml"), {"duration=2", "metrics.settle_time=1"}), 1.0,
                      1e-3);  // msd, mrac
  expect_second_order(load(path("scenarios/thesis/ch2_str.yaml")), 1.0, 1e-6);  // msd, str (a3 ~ 5e-5: strongly curved)
  expect_second_order(load(path("scenarios/serial/puma560_slotine_li.yaml"), {"duration=0.5"}), 0.2, 1e-3);  // serial
  expect_second_order(load(path("scenarios/serial/two_link_flexible.yaml"), {"duration=0.5"}), 0.2, 1e-4);  // flexible_serial
}

// Differences along directions (the large loops' way to Φ Q) equal the Jacobian times them:
// over one hyperperiod, against the product of its base periods' whole Jacobians.
void expect_directional_is_j_times_v(const sim::Scenario& s, double t) {
  Linearization lin(s), whole(s);
  const long n0 = sim::ticks(t, s.integrator.step) / lin.hyper() * lin.hyper();
  ASSERT_TRUE(lin.skip(n0));
  ASSERT_TRUE(whole.skip(n0));
  const Eigen::VectorXd x = lin.state();
  std::mt19937_64 rng(11);
  std::normal_distribution<double> g;
  const int n = lin.size();
  Eigen::MatrixXd V(n, 3);
  const Eigen::VectorXd sigma = lin.scales(x);
  for (int j = 0; j < V.cols(); ++j)
    for (int i = 0; i < n; ++i) V(i, j) = g(rng) * sigma(i);
  Eigen::MatrixXd PV, J, Phi = Eigen::MatrixXd::Identity(n, n);
  lin.directional(V, lin.hyper(), PV);
  for (long d = 0; d < lin.hyper(); d += lin.base()) {
    ASSERT_TRUE(whole.step(J));
    Phi = J * Phi;
  }
  const Eigen::MatrixXd ref = Phi * V;
  // Both sides carry the central differences' truncation error (O(δ²) of the map's curvature:
  // the arm's torques are strongly curved in the estimates), one over the hyperperiod, one per base period.
  EXPECT_LT((PV - ref).norm(), 1e-4 * ref.norm()) << s.name;
  EXPECT_EQ(lin.now(), n0) << "directional() must leave the nominal where it was";
  EXPECT_EQ(lin.kinks() + whole.kinks(), 0) << s.name << ": a smooth instant, no jump taken";
}

TEST(Linearization, DirectionalDifferencesAreTheJacobianTimesTheDirections) {
  expect_directional_is_j_times_v(load(path("scenarios/thesis/ch3_slotine_single_zero.yaml")), 1.0);
  expect_directional_is_j_times_v(load(path("scenarios/thesis/ch4_present_P50.yaml")), 2.5);  // dual timing: H = 5 base
  expect_directional_is_j_times_v(load(path("scenarios/thesis/ch6_case_a_tuned.yaml"), {"duration=1"}), 0.5);
  expect_directional_is_j_times_v(load(path("scenarios/serial/puma560_slotine_li.yaml"), {"duration=0.5"}), 0.2);
  expect_directional_is_j_times_v(load(path("scenarios/serial/puma560_robust.yaml"), {"duration=0.5"}), 0.2);
}

// The closed-form two-link arm's ∂f/∂x, by hand from (3.6.1)-(3.6.3) (no Coulomb term):
// f = (q', M⁻¹ b), b = u − C q' − D q' − g, M and g as model/rigid_arm.h.
Eigen::Matrix4d two_link_dfdx(const model::ArmX& x, const Eigen::Vector4d& s, const Eigen::Vector2d& u) {
  const double q1 = s(0), q2 = s(1), w1 = s(2), w2 = s(3);
  const double c1 = std::cos(q1), s1 = std::sin(q1), c2 = std::cos(q2), s2 = std::sin(q2), s12 = std::sin(q1 + q2),
               c12 = std::cos(q1 + q2);
  Eigen::Matrix2d M, dM2;
  M << x(0) + 2 * x(1) * c2 + x(2), x(0) + x(1) * c2, x(0) + x(1) * c2, x(0);
  dM2 << -2 * x(1) * s2, -x(1) * s2, -x(1) * s2, 0;
  const double h = x(1) * s2;
  const Eigen::Vector2d b(u(0) + h * (2 * w1 * w2 + w2 * w2) - x(3) * w1 - x(5) * c12 - x(6) * c1,
                          u(1) - h * w1 * w1 - x(4) * w2 - x(5) * c12);
  const Eigen::Matrix2d Mi = M.inverse();
  const Eigen::Vector2d acc = Mi * b;
  Eigen::Vector2d db_q1(x(5) * s12 + x(6) * s1, x(5) * s12);
  Eigen::Vector2d db_q2(x(1) * c2 * (2 * w1 * w2 + w2 * w2) + x(5) * s12, -x(1) * c2 * w1 * w1 + x(5) * s12);
  Eigen::Vector2d db_w1(2 * h * w2 - x(3), -2 * h * w1), db_w2(2 * h * (w1 + w2), -x(4));
  Eigen::Matrix4d A = Eigen::Matrix4d::Zero();
  A(0, 2) = A(1, 3) = 1;
  A.block<2, 1>(2, 0) = Mi * db_q1;
  A.block<2, 1>(2, 1) = Mi * (db_q2 - dM2 * acc);
  A.block<2, 1>(2, 2) = Mi * db_w1;
  A.block<2, 1>(2, 3) = Mi * db_w2;
  return A;
}

TEST(Linearization, TwoLinkPlantBlockIsItsAnalyticJacobianThroughTheIntegrator) {
  // Over one base period the held input does not depend on the plant state (one-sample
  // delay): the plant block of J is the Dormand-Prince steps' derivative, each
  // I + h Σ b_i dK_i with dK_i = A(X_i)(I + h Σ_j a_ij dK_j) at the stages X_i, A analytic.
  const auto s = load(path("scenarios/thesis/ch3_slotine_single_zero.yaml"));
  const model::RigidArm arm(s.plant, s.disturbance);
  ASSERT_EQ(arm.friction(Eigen::Vector2d(0.3, -0.2)), Eigen::Vector2d(arm.x()(3) * 0.3, arm.x()(4) * -0.2));
  Linearization lin(s);
  ASSERT_TRUE(lin.skip(lin.base() * 500));  // t = 1 s
  const Eigen::VectorXd x = lin.state();
  Eigen::Vector2d u = Eigen::Vector2d::Zero();  // the outputs waiting one sample: held from this instant
  for (const auto& e : lin.layout())
    if (e.owner.rfind("delay/", 0) == 0 && e.field == "u_k-1") u += x.segment(e.offset, 2);
  Eigen::MatrixXd J;
  lin.step(J);
  // Dormand & Prince (1980), the 5th-order weights.
  const double a[7][6] = {{0},
                          {1.0 / 5},
                          {3.0 / 40, 9.0 / 40},
                          {44.0 / 45, -56.0 / 15, 32.0 / 9},
                          {19372.0 / 6561, -25360.0 / 2187, 64448.0 / 6561, -212.0 / 729},
                          {9017.0 / 3168, -355.0 / 33, 46732.0 / 5247, 49.0 / 176, -5103.0 / 18656},
                          {35.0 / 384, 0, 500.0 / 1113, 125.0 / 192, -2187.0 / 6784, 11.0 / 84}};
  const double c[7] = {0, 1.0 / 5, 3.0 / 10, 4.0 / 5, 8.0 / 9, 1, 1};
  const double h = s.integrator.step;
  Eigen::Vector4d xs = x.head<4>();
  Eigen::Matrix4d P = Eigen::Matrix4d::Identity();
  const double t0 = static_cast<double>(lin.now() - lin.base()) * h;
  for (long step = 0; step < lin.base(); ++step) {
    const double t = t0 + static_cast<double>(step) * h;
    Eigen::Vector4d k[6];
    Eigen::Matrix4d dk[6];
    for (int i = 0; i < 6; ++i) {
      Eigen::Vector4d Xi = xs;
      Eigen::Matrix4d dXi = Eigen::Matrix4d::Identity();
      for (int j = 0; j < i; ++j) Xi += h * a[i][j] * k[j], dXi += h * a[i][j] * dk[j];
      k[i] = arm.derivatives(t + c[i] * h, Xi, u);
      dk[i] = two_link_dfdx(arm.x(), Xi, u) * dXi;
    }
    Eigen::Matrix4d step_J = Eigen::Matrix4d::Identity();
    for (int i = 0; i < 6; ++i) xs += h * a[6][i] * k[i], step_J += h * a[6][i] * dk[i];
    P = step_J * P;
  }
  const Eigen::Matrix4d Jp = J.topLeftCorner<4, 4>();
  EXPECT_LT((Jp - P).cwiseAbs().maxCoeff(), 1e-7 * P.cwiseAbs().maxCoeff()) << "J =\n" << Jp << "\nanalytic\n" << P;
  // And the plant state the loop reached is the stepped one (the same held input).
  EXPECT_LT((lin.state().head<4>() - xs).cwiseAbs().maxCoeff(), 1e-12);
}

TEST(Linearization, LinearLoopIsExact) {
  // Linear: F is affine, so J δ is F(x + δ) - F(x) to round-off.
  const auto s = msd_pd(1, 0.5, 2, 20, 5, 0.01, 1);
  Linearization lin(s);
  ASSERT_TRUE(lin.skip(lin.base() * 10));
  Eigen::MatrixXd J;
  Linearization copy(s);
  ASSERT_TRUE(copy.skip(lin.now()));
  copy.step(J);
  const Eigen::VectorXd d = Eigen::VectorXd::LinSpaced(lin.size(), 0.3, 1.1);
  const Eigen::VectorXd f0 = lin.propagate(Eigen::VectorXd::Zero(lin.size())), f1 = lin.propagate(d);
  EXPECT_LT((f1 - f0 - J * d).norm(), 1e-9 * (J * d).norm());
}

TEST(Linearization, LtiJacobianIsTheClosedFormLoop) {
  // State (y, y', held u, u_{k-1} waiting in the delay line); at each sample the held input
  // becomes u_{k-1} and the new output waits: the closed form's z with the held slot added.
  const double m = 1, d = 0.5, k = 2, K1 = 20, lambda = 5, T = 0.01;
  const auto s = msd_pd(m, d, k, K1, lambda, T, 1);
  Linearization lin(s);
  ASSERT_EQ(lin.size(), 4);
  ASSERT_TRUE(lin.skip(lin.base() * 7));
  Eigen::MatrixXd J;
  lin.step(J);
  const Eigen::Matrix3d L = msd_pd_loop(m, d, k, K1, lambda, T);
  Eigen::Matrix4d E = Eigen::Matrix4d::Zero();
  E.topLeftCorner<2, 2>() = L.topLeftCorner<2, 2>();
  E.block<2, 1>(0, 3) = L.block<2, 1>(0, 2);
  E(2, 3) = 1;  // held <- u_{k-1}
  E(3, 0) = L(2, 0);
  E(3, 1) = L(2, 1);
  EXPECT_LT((J - E).cwiseAbs().maxCoeff(), 1e-9 * E.cwiseAbs().maxCoeff()) << "J =\n" << J << "\nexpected\n" << E;
}

TEST(Analysis, LtiLoopExponentsAreLogsOfItsEigenvalues) {
  const double m = 1, d = 0.5, k = 2, K1 = 20, lambda = 5, T = 0.01;
  const double window = 200;
  const auto s = msd_pd(m, d, k, K1, lambda, T, window);
  AnalyzeOptions opt;
  const Analysis a = analyze(s, opt);
  const Eigen::Matrix3d L = msd_pd_loop(m, d, k, K1, lambda, T);
  const auto mu = sorted_moduli(L.eigenvalues());
  // The eigenvalue's condition number: a Jacobian error E moves it by up to kappa |E|.
  Eigen::EigenSolver<Eigen::Matrix3d> es(L);
  const Eigen::Matrix3cd V = es.eigenvectors(), W = V.inverse();
  double kappa = 0;
  for (int i = 0; i < 3; ++i) kappa = std::max(kappa, V.col(i).norm() * W.row(i).norm());
  const double tol = 10 * kappa * 1e-9 * L.cwiseAbs().maxCoeff();
  ASSERT_LT(tol, 1e-3);
  // Frozen time: every hyperperiod after the first sample's start-up has rho = |mu_1|, within
  // what J's error (1e-9 of its largest entry: LtiJacobianIsTheClosedFormLoop) can move it.
  ASSERT_GT(a.frozen.size(), 10u);
  for (std::size_t i = 2; i < a.frozen.size(); ++i) ASSERT_NEAR(a.frozen[i].rho, mu[0], tol) << a.frozen[i].t;
  // Lyapunov: the finite exponents are ln|mu_i| / T, to the finite window's bias: Benettin's
  // iteration starts from the identity, which the eigenvectors' skew (cond V) turns into an
  // error of up to ln(cond V) / window in each exponent.
  const double bias = std::log(V.norm() * W.norm()) / window;
  ASSERT_LT(bias, 0.05);
  std::vector<double> finite;
  for (const auto& e : a.exponents)
    if (std::isfinite(e.value)) finite.push_back(e.value);
  ASSERT_EQ(finite.size(), 3u);  // the loop's three; the held output, overwritten every sample, is −inf
  // The third, 20 times faster than the first, converges more slowly in Benettin's
  // iteration: to 2e-3 of itself (0.135 1/s of 134.8 over the 200 s).
  for (std::size_t i = 0; i < 3; ++i)
    EXPECT_NEAR(finite[i], std::log(mu[i]) / T, std::max(bias, 2e-3 * std::abs(std::log(mu[i]) / T))) << i;
  EXPECT_NEAR(a.largest_non_neutral, std::log(mu[0]) / T, bias);
  EXPECT_TRUE(a.stable());
  EXPECT_EQ(a.neutral, 0);
}

TEST(Analysis, FewerExponentsByDirectionalDifferencesAreThoseOfTheWholeMaps) {
  // Benettin's first k columns do not depend on the others: the k largest exponents taken from
  // Φ Q alone (directional differences over each hyperperiod) are those of the whole maps, to
  // the differences' accuracy. Dual timing (the hyperperiod is 5 base periods) and a rest start.
  const auto s = load(path("scenarios/thesis/ch4_present_P50.yaml"), {"duration=3"});
  AnalyzeOptions opt;
  opt.frozen = false;
  opt.exponents = 6;
  const Analysis fast = analyze(s, opt);
  opt.directional = false;
  const Analysis whole = analyze(s, opt);
  ASSERT_EQ(fast.exponents.size(), 6u);
  ASSERT_GT(fast.states, 6);
  for (std::size_t j = 0; j < 6; ++j)
    EXPECT_NEAR(fast.exponents[j].value, whole.exponents[j].value, 1e-3 * (1 + std::abs(whole.exponents[j].value))) << j;
  EXPECT_LT(fast.plant_steps * 3, whole.plant_steps);  // 2 k hyperperiod runs against 2 n_x base periods per base period
  EXPECT_GT(fast.from, 0.0);  // the window starts where the loop is closed, not at the rest start
}

// The frozen ρ of the one-hyperperiod window at t and its two neighbours'.
struct Neighbours {
  Analysis at, before, after;
};
Neighbours around(const sim::Scenario& s, double t, double H, AnalyzeOptions::Differences d = AnalyzeOptions::Differences::central) {
  auto one = [&](double t0, AnalyzeOptions::Differences diff) {
    AnalyzeOptions opt;
    opt.from = t0;
    opt.to = t0 + H;
    opt.differences = diff;
    return analyze(s, opt);
  };
  return {one(t, d), one(t - H, AnalyzeOptions::Differences::central), one(t + H, AnalyzeOptions::Differences::central)};
}

// ρ within `tol` of both neighbours' (the loop changes little in one hyperperiod).
void expect_with_neighbours(const Neighbours& n, double tol, const char* what) {
  ASSERT_EQ(n.at.frozen.size(), 1u) << what;
  EXPECT_NEAR(n.at.rho_max, n.before.rho_max, tol) << what;
  EXPECT_NEAR(n.at.rho_max, n.after.rho_max, tol) << what;
}

TEST(Analysis, AJumpOfTheSimulatedMapIsFoundAndSteppedAround) {
  // The PUMA's drives have Coulomb friction; where a joint reverses inside a fixed integrator
  // step, the map jumps with the sign of q' at a stage. Forward differences across the jump see
  // jump / ε: a frozen ρ far from its neighbours'. Central differences compare their one-sided
  // quotients, find the jump, take each side again at ε/2 and keep the side that agrees with
  // itself: ρ then lies with its neighbours' (which have q2' near 0 too, and jumps of their own).
  // Where a stage falls against the reversal is a matter of round-off: the scenarios as shipped.
  const auto sl = load(path("scenarios/serial/puma560_slotine_li.yaml"));
  const Neighbours naive = around(sl, 7.851, 0.001, AnalyzeOptions::Differences::forward);
  EXPECT_GT(naive.at.frozen.at(0).rho, 1.5);  // the jump is there
  const Neighbours checked = around(sl, 7.851, 0.001);
  EXPECT_GE(checked.at.kinked_maps, 1);
  EXPECT_LT(checked.at.rho_max, 1.0);
  expect_with_neighbours(checked, 2e-3, "Slotine-Li, 7.851 s");
  // The chapter 4 scheme at t = 2.105 s, just after the payload step: the first jump test took
  // the smaller-norm side and found rho = 7.4 between neighbours at 0.9993 (a side that crossed
  // the jump with the jump's vector against the column was the smaller one).
  // (duration=3: the normalized adaptation gains average the regressor over the run's reference,
  // so the duration is part of the controller.)
  const auto rb = load(path("scenarios/serial/puma560_robust.yaml"), {"duration=3", "controller.adaptation.P=5"});
  const Neighbours robust = around(rb, 2.105, 0.005);
  EXPECT_GE(robust.at.kinked_maps, 1);
  EXPECT_LT(robust.at.rho_max, 1.0);
  expect_with_neighbours(robust, 2e-3, "robust, 2.105 s");
  AnalyzeOptions smooth;  // away from reversals no column is taken for a jump
  smooth.from = 3.0;
  smooth.to = 3.001;
  EXPECT_EQ(analyze(sl, smooth).kinked_maps, 0);
}

TEST(Analysis, UnstableLtiLoopHasAPositiveExponent) {
  // A gain far past the one-sample-delay limit: the loop diverges and the analysis says why.
  const double m = 1, d = 0.5, k = 2, K1 = 400, lambda = 5, T = 0.01;
  const auto s = msd_pd(m, d, k, K1, lambda, T, 2);
  const Analysis a = analyze(s, AnalyzeOptions{});
  const auto mu = sorted_moduli(msd_pd_loop(m, d, k, K1, lambda, T).eigenvalues());
  ASSERT_GT(mu[0], 1.0);
  EXPECT_FALSE(a.stable());
  EXPECT_GT(a.largest_non_neutral, 0.0);
  EXPECT_NEAR(a.frozen.at(3).rho, mu[0], 1e-6 * mu[0]);
}

TEST(Analysis, NoiseIsLeftOutAndSaid) {
  auto s = load(path("scenarios/thesis/ch5_pd_noise.yaml"), {"duration=0.5"});
  const Analysis a = analyze(s, AnalyzeOptions{});
  EXPECT_TRUE(a.noise_removed);
  auto quiet = load(path("scenarios/thesis/ch5_pd.yaml"), {"duration=0.5"});
  const Analysis b = analyze(quiet, AnalyzeOptions{});
  EXPECT_FALSE(b.noise_removed);
  // Along the same noise-free run: the same exponents.
  ASSERT_EQ(a.exponents.size(), b.exponents.size());
  for (std::size_t i = 0; i < a.exponents.size(); ++i)
    if (std::isfinite(b.exponents[i].value)) {
      EXPECT_DOUBLE_EQ(a.exponents[i].value, b.exponents[i].value);
    }
}

TEST(Analysis, BadWindowsAreInputErrors) {
  const auto s = msd_pd(1, 0.5, 2, 20, 5, 0.01, 1);
  AnalyzeOptions o;
  o.from = 2;
  EXPECT_THROW(analyze(s, o), InputError);
  o.from = 0.5;
  o.to = 0.5;
  EXPECT_THROW(analyze(s, o), InputError);
  o.to = 0.505;  // less than a hyperperiod (10 ms) once rounded to it
  EXPECT_THROW(analyze(s, o), InputError);
  o.from.reset();
  o.to.reset();
  o.period = 0.015;  // not a multiple of the hyperperiod
  EXPECT_THROW(analyze(s, o), InputError);
}

TEST(Analysis, FloquetMultipliersOfAnLtiLoopAreItsEigenvaluesToThePeriod) {
  const double m = 1, d = 0.5, k = 2, K1 = 20, lambda = 5, T = 0.01;
  const auto s = msd_pd(m, d, k, K1, lambda, T, 2);
  AnalyzeOptions o;
  o.from = 0.1;
  o.period = 0.05;  // 5 samples
  const Analysis a = analyze(s, o);
  const auto mu = sorted_moduli(msd_pd_loop(m, d, k, K1, lambda, T).eigenvalues());
  ASSERT_FALSE(a.floquet.empty());
  EXPECT_NEAR(std::abs(a.floquet[0].value), std::pow(mu[0], 5), 1e-7);
  EXPECT_NEAR(std::abs(a.floquet[1].value), std::pow(mu[1], 5), 1e-7);
}

double spectral_radius(const Eigen::Matrix3d& L) { return sorted_moduli(L.eigenvalues())[0]; }

TEST(Predict, DoubleIntegratorCriticalGainUnderOneSampleDelay) {
  // m q'' = u, u_k = K1 (e'_k + lambda e_k) applied one sample late and held: the loop is
  // z_{k+1} = L(K1) z_k (closed form), stable while rho(L) < 1. The critical K1 by bisection
  // on the closed form, to round-off.
  const double lambda = 5, T = 0.01;
  double lo = 1, hi = 1e4;
  ASSERT_LT(spectral_radius(msd_pd_loop(1, 0, 0, lo, lambda, T)), 1.0);
  ASSERT_GT(spectral_radius(msd_pd_loop(1, 0, 0, hi, lambda, T)), 1.0);
  while (hi - lo > 1e-13 * hi) {
    const double mid = 0.5 * (lo + hi);
    (spectral_radius(msd_pd_loop(1, 0, 0, mid, lambda, T)) < 1 ? lo : hi) = mid;
  }
  const double analytic = 0.5 * (lo + hi);
  // racsim bound --predict frozen on the scenario.
  const sim::Scenario base = msd_pd(1, 0, 0, 10, lambda, T, 0.2);
  sweep::BoundSpec b;
  b.sweep.scenario_text = io::to_yaml(base);
  b.sweep.source = "<test>";
  b.params = {"controller.feedback.K1"};
  b.lo = 10;
  b.hi = 1000;
  b.rtol = 1e-10;
  const auto rows = sweep::predict_bounds(b, sweep::PredictCriterion::frozen, AnalyzeOptions{}, 1);
  ASSERT_EQ(rows.size(), 1u);
  EXPECT_NEAR(rows[0].critical, analytic, 1e-6 * analytic) << "analytic " << analytic;
  EXPECT_GT(rows[0].margin_lo, 0);
  EXPECT_LT(rows[0].margin_hi, 0);
  // The Lyapunov criterion finds the same crossing over a 20-s window, to its bias (above).
  b.sweep.sets = {"duration=20"};
  b.rtol = 1e-4;
  const auto ly = sweep::predict_bounds(b, sweep::PredictCriterion::lyapunov, AnalyzeOptions{}, 1);
  EXPECT_NEAR(ly[0].critical, analytic, 0.05 * analytic) << ly[0].note;
}

}  // namespace
}  // namespace racsim::analysis
