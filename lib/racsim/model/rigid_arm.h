#pragma once
// Rigid two-link arm: links 2 and 3 of a PUMA 560 (thesis (3.6.1)-(3.6.3), SPEC 1.1).
//
//   M(q) q'' + C(q, q') q' + D q' + Dc tanh(k q') + g(q) + d(t) = u
//
//   M = [ x1 + 2 x2 c2 + x3 , x1 + x2 c2 ]    C = [ -x2 s2 q2' , -x2 s2 (q1' + q2') ]
//       [ x1 + x2 c2        , x1         ]        [  x2 s2 q1' ,  0                 ]
//   D = diag(x4, x5),  g = [ x6 cos(q1+q2) + x7 cos q1 , x6 cos(q1+q2) ]
//   x1 = l2^2 m2, x2 = l1 l2 m2, x3 = l1^2 (m1+m2), x6 = m2 l2 g0, x7 = (m1+m2) l1 g0
//
// Units: q rad, q' rad/s, u N·m; x1..x3 kg·m², x4, x5 N·m·s/rad, x6, x7 N·m.
// The plant is const during a step (Derivatives is thread-safe); only events,
// applied between steps, change its parameters.

#include <optional>
#include <string>
#include <vector>

#include "racsim/core/diag.h"
#include "racsim/core/types.h"
#include "racsim/model/config_spec.h"

namespace racsim::model {

/// The seven physical parameters x1..x7 of (3.6.3), in SPEC 1.1 order.
using ArmX = Eigen::Matrix<double, 7, 1>;

struct CoulombConfig {
  std::vector<double> Dc{0.0, 0.0};  ///< N·m, friction level per joint
  double k = 1000.0;                 ///< s/rad, tanh smoothing slope
  template <class A>
  void visit(A& a) {
    a("Dc", Dc, Spec::nonnegative("N*m"));
    a("k", k, Spec::positive("s/rad"));
  }
};

struct SineDisturbanceConfig {
  std::vector<double> amplitude{0.0, 0.0};  ///< N·m
  double omega = 1.0;                       ///< rad/s
  double phase = 0.0;                       ///< rad
  template <class A>
  void visit(A& a) {
    a("amplitude", amplitude, Spec::any("N*m"));
    a("omega", omega, Spec::nonnegative("rad/s"));
    a("phase", phase, Spec::any("rad"));
  }
};

/// External torque d(t) = constant + amplitude sin(omega t + phase) on the link side.
struct DisturbanceConfig {
  std::vector<double> constant{0.0, 0.0};  ///< N·m
  std::optional<SineDisturbanceConfig> sine;
  template <class A>
  void visit(A& a) {
    a("constant", constant, Spec::any("N*m"));
    a("sine", sine);
  }
};

/// Plant description. type rigid2: the arm, either physical (m1, m2, l1, l2,
/// damping, g0) or x1..x7 directly. type msd: the mass-spring-damper
/// m y'' + d y' + k y = u of chapter 2 (model/msd.h), from m, d, k.
struct RigidArmConfig {
  std::string type = "rigid2";
  // flexible2: the link side as rigid2, coupled to actuators (SPEC 1.2, (6.6.1)-(6.6.2)).
  Diag N = 100.0;     ///< gear ratio
  Diag Ja = 0.005;    ///< kg*m^2, actuator inertia
  Diag Ba = 0.02;     ///< N*m*s/rad, actuator damping
  Diag Kc = 100.0;    ///< N*m/rad, joint stiffness
  Diag Fc = 50.0;     ///< N*m, actuator friction level: Fc tanh(kf qa')
  double kf = 50.0;   ///< s/rad, friction slope
  double m = 1.0;   ///< msd: mass
  double d = 0.5;   ///< msd: damping
  double k = 2.0;   ///< msd: stiffness
  double m1 = 15.91;                        ///< kg
  double m2 = 11.36;                        ///< kg
  double l1 = 0.432;                        ///< m
  double l2 = 0.432;                        ///< m
  double g0 = 9.81;                         ///< m/s²
  std::vector<double> damping{10.8, 3.2};   ///< N·m·s/rad (x4, x5)
  std::optional<std::vector<double>> x;     ///< x1..x7 given directly (excludes the physical keys)
  CoulombConfig coulomb;
  template <class A>
  void visit(A& a) {
    a("type", type, Spec::one_of({"rigid2", "msd", "flexible2"}));
    const bool msd = type == "msd", flex = type == "flexible2";
    for (const char* key : {"N", "Ja", "Ba", "Kc", "Fc", "kf"})
      a.check(flex || !a.has(key), key, "a key of plant type flexible2");
    for (const char* key : {"m1", "m2", "l1", "l2", "g0", "damping", "x", "coulomb"})
      a.check(!(msd && a.has(key)), key, "not a key of plant type msd (which takes m, d, k)");
    for (const char* key : {"m", "d", "k"})
      a.check(msd || !a.has(key), key, "a key of plant type msd; the arm (rigid2) takes m1, m2, l1, l2, damping, g0 or x");
    for (const char* key : {"m1", "m2", "l1", "l2", "g0", "damping"})
      a.check(!(a.has("x") && a.has(key)), key, "give the plant either physically (m1, m2, l1, l2, damping, g0) or as x, not both");
    // The writer writes the keys of this plant type only (the reader and the lister see all).
    const bool msd_keys = !A::kWriting || msd, arm_keys = !A::kWriting || !msd;
    if (msd_keys) {
      a("m", m, Spec::positive("kg"));
      a("d", d, Spec::nonnegative("N*s/m"));
      a("k", k, Spec::nonnegative("N/m"));
    }
    if (!arm_keys) return;
    if (!A::kWriting || flex) {
      a("N", N, Spec::positive());
      a("Ja", Ja, Spec::positive("kg*m^2"));
      a("Ba", Ba, Spec::nonnegative("N*m*s/rad"));
      a("Kc", Kc, Spec::positive("N*m/rad"));
      a("Fc", Fc, Spec::nonnegative("N*m"));
      a("kf", kf, Spec::positive("s/rad"));
      for (const Diag* d : {&N, &Ja, &Ba, &Kc, &Fc}) a.check(d->fits(kJoints), "N", "expected a scalar or 2 values");
    }
    a("m1", m1, Spec::positive("kg"));
    a("m2", m2, Spec::positive("kg"));
    a("l1", l1, Spec::positive("m"));
    a("l2", l2, Spec::positive("m"));
    a("g0", g0, Spec::nonnegative("m/s^2"));
    a("damping", damping, Spec::nonnegative("N*m*s/rad"));
    a("x", x, Spec::any("x1..x3 kg*m^2, x4..x5 N*m*s/rad, x6..x7 N*m"));
    a("coulomb", coulomb);
    a.check(damping.size() == kJoints, "damping", "expected 2 values (x4, x5)");
    a.check(!x || x->size() == 7, "x", "expected 7 values x1..x7");
    a.check(coulomb.Dc.size() == kJoints, "coulomb", "Dc: expected 2 values");
  }
};

/// Names of the parameters an event may change for this plant description.
std::vector<std::string> event_parameters(const RigidArmConfig& cfg);

class RigidArm {
 public:
  using State = Eigen::Matrix<double, 4, 1>;  ///< (q1, q2, q1', q2'), rad and rad/s

  RigidArm(const RigidArmConfig& cfg, const DisturbanceConfig& dist);

  /// x1..x7 now (after the events applied so far).
  const ArmX& x() const { return x_; }

  /// M(q) (2x2, kg·m²).
  Mat2 mass(const Vec2& q) const;
  /// C(q, q') (2x2, N·m·s/rad), the choice that makes M' - 2C skew-symmetric.
  Mat2 coriolis(const Vec2& q, const Vec2& qd) const;
  /// g(q) (N·m).
  Vec2 gravity(const Vec2& q) const;
  /// D q' + Dc tanh(k q') (N·m).
  Vec2 friction(const Vec2& qd) const;
  /// d(t) (N·m).
  Vec2 disturbance(double t) const;

  /// State derivative under the held input u (N·m).
  State derivatives(double t, const State& s, const Vec2& u) const;

  /// Event: parameter `name` (see event_parameters) := value, *= value or += value.
  using Op = ParamOp;
  void apply(const std::string& name, Op op, double value);

 private:
  void recompute_x();

  bool direct_;  // x given directly
  double m1_, m2_, l1_, l2_, g0_;
  Vec2 damping_;
  ArmX x_;
  Vec2 Dc_;
  double kc_;
  DisturbanceConfig dist_;
  Vec2 d_const_;
  Vec2 d_amp_;
};

}  // namespace racsim::model
