#pragma once
// The plant description of a scenario (`plant:`), for every plant type, and the
// disturbance acting on it. One flat mapping: `type` names the plant, and each
// key belongs to the types listed in plant_keys() below: the reader accepts
// only the keys of the given type, the writer writes only those. What a type
// does when it runs is registered in sim/plants.cpp.

#include <algorithm>
#include <optional>
#include <string>
#include <vector>

#include "racsim/core/diag.h"
#include "racsim/core/strings.h"
#include "racsim/core/types.h"
#include "racsim/model/config_spec.h"

namespace racsim::model {

/// Every plant type, in the order the docs list them.
inline std::vector<std::string> plant_types() { return {"rigid2", "flexible2", "msd"}; }

/// The plant types that own each plant key (other than `type`).
struct PlantKey {
  const char* key;
  std::vector<std::string> types;
};
inline const std::vector<PlantKey>& plant_keys() {
  static const std::vector<PlantKey> k = {
      {"m", {"msd"}}, {"d", {"msd"}}, {"k", {"msd"}},
      {"N", {"flexible2"}}, {"Ja", {"flexible2"}}, {"Ba", {"flexible2"}},
      {"Kc", {"flexible2"}}, {"Fc", {"flexible2"}}, {"kf", {"flexible2"}},
      {"m1", {"rigid2", "flexible2"}}, {"m2", {"rigid2", "flexible2"}}, {"l1", {"rigid2", "flexible2"}},
      {"l2", {"rigid2", "flexible2"}}, {"g0", {"rigid2", "flexible2"}}, {"damping", {"rigid2", "flexible2"}},
      {"x", {"rigid2", "flexible2"}}, {"coulomb", {"rigid2", "flexible2"}},
  };
  return k;
}
/// True when `key` is a key of plant type `type`.
inline bool plant_type_has(const std::string& type, const std::string& key) {
  for (const auto& k : plant_keys())
    if (key == k.key) return std::find(k.types.begin(), k.types.end(), type) != k.types.end();
  return false;
}
/// The keys of plant type `type`, comma-separated, for messages.
inline std::string plant_type_keys(const std::string& type) {
  std::string out;
  for (const auto& k : plant_keys())
    if (plant_type_has(type, k.key)) out += (out.empty() ? "" : ", ") + std::string(k.key);
  return out;
}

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
  Diag amplitude = 0.0;  ///< N·m per joint
  double omega = 1.0;    ///< rad/s
  double phase = 0.0;    ///< rad
  template <class A>
  void visit(A& a) {
    a("amplitude", amplitude, Spec::any("N*m"));
    a("omega", omega, Spec::nonnegative("rad/s"));
    a("phase", phase, Spec::any("rad"));
  }
};

/// External torque d(t) = constant + amplitude sin(omega t + phase) on the link side,
/// per joint (a scalar applies to every joint; resolve() writes one value per joint).
struct DisturbanceConfig {
  Diag constant = 0.0;  ///< N·m
  std::optional<SineDisturbanceConfig> sine;
  template <class A>
  void visit(A& a) {
    a("constant", constant, Spec::any("N*m"));
    a("sine", sine);
  }
};

/// Plant description. type rigid2: the two-link arm (model/rigid_arm.h), either
/// physical (m1, m2, l1, l2, damping, g0) or x1..x7 directly. flexible2: its
/// flexible-joint form (model/flexible_arm.h). msd: the mass-spring-damper
/// m y'' + d y' + k y = u of chapter 2 (model/msd.h), from m, d, k.
struct PlantConfig {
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
    a("type", type, Spec::one_of(plant_types()));
    // The reader and the lister see every key; the writer writes this type's only.
    auto mine = [&](const char* key) { return !A::kWriting || plant_type_has(type, key); };
    for (const auto& k : plant_keys())
      if (a.has(k.key) && !plant_type_has(type, k.key))
        a.check(false, k.key,
                "not a key of plant type " + type + " (which takes " + plant_type_keys(type) +
                    "); it is a key of plant type " + join(k.types, ", "));
    if (mine("m")) a("m", m, Spec::positive("kg"));
    if (mine("d")) a("d", d, Spec::nonnegative("N*s/m"));
    if (mine("k")) a("k", k, Spec::nonnegative("N/m"));
    if (mine("N")) {
      a("N", N, Spec::positive());
      a("Ja", Ja, Spec::positive("kg*m^2"));
      a("Ba", Ba, Spec::nonnegative("N*m*s/rad"));
      a("Kc", Kc, Spec::positive("N*m/rad"));
      a("Fc", Fc, Spec::nonnegative("N*m"));
      a("kf", kf, Spec::positive("s/rad"));
    }
    if (mine("m1")) {
      for (const char* key : {"m1", "m2", "l1", "l2", "g0", "damping"})
        a.check(!(a.has("x") && a.has(key)), key,
                "give the plant either physically (m1, m2, l1, l2, damping, g0) or as x, not both");
      a("m1", m1, Spec::positive("kg"));
      a("m2", m2, Spec::positive("kg"));
      a("l1", l1, Spec::positive("m"));
      a("l2", l2, Spec::positive("m"));
      a("g0", g0, Spec::nonnegative("m/s^2"));
      a("damping", damping, Spec::nonnegative("N*m*s/rad"));
      a("x", x, Spec::any("x1..x3 kg*m^2, x4..x5 N*m*s/rad, x6..x7 N*m"));
      a("coulomb", coulomb);
      a.check(damping.size() == 2, "damping", "expected 2 values (x4, x5)");
      a.check(!x || x->size() == 7, "x", "expected 7 values x1..x7");
      a.check(coulomb.Dc.size() == 2, "coulomb", "Dc: expected 2 values");
    }
  }
};

}  // namespace racsim::model
