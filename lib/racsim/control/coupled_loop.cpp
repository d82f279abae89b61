#include "racsim/control/coupled_loop.h"

#include "racsim/control/balance.h"

#include <cmath>
#include <numeric>

#include <Eigen/Dense>
#include <unsupported/Eigen/MatrixFunctions>

namespace racsim::control {

double CoupledLoopReport::rate() const { return std::log(spectral_radius) / hyperperiod; }

namespace {

using Eigen::MatrixXd;
using Eigen::VectorXd;

// Exact ZOH sampling of x' = A x + B u over h: exp([[A, B], [0, 0]] h), x = (ql, qa, ql', qa').
void sample_plant(const CoupledLoopModel& m, MatrixXd* Phi, MatrixXd* Gam) {
  const int n = m.dof();
  const MatrixXd Minv = MatrixXd(m.M0).inverse();
  const VectorXd invN = VectorXd(m.N).cwiseInverse();
  MatrixXd F = MatrixXd::Zero(5 * n, 5 * n);
  F.block(0, 2 * n, n, n).setIdentity();
  F.block(n, 3 * n, n, n).setIdentity();
  // Spring torque Kc v = Kc N⁻¹ qa − Kc ql.
  const MatrixXd dv_dql = -MatrixXd::Identity(n, n), dv_dqa = invN.asDiagonal();
  const MatrixXd Kc = VectorXd(m.Kc).asDiagonal();
  F.block(2 * n, 0, n, n) = Minv * (Kc * dv_dql - MatrixXd(m.G));
  F.block(2 * n, n, n, n) = Minv * Kc * dv_dqa;
  F.block(2 * n, 2 * n, n, n) = -Minv * MatrixXd(m.D);
  const MatrixXd JaInv = VectorXd(m.Ja).cwiseInverse().asDiagonal();
  const MatrixXd NinvKc = MatrixXd(invN.asDiagonal()) * Kc;
  F.block(3 * n, 0, n, n) = -JaInv * NinvKc * dv_dql;
  F.block(3 * n, n, n, n) = -JaInv * NinvKc * dv_dqa;
  F.block(3 * n, 3 * n, n, n) = -JaInv * MatrixXd(VectorXd(m.Ba).asDiagonal());
  F.block(3 * n, 4 * n, n, n) = JaInv;
  const MatrixXd E = (F * m.tick).exp();
  *Phi = E.block(0, 0, 4 * n, 4 * n);
  *Gam = E.block(0, 4 * n, 4 * n, n);
}

// The closed-loop state: plant (4n), H2 state and previous input (n + n), then per
// task (flexibility first, then the link tasks) its last delay + 1 outputs,
// newest first; the oldest is the held output.
struct Layout {
  int flex_line = 0;
  std::vector<int> link_line;
  int size = 0;
};

Layout layout(const CoupledLoopModel& m) {
  const int n = m.dof();
  Layout l;
  l.flex_line = 6 * n;
  int at = l.flex_line + n * (m.flex_delay + 1);
  for (const auto& t : m.link) {
    l.link_line.push_back(at);
    at += n * (t.delay + 1);
  }
  l.size = at;
  return l;
}

// Pushes a task's new output into its line (newest first) and returns the held one.
VectorXd push(VectorXd& z, int line, int delay, const VectorXd& out) {
  const int n = static_cast<int>(out.size());
  for (int k = delay; k >= 1; --k) z.segment(line + n * k, n) = z.segment(line + n * (k - 1), n);
  z.segment(line, n) = out;
  return z.segment(line + n * delay, n);
}

}  // namespace

Eigen::MatrixXd coupled_loop_monodromy(const CoupledLoopModel& m, double* hyperperiod) {
  const int n = m.dof();
  MatrixXd Phi, Gam;
  sample_plant(m, &Phi, &Gam);
  long H = m.flex_period;
  for (const auto& t : m.link) H = std::lcm(H, t.period);
  const Layout L = layout(m);
  const double T = m.flex_period * m.tick;
  const VectorXd half = VectorXd(m.P6) * (T / 2);
  const VectorXd one = VectorXd::Ones(n);
  const VectorXd al = (one - half).cwiseQuotient(one + half);
  const VectorXd be = half.cwiseQuotient(one + half);
  const VectorXd N = m.N, Kcv = m.Kcv, Kcp = m.Kcp;
  const VectorXd gain = VectorXd(m.Knt).cwiseQuotient(N);
  std::vector<MatrixXd> Kd, Kp;
  for (const auto& t : m.link) {
    Kd.emplace_back(t.Kd);
    Kp.emplace_back(t.Kp);
  }

  // One hyperperiod of the loop of SPEC 8 (sample, compute, hold, integrate), on a state z.
  auto advance = [&](VectorXd z) {
    for (long k = 0; k < H; ++k) {
      const VectorXd ql = z.segment(0, n), qa = z.segment(n, n), qld = z.segment(2 * n, n), qad = z.segment(3 * n, n);
      VectorXd held_c = z.segment(L.flex_line + n * m.flex_delay, n);
      if (k % m.flex_period == 0) {
        const VectorXd v = qa.cwiseQuotient(N) - ql, vd = qad.cwiseQuotient(N) - qld;
        const VectorXd w = Kcv.cwiseProduct(vd) + Kcp.cwiseProduct(v);
        const VectorXd h = al.cwiseProduct(z.segment(4 * n, n)) + be.cwiseProduct(w + z.segment(5 * n, n));
        z.segment(4 * n, n) = h;
        z.segment(5 * n, n) = w;
        held_c = push(z, L.flex_line, m.flex_delay, -h);
      }
      VectorXd u_ta = VectorXd::Zero(n);
      for (std::size_t j = 0; j < m.link.size(); ++j) {
        const auto& t = m.link[j];
        if (k % t.period == 0) push(z, L.link_line[j], t.delay, Kd[j] * (-qld) + Kp[j] * (-ql));
        u_ta += z.segment(L.link_line[j] + n * t.delay, n);
      }
      const VectorXd ua = gain.cwiseProduct(u_ta) + held_c;
      const VectorXd x = Phi * z.head(4 * n) + Gam * ua;
      z.head(4 * n) = x;
    }
    return z;
  };
  MatrixXd Mono(L.size, L.size);
  for (int j = 0; j < L.size; ++j) Mono.col(j) = advance(VectorXd::Unit(L.size, j));
  if (hyperperiod) *hyperperiod = H * m.tick;
  return Mono;
}

CoupledLoopReport analyze_coupled_loop(const CoupledLoopModel& m) {
  CoupledLoopReport r;
  MatrixXd Mono = coupled_loop_monodromy(m, &r.hyperperiod);
  balance(Mono);
  r.spectral_radius = Mono.eigenvalues().cwiseAbs().maxCoeff();
  return r;
}

}  // namespace racsim::control
