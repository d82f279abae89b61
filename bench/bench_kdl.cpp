// KDL (Orocos) as the anchor of the serial arm's dynamics (issue 22): racsim's forward and inverse
// dynamics of the 6-DOF PUMA 560 (SPEC 9, standard DH, drives off: KDL has none) against KDL's in
// the same process, at the same states; and its kinematics (issue 23: the end frame's Jacobian and
// J'q', model/kinematics.h) against KDL's ChainJntToJacSolver and ChainJntToJacDotSolver. The figure is the ratio of the pairs, read from one run:
//   build/racsim_bench_kdl --benchmark_repetitions=9 --benchmark_report_aggregates_only=true
// (docs/performance.md). A pair's states cycle through 64 random ones, so that no cache of the
// last configuration answers.
#include <benchmark/benchmark.h>

#include <kdl/chaindynparam.hpp>
#include <kdl/chainfdsolver_recursive_newton_euler.hpp>
#include <kdl/chainidsolver_recursive_newton_euler.hpp>
#include <kdl/chainjnttojacdotsolver.hpp>
#include <kdl/chainjnttojacsolver.hpp>

#include <random>
#include <vector>

#include "kdl_chain.h"
#include "racsim/model/kinematics.h"
#include "racsim/model/serial_arm.h"
#include "racsim/model/serial_description.h"
#include "serial_fixtures.h"

namespace {

using namespace racsim;

model::PlantConfig rigid_puma() {
  model::PlantConfig c = testing_support::puma560_dh();
  c.drives = model::DrivesConfig{};
  return c;
}

// Link 6's own frame: KDL's chain tip.
model::ToolFrame puma_tip() {
  model::ToolFrame t;
  t.link = 5;
  return t;
}

struct States {
  std::vector<JVec> q, qd, qdd, u;
  States() {
    std::mt19937 rng(3);
    std::uniform_real_distribution<double> U(-1, 1);
    for (int k = 0; k < 64; ++k) {
      JVec a(6), b(6), c(6), d(6);
      for (int i = 0; i < 6; ++i) a(i) = M_PI * U(rng), b(i) = 2 * U(rng), c(i) = 5 * U(rng), d(i) = 20 * U(rng);
      q.push_back(a), qd.push_back(b), qdd.push_back(c), u.push_back(d);
    }
  }
};
const States& states() {
  static const States s;
  return s;
}

void BM_Racsim_ForwardDynamics(benchmark::State& st) {
  const model::SerialArm arm(model::serial_description(rigid_puma()));
  const States& s = states();
  std::vector<model::SerialArm::State> x(64, model::SerialArm::State(12));
  for (int k = 0; k < 64; ++k) x[k] << s.q[k], s.qd[k];
  std::size_t k = 0;
  for (auto _ : st) {
    benchmark::DoNotOptimize(arm.derivatives(0.0, x[k], s.u[k]));
    k = (k + 1) & 63;
  }
}
BENCHMARK(BM_Racsim_ForwardDynamics);

// The same with the baseline x86-64 kernels (SerialArm::set_avx2(false)): what a CPU without AVX2
// runs, and the AVX2 kernels' gain (the same bits).
void BM_Racsim_ForwardDynamicsBaselineKernels(benchmark::State& st) {
  const bool avx2 = model::SerialArm::avx2();
  model::SerialArm::set_avx2(false);
  BM_Racsim_ForwardDynamics(st);
  model::SerialArm::set_avx2(avx2);
}
BENCHMARK(BM_Racsim_ForwardDynamicsBaselineKernels);

// KDL's own forward dynamics: its mass matrix (CRBA), the bias by RNE, and an LDL solve.
void BM_Kdl_ForwardDynamics(benchmark::State& st) {
  const KDL::Chain chain = testing_support::kdl_chain(rigid_puma());
  KDL::ChainFdSolver_RNE fd(chain, KDL::Vector(0, 0, -9.81));
  const States& s = states();
  std::vector<KDL::JntArray> q(64, KDL::JntArray(6)), qd(64, KDL::JntArray(6)), u(64, KDL::JntArray(6));
  for (int k = 0; k < 64; ++k) q[k].data = s.q[k], qd[k].data = s.qd[k], u[k].data = s.u[k];
  KDL::JntArray qdd(6);
  const KDL::Wrenches f_ext(chain.getNrOfSegments(), KDL::Wrench::Zero());
  {  // the same problem as racsim's: the accelerations agree
    const model::SerialArm arm(model::serial_description(rigid_puma()));
    model::SerialArm::State x(12);
    x << s.q[0], s.qd[0];
    fd.CartToJnt(q[0], qd[0], u[0], f_ext, qdd);
    const double err = (arm.derivatives(0.0, x, s.u[0]).tail(6) - qdd.data).cwiseAbs().maxCoeff();
    if (!(err < 1e-8 * (1 + qdd.data.cwiseAbs().maxCoeff()))) st.SkipWithError("KDL and racsim disagree");
  }
  std::size_t k = 0;
  for (auto _ : st) {
    fd.CartToJnt(q[k], qd[k], u[k], f_ext, qdd);
    benchmark::DoNotOptimize(qdd.data.data());
    k = (k + 1) & 63;
  }
}
BENCHMARK(BM_Kdl_ForwardDynamics);

void BM_Racsim_InverseDynamics(benchmark::State& st) {
  const model::SerialArm arm(model::serial_description(rigid_puma()));
  const States& s = states();
  std::size_t k = 0;
  for (auto _ : st) {
    benchmark::DoNotOptimize(arm.inverse_dynamics(s.q[k], s.qd[k], s.qdd[k]));
    k = (k + 1) & 63;
  }
}
BENCHMARK(BM_Racsim_InverseDynamics);

void BM_Kdl_InverseDynamics(benchmark::State& st) {
  const KDL::Chain chain = testing_support::kdl_chain(rigid_puma());
  KDL::ChainIdSolver_RNE rne(chain, KDL::Vector(0, 0, -9.81));
  const States& s = states();
  std::vector<KDL::JntArray> q(64, KDL::JntArray(6)), qd(64, KDL::JntArray(6)), qdd(64, KDL::JntArray(6));
  for (int k = 0; k < 64; ++k) q[k].data = s.q[k], qd[k].data = s.qd[k], qdd[k].data = s.qdd[k];
  KDL::JntArray tau(6);
  const KDL::Wrenches f_ext(chain.getNrOfSegments(), KDL::Wrench::Zero());
  std::size_t k = 0;
  for (auto _ : st) {
    rne.CartToJnt(q[k], qd[k], qdd[k], f_ext, tau);
    benchmark::DoNotOptimize(tau.data.data());
    k = (k + 1) & 63;
  }
}
BENCHMARK(BM_Kdl_InverseDynamics);

// The Jacobian of link 6's frame (KDL's chain tip), base coordinates, reference point at its origin.
void BM_Racsim_Jacobian(benchmark::State& st) {
  const model::SerialArm arm(model::serial_description(rigid_puma()));
  const States& s = states();
  const model::ToolFrame tip = puma_tip();
  model::Jacobian J;
  std::size_t k = 0;
  for (auto _ : st) {
    model::jacobian(arm, s.q[k], tip, J);
    benchmark::DoNotOptimize(J.data());
    k = (k + 1) & 63;
  }
}
BENCHMARK(BM_Racsim_Jacobian);

void BM_Kdl_Jacobian(benchmark::State& st) {
  const KDL::Chain chain = testing_support::kdl_chain(rigid_puma());
  KDL::ChainJntToJacSolver solver(chain);
  const States& s = states();
  std::vector<KDL::JntArray> q(64, KDL::JntArray(6));
  for (int k = 0; k < 64; ++k) q[k].data = s.q[k];
  KDL::Jacobian J(6);
  {  // the same problem as racsim's
    const model::SerialArm arm(model::serial_description(rigid_puma()));
    const model::ToolFrame tip = puma_tip();
    model::Jacobian Jr;
    model::jacobian(arm, s.q[0], tip, Jr);
    solver.JntToJac(q[0], J);
    if (!((Jr - J.data).norm() < 1e-12)) st.SkipWithError("KDL and racsim disagree");
  }
  std::size_t k = 0;
  for (auto _ : st) {
    solver.JntToJac(q[k], J);
    benchmark::DoNotOptimize(J.data.data());
    k = (k + 1) & 63;
  }
}
BENCHMARK(BM_Kdl_Jacobian);

void BM_Racsim_JacobianDotQdot(benchmark::State& st) {
  const model::SerialArm arm(model::serial_description(rigid_puma()));
  const States& s = states();
  const model::ToolFrame tip = puma_tip();
  std::size_t k = 0;
  for (auto _ : st) {
    benchmark::DoNotOptimize(model::jacobian_dot_qdot(arm, s.q[k], s.qd[k], tip));
    k = (k + 1) & 63;
  }
}
BENCHMARK(BM_Racsim_JacobianDotQdot);

// KDL's default (HYBRID) representation: the tip's origin, base coordinates, as racsim's.
void BM_Kdl_JacobianDotQdot(benchmark::State& st) {
  const KDL::Chain chain = testing_support::kdl_chain(rigid_puma());
  KDL::ChainJntToJacDotSolver solver(chain);
  const States& s = states();
  std::vector<KDL::JntArrayVel> x(64, KDL::JntArrayVel(6));
  for (int k = 0; k < 64; ++k) x[k].q.data = s.q[k], x[k].qdot.data = s.qd[k];
  KDL::Twist b;
  {  // the same problem as racsim's
    const model::SerialArm arm(model::serial_description(rigid_puma()));
    const model::ToolFrame tip = puma_tip();
    const model::Vector6d r = model::jacobian_dot_qdot(arm, s.q[0], s.qd[0], tip);
    solver.JntToJacDot(x[0], b);
    model::Vector6d kb;
    kb << b.vel.x(), b.vel.y(), b.vel.z(), b.rot.x(), b.rot.y(), b.rot.z();
    if (!((r - kb).norm() < 1e-10)) st.SkipWithError("KDL and racsim disagree");
  }
  std::size_t k = 0;
  for (auto _ : st) {
    solver.JntToJacDot(x[k], b);
    benchmark::DoNotOptimize(b);
    k = (k + 1) & 63;
  }
}
BENCHMARK(BM_Kdl_JacobianDotQdot);

// The smallest singular value of the 6 x 6 Jacobian (one-sided Jacobi SVD), for scale.
void BM_Racsim_SigmaMin(benchmark::State& st) {
  const model::SerialArm arm(model::serial_description(rigid_puma()));
  const States& s = states();
  const model::ToolFrame tip = puma_tip();
  std::vector<model::Jacobian> J(64);
  for (int k = 0; k < 64; ++k) model::jacobian(arm, s.q[k], tip, J[k]);
  std::size_t k = 0;
  for (auto _ : st) {
    benchmark::DoNotOptimize(model::sigma_min(J[k]));
    k = (k + 1) & 63;
  }
}
BENCHMARK(BM_Racsim_SigmaMin);

}  // namespace

BENCHMARK_MAIN();
