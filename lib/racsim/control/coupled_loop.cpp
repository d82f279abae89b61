#include "racsim/control/coupled_loop.h"

#include <cmath>
#include <numeric>

#include <Eigen/Dense>
#include <unsupported/Eigen/MatrixFunctions>

namespace racsim::control {

double CoupledLoopReport::rate() const { return std::log(spectral_radius) / hyperperiod; }

namespace {

using Mat8 = Eigen::Matrix<double, 8, 8>;
using Mat82 = Eigen::Matrix<double, 8, 2>;

// Exact ZOH sampling of x' = A x + B u over h: exp([[A, B], [0, 0]] h).
void sample_plant(const CoupledLoopModel& m, Mat8* Phi, Mat82* Gam) {
  // x = (ql, qa, ql', qa').
  const Mat2 Minv = m.M0.inverse();
  const Vec2 invN = m.N.cwiseInverse();
  Eigen::Matrix<double, 10, 10> F = Eigen::Matrix<double, 10, 10>::Zero();
  F.block<2, 2>(0, 4).setIdentity();
  F.block<2, 2>(2, 6).setIdentity();
  // Spring torque Kc v = Kc N⁻¹ qa − Kc ql.
  const Mat2 dv_dql = -Mat2::Identity(), dv_dqa = invN.asDiagonal();
  const Mat2 Kc = m.Kc.asDiagonal();
  F.block<2, 2>(4, 0) = Minv * (Kc * dv_dql - m.G);
  F.block<2, 2>(4, 2) = Minv * Kc * dv_dqa;
  F.block<2, 2>(4, 4) = -Minv * m.D;
  const Mat2 JaInv = m.Ja.cwiseInverse().asDiagonal();
  F.block<2, 2>(6, 0) = -JaInv * invN.asDiagonal() * Kc * dv_dql;
  F.block<2, 2>(6, 2) = -JaInv * invN.asDiagonal() * Kc * dv_dqa;
  F.block<2, 2>(6, 6) = -JaInv * Mat2(m.Ba.asDiagonal());
  F.block<2, 2>(6, 8) = JaInv;
  const Eigen::Matrix<double, 10, 10> E = (F * m.tick).exp();
  *Phi = E.block<8, 8>(0, 0);
  *Gam = E.block<8, 2>(0, 8);
}

// The closed-loop state: plant (8), H2 state and previous input (2 + 2), then per
// task (flexibility first, then the link tasks) its last delay + 1 outputs,
// newest first; the oldest is the held output.
struct Layout {
  int flex_line = 12;
  std::vector<int> link_line;
  int size = 0;
};

Layout layout(const CoupledLoopModel& m) {
  Layout l;
  int at = l.flex_line + 2 * (m.flex_delay + 1);
  for (const auto& t : m.link) {
    l.link_line.push_back(at);
    at += 2 * (t.delay + 1);
  }
  l.size = at;
  return l;
}

// Pushes a task's new output into its line (newest first) and returns the held one.
Vec2 push(Eigen::VectorXd& z, int line, int delay, const Vec2& out) {
  for (int k = delay; k >= 1; --k) z.segment<2>(line + 2 * k) = z.segment<2>(line + 2 * (k - 1));
  z.segment<2>(line) = out;
  return z.segment<2>(line + 2 * delay);
}

}  // namespace

CoupledLoopReport analyze_coupled_loop(const CoupledLoopModel& m) {
  Mat8 Phi;
  Mat82 Gam;
  sample_plant(m, &Phi, &Gam);
  long H = m.flex_period;
  for (const auto& t : m.link) H = std::lcm(H, t.period);
  const Layout L = layout(m);
  const double T = m.flex_period * m.tick;
  const Vec2 half = m.P6 * (T / 2);
  const Vec2 al = (Vec2::Ones() - half).cwiseQuotient(Vec2::Ones() + half);
  const Vec2 be = half.cwiseQuotient(Vec2::Ones() + half);
  const Vec2 gain = m.Knt.cwiseQuotient(m.N);

  // One hyperperiod of the loop of SPEC 8 (sample, compute, hold, integrate), on a state z.
  auto advance = [&](Eigen::VectorXd z) {
    for (long n = 0; n < H; ++n) {
      const Vec2 ql = z.segment<2>(0), qa = z.segment<2>(2), qld = z.segment<2>(4), qad = z.segment<2>(6);
      Vec2 held_c = z.segment<2>(L.flex_line + 2 * m.flex_delay);
      if (n % m.flex_period == 0) {
        const Vec2 v = qa.cwiseQuotient(m.N) - ql, vd = qad.cwiseQuotient(m.N) - qld;
        const Vec2 w = m.Kcv.cwiseProduct(vd) + m.Kcp.cwiseProduct(v);
        const Vec2 h = al.cwiseProduct(z.segment<2>(8)) + be.cwiseProduct(w + z.segment<2>(10));
        z.segment<2>(8) = h;
        z.segment<2>(10) = w;
        held_c = push(z, L.flex_line, m.flex_delay, -h);
      }
      Vec2 u_ta = Vec2::Zero();
      for (std::size_t j = 0; j < m.link.size(); ++j) {
        const auto& t = m.link[j];
        if (n % t.period == 0) push(z, L.link_line[j], t.delay, t.Kd * (-qld) + t.Kp * (-ql));
        u_ta += z.segment<2>(L.link_line[j] + 2 * t.delay);
      }
      const Vec2 ua = gain.cwiseProduct(u_ta) + held_c;
      const Eigen::Matrix<double, 8, 1> x = Phi * z.head<8>() + Gam * ua;
      z.head<8>() = x;
    }
    return z;
  };
  Eigen::MatrixXd Mono(L.size, L.size);
  for (int j = 0; j < L.size; ++j) Mono.col(j) = advance(Eigen::VectorXd::Unit(L.size, j));
  CoupledLoopReport r;
  r.hyperperiod = H * m.tick;
  r.spectral_radius = Mono.eigenvalues().cwiseAbs().maxCoeff();
  return r;
}

}  // namespace racsim::control
