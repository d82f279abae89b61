#pragma once
// A loop that can be stepped, read and set from outside, for the analysis
// layer (analysis/): the same run as simulate() (the hooks of instant_loop.h in
// the same order, so its nominal run is the run's bits), with its whole dynamic
// state as one vector (core/state_visitor.h) — the plant state, every block's
// state, the held outputs and the delay lines — and a twin to perturb.
//
// The state vector x_n is the loop's state just before the instant of tick n
// (before its events and samples). advance(n, c) runs ticks n .. n + c − 1,
// each instant then its step, and leaves x_{n+c}.

#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "racsim/core/state_visitor.h"
#include "racsim/sim/instant_loop.h"
#include "racsim/sim/simulation.h"

namespace racsim::sim {

/// One array of the loop's state vector.
struct StateEntry {
  std::string owner;  ///< "plant", a block's name, "held/<block>", "delay/<block>"
  std::string field;  ///< "q", "x_bar", "u", "slot0", ...
  int offset = 0;     ///< into the state vector
  int size = 0;
  StateKind kind = StateKind::other;  ///< per joint, an estimate, or other
  /// "plant/q[1]" (1-based), for people.
  std::string label(int i) const { return owner + "/" + field + "[" + std::to_string(i + 1) + "]"; }
};

class Loop {
 public:
  virtual ~Loop() = default;
  /// The state vector's layout (fixed for the loop's life).
  const std::vector<StateEntry>& layout() const { return layout_; }
  int size() const { return size_; }
  virtual void get(double* x) = 0;
  /// Sets the state; what follows from it (the integrator's kept stage, ‖x̄‖) is recomputed.
  virtual void set(const double* x) = 0;
  /// Becomes a copy of o (a loop of the same scenario): its state vector and the rest
  /// (the integrator's kept stage and step size, the events acted, the plant they changed).
  virtual void assign(const Loop& o) = 0;
  /// Runs ticks n .. n + count − 1. With stop_at_divergence, false at the first instant
  /// that diverged (its step not taken; result() says why).
  virtual bool advance(long n, long count, bool stop_at_divergence) = 0;
  /// A new loop of the same scenario, at t = 0.
  virtual std::unique_ptr<Loop> twin() const = 0;
  /// The run so far: status, metrics (the loop's own instants).
  virtual RunResult result() const = 0;
  /// The controller's task periods, in ticks (the base tick is their gcd).
  virtual std::vector<long> task_periods() const = 0;
  /// The first tick from which every task's held output is one it computed (max period × delay):
  /// before it the loop is partly open.
  virtual long startup_ticks() const = 0;
  int dof() const { return dof_; }

 protected:
  std::vector<StateEntry> layout_;
  int size_ = 0;
  int dof_ = 0;
};

/// A Loop over a run type of instant_loop.h that offers visit_state(StateVisitor&),
/// after_state_set(), assign_from(const Run&, buffer) and task_periods(); `make` builds a
/// fresh run of the scenario (what else the run refers to, it keeps alive).
template <class Run>
class RunLoop final : public Loop {
 public:
  using Factory = std::function<std::unique_ptr<Run>(const Scenario&)>;
  RunLoop(std::shared_ptr<const Scenario> s, Factory make, int dof)
      : s_(std::move(s)), make_(std::move(make)), run_(make_(*s_)) {
    dof_ = dof;
    h_ = s_->integrator.step;
    n_end_ = ticks(s_->duration, h_);
    r_.seed = s_->noise.seed;
    r_.dof = dof;
    struct Lay final : StateVisitor {
      std::vector<StateEntry>* out;
      int at = 0;
      void operator()(std::string_view o, std::string_view f, double*, int n, StateKind k) override {
        out->push_back({std::string(o), std::string(f), at, n, k});
        at += n;
      }
    } lay;
    lay.out = &layout_;
    run_->visit_state(lay);
    size_ = lay.at;
  }
  void get(double* x) override {
    StateCopyOut g;
    g.at = x;
    run_->visit_state(g);
  }
  void set(const double* x) override {
    StateCopyIn st;
    st.at = x;
    run_->visit_state(st);
    run_->after_state_set();
  }
  void assign(const Loop& o) override {
    const auto& other = static_cast<const RunLoop&>(o);
    run_->assign_from(*other.run_, buffer_);
  }
  bool advance(long n, long count, bool stop_at_divergence) override {
    for (long i = n; i < n + count; ++i) {
      const double t = static_cast<double>(i) * h_;
      RunResult scratch;
      RunResult& r = stop_at_divergence ? r_ : scratch;
      const bool diverged = run_instant(*run_, i, t, r);
      if (stop_at_divergence) {
        r_.end_time = t;
        if (diverged) return false;
      }
      if (i >= n_end_ && stop_at_divergence) return true;  // the run's last instant: no step after it
      run_->step(t);
      if (stop_at_divergence) ++r_.steps;
    }
    return true;
  }
  std::unique_ptr<Loop> twin() const override { return std::make_unique<RunLoop>(s_, make_, dof_); }
  RunResult result() const override {
    RunResult r = r_;
    r.metrics = run_->metrics();
    r.substeps = run_->substeps();
    return r;
  }
  std::vector<long> task_periods() const override { return run_->task_periods(); }
  long startup_ticks() const override { return run_->startup_ticks(); }

 private:
  std::shared_ptr<const Scenario> s_;  // the runs refer to it
  Factory make_;
  std::unique_ptr<Run> run_;
  std::vector<double> buffer_;
  double h_ = 0;
  long n_end_ = 0;
  RunResult r_;
};

/// A RunLoop of a copy of s.
template <class Run>
std::unique_ptr<Loop> make_run_loop(const Scenario& s, int dof, typename RunLoop<Run>::Factory make) {
  return std::make_unique<RunLoop<Run>>(std::make_shared<const Scenario>(s), std::move(make), dof);
}

/// The loop of a resolved scenario (its plant type's, plants.h), noise as the scenario states.
std::unique_ptr<Loop> make_loop(const Scenario& s);

}  // namespace racsim::sim
