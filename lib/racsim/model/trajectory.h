#pragma once
// Desired trajectories r(t), r'(t), r''(t), analytic (SPEC 4). Per joint, the sum of
//   cosine terms      a + b cos(ω t + φ)
//   a quintic move    q0 + (q1 - q0) p(s), p = 10 s³ - 15 s⁴ + 6 s⁵, s = (t - t0)/(t1 - t0)
//                     clamped to [0, 1]: at rest before t0 and after t1.
//   filtered steps    a step of `amplitude` at t0 through the reference model
//                     κ2/(s² + κ1 s + κ2) (unit DC gain; thesis (2.3.10) with r = κ2·amplitude):
//                     y = A [1 + (λ2 e^{λ1 τ} − λ1 e^{λ2 τ})/(λ1 − λ2)], τ = t − t0 ≥ 0,
//                     λ1,2 the roots of s² + κ1 s + κ2 (the critically damped limit when equal).

#include <cmath>
#include <optional>
#include <vector>

#include "racsim/core/types.h"
#include "racsim/model/config_spec.h"

namespace racsim::model {

struct CosineTerm {
  double a = 0.0;      ///< rad, offset
  double b = 0.0;      ///< rad, amplitude
  double omega = 0.0;  ///< rad/s
  double phi = 0.0;    ///< rad
  template <class A>
  void visit(A& ar) {
    ar("a", a, Spec::any("rad"));
    ar("b", b, Spec::any("rad"));
    ar("omega", omega, Spec::nonnegative("rad/s"));
    ar("phi", phi, Spec::any("rad"));
  }
};

struct QuinticMove {
  double q0 = 0.0;  ///< rad, start position
  double q1 = 0.0;  ///< rad, end position
  double t0 = 0.0;  ///< s, start time
  double t1 = 1.0;  ///< s, end time (> t0)
  template <class A>
  void visit(A& ar) {
    ar("q0", q0, Spec::any("rad"));
    ar("q1", q1, Spec::any("rad"));
    ar("t0", t0, Spec::nonnegative("s"));
    ar("t1", t1, Spec::positive("s"));
    ar.check(t1 > t0, "t1", "expected t1 > t0");
  }
};

struct FilteredStep {
  double amplitude = 0.0;  ///< rad, the step's height (the filtered output settles there)
  double t0 = 0.0;         ///< s, when the step is commanded
  double kappa1 = 20.0;    ///< 1/s, κ1 (2 ζ ωn)
  double kappa2 = 100.0;   ///< 1/s², κ2 (ωn²)
  template <class A>
  void visit(A& ar) {
    ar("amplitude", amplitude, Spec::any("rad"));
    ar("t0", t0, Spec::nonnegative("s"));
    ar("kappa1", kappa1, Spec::positive("1/s"));
    ar("kappa2", kappa2, Spec::positive("1/s^2"));
  }
};

struct JointTrajectoryConfig {
  std::vector<CosineTerm> cos;
  std::optional<QuinticMove> quintic;
  std::vector<FilteredStep> steps;
  template <class A>
  void visit(A& ar) {
    ar("cos", cos);
    ar("quintic", quintic);
    ar("steps", steps);
  }
};

/// The filtered step's y, y', y'' at t (all 0 before t0).
void filtered_step(const FilteredStep& f, double t, double* y, double* yd, double* ydd);

/// r, r', r'' at one instant (rad, rad/s, rad/s²), one entry per joint.
struct Reference {
  JVec r, rd, rdd;
};

/// The reference of n joints (one JointTrajectoryConfig each).
class Trajectory {
 public:
  explicit Trajectory(const std::vector<JointTrajectoryConfig>& joints);
  int dof() const { return static_cast<int>(joints_.size()); }
  Reference at(double t) const;
  /// The same into vectors of any type with n entries (a run's fixed-size ones).
  template <class V>
  void at(double t, V& r, V& rd, V& rdd) const {
    if (one_wave_each_) {  // one cosine term per joint: joint()'s sums of one term each
      for (int i = 0; i < n_; ++i) {
        const Wave& w = waves_[static_cast<std::size_t>(i)];
        const double th = w.omega * t + w.phi;
        const double cs = std::cos(th), sn = std::sin(th);
        r(i) = 0.0 + (w.a + w.b * cs);
        rd(i) = 0.0 - w.b_omega * sn;
        rdd(i) = 0.0 - w.b_omega2 * cs;
      }
      return;
    }
    if (cosines_only_) {  // the same sums as joint(), from flat arrays (every instant asks)
      for (int i = 0; i < n_; ++i) {
        double ri = 0, rdi = 0, rddi = 0;
        for (int k = first_wave_[i]; k < first_wave_[i + 1]; ++k) {
          const Wave& w = waves_[static_cast<std::size_t>(k)];
          const double th = w.omega * t + w.phi;
          const double cs = std::cos(th), sn = std::sin(th);
          ri += w.a + w.b * cs;
          rdi -= w.b_omega * sn;
          rddi -= w.b_omega2 * cs;
        }
        r(i) = ri;
        rd(i) = rdi;
        rdd(i) = rddi;
      }
      return;
    }
    for (int i = 0; i < dof(); ++i) joint(i, t, &r(i), &rd(i), &rdd(i));
  }
  /// Joint i's r, r', r'' at t (inline: every integrator step asks).
  inline void joint(int i, double t, double* r, double* rd, double* rdd) const;

 private:
  std::vector<JointTrajectoryConfig> joints_;
  // Joints of cosine terms only (no quintic, no step): their terms flat, joint after joint (joint
  // i's are [first_wave_[i], first_wave_[i + 1])), with b ω and b ω² formed once (the same
  // products joint() forms, in its order: the same bits).
  struct Wave {
    double a, b, omega, phi, b_omega, b_omega2;
  };
  std::vector<Wave> waves_;
  std::vector<int> first_wave_;
  bool cosines_only_ = false, one_wave_each_ = false;  // ... and exactly one term per joint
  int n_ = 0;
};

inline void Trajectory::joint(int i, double t, double* r_out, double* rd_out, double* rdd_out) const {
  {
    const auto& j = joints_[static_cast<std::size_t>(i)];
    double r = 0, rd = 0, rdd = 0;
    for (const auto& c : j.cos) {
      const double th = c.omega * t + c.phi;
      const double cs = std::cos(th), sn = std::sin(th);
      r += c.a + c.b * cs;
      rd -= c.b * c.omega * sn;
      rdd -= c.b * c.omega * c.omega * cs;
    }
    if (j.quintic) {
      const auto& m = *j.quintic;
      const double T = m.t1 - m.t0, dq = m.q1 - m.q0;
      if (t <= m.t0) {
        r += m.q0;
      } else if (t >= m.t1) {
        r += m.q1;
      } else {
        const double s = (t - m.t0) / T;
        const double s2 = s * s, s3 = s2 * s;
        r += m.q0 + dq * s3 * (10 - 15 * s + 6 * s2);
        rd += dq * 30 * s2 * (1 - 2 * s + s2) / T;
        rdd += dq * 60 * s * (1 - 3 * s + 2 * s2) / (T * T);
      }
    }
    for (const auto& f : j.steps) {
      double y, yd, ydd;
      filtered_step(f, t, &y, &yd, &ydd);
      r += y;
      rd += yd;
      rdd += ydd;
    }
    *r_out = r;
    *rd_out = rd;
    *rdd_out = rdd;
  }
}

}  // namespace racsim::model
