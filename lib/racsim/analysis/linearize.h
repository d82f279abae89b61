#pragma once
// The exact linearization of the whole sampled-data loop along its nominal run
// (issue 19, docs/analysis.md). The loop's state x_k at base tick k (the gcd of
// the task periods) is the plant state, every controller state (estimates,
// filters, integrals, adaptive feedback, flexibility compensator), the held
// outputs and every delay line (sim/loop.h). One base period maps x_k to
// x_{k+1} = F_k(x_k): the instants of SPEC 8 in order, the plant integrated
// under the held input by the scenario's own integrator. J_k = ∂F_k/∂x is taken
// by central differences of F_k itself, column by column:
//
//   J_k e_j = (F_k(x_k + ε_j e_j) − F_k(x_k − ε_j e_j)) / (2 ε_j),  ε_j = δ σ_j,
//
// σ_j = max(|x_kj|, 1e-2 max_i |x_ki|, 1e-3), the max over the array x_kj belongs to (an
// estimate of 5e-5 among estimates of 2 is stepped on its own scale, a torque of 600 N·m on
// its own).
// Why central differences (docs/analysis.md): they differentiate exactly the code
// that simulates (every plant type, scheme, integrator and event), with no second
// templated copy of the dynamics to keep in step; their error is O(ε²) against
// round-off O(u/ε), about 1e-8 and 1e-11 relative at δ = 1e-4; the cost, 2 n_x base periods
// per base period, is within the budget for the loops racsim has.

#include <functional>
#include <memory>
#include <vector>

#include <Eigen/Dense>

#include "racsim/sim/loop.h"
#include "racsim/sim/scenario.h"

namespace racsim::analysis {

class Linearization {
 public:
  /// The loop of a resolved scenario, at t = 0.
  explicit Linearization(const sim::Scenario& resolved);

  double tick() const { return h_; }          ///< s, the integrator step (the instants' spacing)
  long base() const { return base_; }         ///< ticks per base period
  long hyper() const { return hyper_; }       ///< ticks per hyperperiod (lcm of the task periods)
  long now() const { return n_; }             ///< the nominal's tick
  long end() const { return n_end_; }         ///< the run's last tick
  int size() const { return nominal_->size(); }
  const std::vector<sim::StateEntry>& layout() const { return nominal_->layout(); }
  int dof() const { return nominal_->dof(); }
  long startup() const { return nominal_->startup_ticks(); }  ///< ticks before the loop is closed

  /// Advances the nominal run by `ticks` without linearizing; false when it diverged.
  bool skip(long ticks);
  /// J over the next base period (x_n → x_{n+base}), then the nominal advances; false when
  /// the nominal diverged in that period (J is then still the period's).
  bool step(Eigen::MatrixXd& J);
  /// The map over the next `ticks` (a multiple of the base period) applied to each column of V
  /// (raw coordinates), by differences along it: out_j = (F(x + δ V_j) − F(x − δ V_j)) / (2δ), or
  /// forward with δ = 1e-6; the nominal stays. 2 k (or k + 1) runs of `ticks` for k columns, where
  /// step() takes 2 n_x (n_x + 1) base periods per base period: the Lyapunov spectrum's k leading
  /// directions of a large loop without its whole Jacobian.
  void directional(const Eigen::MatrixXd& V, long ticks, Eigen::MatrixXd& out);
  /// The nominal state now.
  Eigen::VectorXd state();
  /// Each state's RMS over the nominal run's base ticks in [n_from, n_to) (a twin runs it; this
  /// one stays), floored at 1e-3 of its array's largest and at 1e-12: the scale of each
  /// coordinate in which the exponents are taken (analyze.h).
  Eigen::VectorXd rms_scales(long n_from, long n_to) const;
  /// σ of the state x (the step of each column is δ σ_j).
  Eigen::VectorXd scales(const Eigen::VectorXd& x) const;
  /// F over `periods` base periods from the nominal's state now plus dx (the nominal stays).
  Eigen::VectorXd propagate(const Eigen::VectorXd& dx, int periods = 1);
  sim::RunResult result() const { return nominal_->result(); }
  /// Plant steps taken so far, nominal and perturbed.
  long plant_steps() const { return steps_; }
  /// Columns (or directions) so far across which F jumped: their one-sided quotients disagreed.
  long kinks() const { return kinks_; }
  /// Of those, the ones with a jump on both sides within ε: no smooth side was found.
  long unresolved() const { return unresolved_; }

  double relative_step = 1e-4;  ///< δ of ε_j (central differences)
  /// Forward differences, J e_j = (F(x + ε_j e_j) − F(x)) / ε_j with δ = 1e-6 (error about 1e-6
  /// relative): n_x + 1 base periods per base period, half the central differences' cost, and no
  /// check for jumps.
  bool forward = false;

 private:
  // One column of a derivative along d, from y0_ = F(x) and at(s, y): y = F(x + s d). Central,
  // unless the one-sided quotients disagree (weighed row by row in scaled units) by more than a
  // tenth of the larger: F jumped between x − ε d and x + ε d (a Coulomb friction reversal inside
  // an integrator step, where a stage's sign(q') flips with the perturbation). Each side is then
  // taken again at ε/2: the side whose quotient keeps its value is smooth and is taken; when
  // neither does, the column counts in unresolved() and keeps the central secant.
  void column(const std::function<void(double, Eigen::VectorXd&)>& at, double eps, Eigen::Ref<Eigen::VectorXd> out);
  // y0_ = F(x) = at(0), and the rows' weights of the jump test in scaled units (1/σ of y0_).
  void reference(const std::function<void(double, Eigen::VectorXd&)>& at);
  bool agree(const Eigen::VectorXd& a, const Eigen::VectorXd& b, const Eigen::VectorXd& w, double eps) const;

  std::unique_ptr<sim::Loop> nominal_, probe_;
  double h_ = 0;
  long base_ = 1, hyper_ = 1, n_ = 0, n_end_ = 0, steps_ = 0, kinks_ = 0, unresolved_ = 0;
  Eigen::VectorXd x_, xp_, yp_, ym_, y0_, fwd_, bwd_, w_;
};

}  // namespace racsim::analysis
