// Chapter 2: RLS identifies an exact ARMA model; the Lyapunov solver; MRAC
// design (ii) never reads the acceleration; the STR's closed-loop poles.
#include <gtest/gtest.h>

#include <complex>
#include <random>

#include "racsim/control/lyapunov.h"
#include "racsim/control/siso.h"
#include "racsim/model/msd.h"

namespace racsim::control {
namespace {

TEST(Rls, NoiseFreeArmaDataGivesTheExactZohCoefficients) {
  // Data from the exact ZOH equivalent of m = 1, d = 0.5, k = 2 at T = 0.1 s, random input.
  const auto a = model::zoh_arma(1.0, 0.5, 2.0, 0.1);
  std::mt19937 rng(1);
  std::uniform_real_distribution<double> U(-1, 1);
  RecursiveLeastSquares rls(Eigen::Vector4d::Zero(), Eigen::Vector4d::Constant(1e8));
  double y1 = 0, y2 = 0, u1 = 0, u2 = 0;
  for (int i = 0; i < 400; ++i) {
    const double y = a[0] * y1 + a[1] * y2 + a[2] * u1 + a[3] * u2;
    rls.update(Eigen::Vector4d(y1, y2, u1, u2), y);
    y2 = y1, y1 = y, u2 = u1, u1 = U(rng);
  }
  // The regressor's columns y_{i−1}, y_{i−2} are nearly collinear (cond ~1e4) and the covariance
  // form squares that: 1e-6 relative is the precision double arithmetic allows (measured 1.5e-7).
  for (int j = 0; j < 4; ++j) EXPECT_NEAR(rls.theta()(j), a[j], 1e-6 * std::abs(a[j])) << j;
}

TEST(ZohArma, MatchesTheClosedFormOfAnUndampedOscillator) {
  // m = 1, d = 0, k = w²: Φ = [[c, s/w], [−w s, c]], Γ = [(1 − c)/w², s/w] (c = cos wT, s = sin wT).
  const double w = 3, T = 0.05, c = std::cos(w * T), s = std::sin(w * T);
  const auto a = model::zoh_arma(1.0, 0.0, w * w, T);
  EXPECT_NEAR(a[0], 2 * c, 1e-14);
  EXPECT_NEAR(a[1], -1.0, 1e-14);
  EXPECT_NEAR(a[2], (1 - c) / (w * w), 1e-15);
  EXPECT_NEAR(a[3], c * (1 - c) / (w * w) + (s / w) * (s / w) - 2 * c * (1 - c) / (w * w), 1e-15);
}

TEST(Lyapunov, SolvesTheEquationTo1e12) {
  std::mt19937 rng(3);
  std::normal_distribution<double> N(0, 1);
  for (int n : {2, 3, 4}) {
    for (int trial = 0; trial < 20; ++trial) {
      Eigen::MatrixXd A(n, n);
      for (int i = 0; i < n * n; ++i) A.data()[i] = N(rng);
      A -= (A.eigenvalues().real().maxCoeff() + 0.5) * Eigen::MatrixXd::Identity(n, n);  // Hurwitz
      Eigen::MatrixXd R(n, n);
      for (int i = 0; i < n * n; ++i) R.data()[i] = N(rng);
      const Eigen::MatrixXd Q = R * R.transpose() + Eigen::MatrixXd::Identity(n, n);
      const Eigen::MatrixXd P = solve_lyapunov(A, Q);
      EXPECT_LT((A.transpose() * P + P * A + Q).cwiseAbs().maxCoeff(), 1e-12 * (1 + P.cwiseAbs().maxCoeff()));
      EXPECT_LT((P - P.transpose()).cwiseAbs().maxCoeff(), 1e-14 * (1 + P.cwiseAbs().maxCoeff()));
      EXPECT_GT(Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd>(P).eigenvalues().minCoeff(), 0);
    }
  }
}

TEST(Mrac, AuxiliaryDesignUsesNoAcceleration) {
  SisoSample s;
  s.y = 0.3, s.yd = -0.2, s.r = 0.5, s.rd = 0.1, s.rdd = -1;
  for (const bool accel : {false, true}) {
    MracLyapunov a(accel, 0.3, 6, 12, Eigen::Matrix2d::Identity(), Eigen::Vector3d::Constant(200),
                   Eigen::Vector3d(0.1, 0.2, 0.3), 0.001);
    MracLyapunov b = a;
    SisoSample s2 = s;
    s.ydd = 0;
    s2.ydd = 1e6;
    const double ua = a.update(s), ub = b.update(s2);
    if (accel) EXPECT_NE(ua, ub);  // design (i) reads y''
    else EXPECT_EQ(ua, ub);        // design (ii) never does
  }
}

TEST(Mrac, PIsTheLyapunovSolutionOfTheErrorDynamics) {
  MracLyapunov m(false, 0.3, 6, 12, Eigen::Vector2d(1, 2).asDiagonal(), Eigen::Vector3d::Ones(), Eigen::Vector3d::Zero(),
                 0.001);
  Eigen::Matrix2d A;
  A << 0, 1, -12 / 0.3, -6 / 0.3;
  EXPECT_LT((A.transpose() * m.P() + m.P() * A + Eigen::Matrix2d(Eigen::Vector2d(1, 2).asDiagonal())).cwiseAbs().maxCoeff(),
            1e-12);
}

TEST(Str, ClosedLoopPolesMoveFromTheZeroOfBToThePlantPoles) {
  const auto a = model::zoh_arma(1.0, 0.5, 2.0, 0.01);
  const Eigen::Vector4d th(a[0], a[1], a[2], a[3]);
  // λ = 0: (2.2.24) is b(q⁻¹) y = b r: the poles are the zero of b, −α4/α3 (and 0).
  const auto p0 = SelfTuningRegulator::closed_loop_poles(th, 0.0);
  const double zb = -a[3] / a[2];
  EXPECT_TRUE(std::abs(p0[0] - zb) < 1e-9 || std::abs(p0[2] - zb) < 1e-9);
  // λ → ∞: the open-loop poles, roots of z² − α1 z − α2.
  const auto pinf = SelfTuningRegulator::closed_loop_poles(th, 1e6);
  const std::complex<double> z1(pinf[0], pinf[1]);
  EXPECT_LT(std::abs(z1 * z1 - a[0] * z1 - a[1]), 1e-6);
  // Every pole returned solves its polynomial.
  for (const double lam : {1e-10, 1e-9, 1e-8}) {
    const auto p = SelfTuningRegulator::closed_loop_poles(th, lam);
    const double A = a[2] + lam / a[2], B = a[3] - lam * a[0] / a[2], C = -lam * a[1] / a[2];
    for (int k : {0, 2}) {
      const std::complex<double> z(p[k], p[k + 1]);
      EXPECT_LT(std::abs(A * z * z + B * z + C), 1e-12 * (std::abs(A) + std::abs(B) + std::abs(C)));
    }
  }
}

}  // namespace
}  // namespace racsim::control
