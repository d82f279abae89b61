#pragma once
// The wrist force/torque sensor (issue 23, item 3; docs/contact.md): what it measures and when.
//
// It measures the environment's wrench on the tool, w = (f; n) at the tool's origin (n = 0 for the
// plane's point contact), in base coordinates or in the tool's axes (frame: tool, (Rᵀ f; Rᵀ n)).
// Not the tool's own inertia and weight: the tool frame carries no mass of its own in racsim (the
// last link's inertia is the arm's), so a sensor between them would read only the contact.
//
// Timing, as a controller task's (SPEC 8): the sensor samples at t_k = k P (P = `period`, a
// multiple of integrator.step), from the true state at that instant, before the controller's
// tasks of the instant run; sample k's value is delivered from sample k + d (d = delay_samples,
// 0 allowed: delivered at once) and held until replaced; 0 before the first delivery. In between,
// at every sample:
//   noise   w_i + a_i e, one draw e per component in the order fx, fy, fz, nx, ny, nz (uniform on
//           [−1, 1) or standard normal; a = noise.force for f, noise.torque for n), from a stream
//           of its own (sim/noise.h) seeded by noise.seed ^ 0x46542d73656e736f: the joint sensors'
//           draws do not move, and a seed ensemble varies it too. No draws with both amplitudes 0.
//   filter  first-order low-pass ω_c/(s + ω_c), ω_c = 2π cutoff, by Tustin at P, started at rest:
//           y_k = ((1 − ω_c P/2) y_{k−1} + (ω_c P/2)(x_k + x_{k−1})) / (1 + ω_c P/2); cutoff 0: none.

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <optional>
#include <string>

#include <Eigen/Dense>

#include "racsim/core/state_visitor.h"
#include "racsim/model/config_spec.h"
#include "racsim/sim/delay_line.h"
#include "racsim/sim/noise.h"

namespace racsim::sim {

struct FtNoiseConfig {
  std::string type = "uniform";  ///< uniform (amplitude = max magnitude) or gaussian (amplitude = std dev)
  double force = 0.0;            ///< N
  double torque = 0.0;           ///< N*m
  template <class A>
  void visit(A& a) {
    a("type", type, Spec::one_of({"uniform", "gaussian"}));
    a("force", force, Spec::nonnegative("N"));
    a("torque", torque, Spec::nonnegative("N*m"));
  }
};

/// ft_sensor: a wrist force/torque sensor on the tool frame (needs an environment).
struct FtSensorConfig {
  double period = 0.001;    ///< s, a multiple of integrator.step
  int delay_samples = 0;    ///< its own samples between a measurement and its delivery
  FtNoiseConfig noise;
  double cutoff = 0.0;      ///< Hz, of the first-order low-pass (0 = none), below 1/(2 period)
  std::string frame = "base";  ///< base: base coordinates; tool: the tool's axes
  template <class A>
  void visit(A& a) {
    a("period", period, Spec::positive("s"));
    a("delay_samples", delay_samples, Spec::nonnegative("samples").at_most(1000));
    a("noise", noise);
    a("cutoff", cutoff, Spec::nonnegative("Hz"));
    a("frame", frame, Spec::one_of({"base", "tool"}));
    a.check(cutoff * 2 * period < 1, "cutoff", "expected below the sensor's Nyquist frequency 1/(2 period)");
  }
};

/// The sensor's state: its period in ticks, filter, noise stream and delay line.
class FtSensor {
 public:
  using Wrench = Eigen::Matrix<double, 6, 1>;
  FtSensor(const FtSensorConfig& c, double step, std::uint64_t seed)
      : every_(std::max(1L, std::lround(c.period / step))),
        gaussian_(c.noise.type == "gaussian"),
        a_f_(c.noise.force),
        a_n_(c.noise.torque),
        tool_frame_(c.frame == "tool"),
        noise_(seed ^ 0x46542d73656e736fULL),
        line_(c.delay_samples, false, Wrench::Zero()) {
    const double wT2 = 2 * M_PI * c.cutoff * c.period / 2;
    filtered_ = c.cutoff > 0;
    fa_ = (1 - wT2) / (1 + wT2);
    fb_ = wT2 / (1 + wT2);
  }
  /// True when the sensor samples at tick n.
  bool due(long n) const { return n % every_ == 0; }
  bool tool_frame() const { return tool_frame_; }
  /// Sample at tick n (due(n)) of the true wrench w (in the sensor's frame): the value delivered
  /// from now on (the caller holds it: the delay line's slot is overwritten later).
  Wrench sample(long n, const Wrench& w) {
    Wrench x = w;
    if (a_f_ > 0 || a_n_ > 0)
      for (int i = 0; i < 6; ++i) x(i) += (i < 3 ? a_f_ : a_n_) * (gaussian_ ? noise_.gaussian(1.0) : noise_.uniform(1.0));
    if (filtered_) {
      y_ = fa_ * y_ + fb_ * (x + x_prev_);
      x_prev_ = x;
      x = y_;
    }
    return line_.push(n / every_, x);
  }
  /// Its period in ticks, and the ticks before its first delivery.
  long period_ticks() const { return every_; }
  long startup_ticks() const { return every_ * line_.delay(); }

  /// Its state across samples (core/state_visitor.h): the filter's last output and input (when it
  /// filters) and the deliveries waiting in its delay line. The noise stream is not state the
  /// analysis perturbs (the analysis runs the noise-free loop).
  void visit_state(StateVisitor& v) {
    if (filtered_) {
      v("ft_sensor", "y_prev", y_.data(), 6, StateKind::other);
      v("ft_sensor", "x_prev", x_prev_.data(), 6, StateKind::other);
    }
    line_.visit_state(v, "delay/ft_sensor", StateKind::other);
  }

 private:
  long every_;
  bool gaussian_;
  double a_f_, a_n_;
  bool tool_frame_;
  NoiseStream noise_;
  DelayLine<Wrench> line_;
  bool filtered_ = false;
  double fa_ = 0, fb_ = 0;
  Wrench y_ = Wrench::Zero(), x_prev_ = Wrench::Zero();
};

}  // namespace racsim::sim
