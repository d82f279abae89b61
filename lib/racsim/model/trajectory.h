#pragma once
// Desired trajectories r(t), r'(t), r''(t), analytic (SPEC 4). Per joint, the sum of
//   cosine terms      a + b cos(ω t + φ)
//   a quintic move    q0 + (q1 - q0) p(s), p = 10 s³ - 15 s⁴ + 6 s⁵, s = (t - t0)/(t1 - t0)
//                     clamped to [0, 1]: at rest before t0 and after t1.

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

struct JointTrajectoryConfig {
  std::vector<CosineTerm> cos;
  std::optional<QuinticMove> quintic;
  template <class A>
  void visit(A& ar) {
    ar("cos", cos);
    ar("quintic", quintic);
  }
};

/// r, r', r'' at one instant (rad, rad/s, rad/s²).
struct Reference {
  Vec2 r = Vec2::Zero();
  Vec2 rd = Vec2::Zero();
  Vec2 rdd = Vec2::Zero();
};

class Trajectory {
 public:
  explicit Trajectory(const std::vector<JointTrajectoryConfig>& joints);
  Reference at(double t) const;

 private:
  std::vector<JointTrajectoryConfig> joints_;
};

}  // namespace racsim::model
