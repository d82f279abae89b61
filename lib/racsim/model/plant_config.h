#pragma once
// The plant description of a scenario (`plant:`), for every plant type, and the
// disturbance acting on it. One flat mapping: `type` names the plant, and each
// key belongs to the types listed in plant_keys() below: the reader accepts
// only the keys of the given type, the writer writes only those. What a type
// does when it runs is registered in sim/plants.cpp.

#include <algorithm>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "racsim/core/diag.h"
#include "racsim/core/strings.h"
#include "racsim/core/types.h"
#include "racsim/model/config_spec.h"

namespace racsim::model {

struct SerialDescription;  // model/serial_arm.h

/// Every plant type, in the order the docs list them.
inline std::vector<std::string> plant_types() { return {"rigid2", "flexible2", "msd", "serial", "flexible_serial"}; }

/// The plant types that own each plant key (other than `type`).
struct PlantKey {
  const char* key;
  std::vector<std::string> types;
};
inline const std::vector<PlantKey>& plant_keys() {
  static const std::vector<PlantKey> k = {
      {"m", {"msd"}}, {"d", {"msd"}}, {"k", {"msd"}},
      {"N", {"flexible2", "flexible_serial"}}, {"Ja", {"flexible2", "flexible_serial"}},
      {"Ba", {"flexible2", "flexible_serial"}}, {"Kc", {"flexible2", "flexible_serial"}},
      {"Fc", {"flexible2", "flexible_serial"}}, {"kf", {"flexible2", "flexible_serial"}},
      {"m1", {"rigid2", "flexible2"}}, {"m2", {"rigid2", "flexible2"}}, {"l1", {"rigid2", "flexible2"}},
      {"l2", {"rigid2", "flexible2"}}, {"g0", {"rigid2", "flexible2", "serial", "flexible_serial"}},
      {"damping", {"rigid2", "flexible2"}}, {"x", {"rigid2", "flexible2"}}, {"coulomb", {"rigid2", "flexible2"}},
      {"urdf", {"serial", "flexible_serial"}}, {"convention", {"serial", "flexible_serial"}},
      {"dh", {"serial", "flexible_serial"}}, {"links", {"serial", "flexible_serial"}},
      {"drives", {"serial", "flexible_serial"}}, {"base", {"serial", "flexible_serial"}},
      {"tool", {"serial"}},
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

/// One link's inertial data in a DH description (SPEC 9): mass, centre of mass in the
/// link's frame, inertia about the centre of mass in the link's axes.
struct LinkConfig {
  std::string name;                          ///< default "link<i>"; events name it ("<name>.m")
  double m = 0;                              ///< kg
  std::vector<double> r{0.0, 0.0, 0.0};      ///< m
  std::vector<double> I{0, 0, 0, 0, 0, 0};   ///< kg m², (xx, yy, zz, xy, yz, xz)
  template <class A>
  void visit(A& a) {
    a("name", name);
    a("m", m, Spec::nonnegative("kg"));
    a("r", r, Spec::any("m"));
    a("I", I, Spec::any("kg*m^2"));
    a.check(r.size() == 3, "r", "expected 3 values (x, y, z)");
    a.check(I.size() == 6, "I", "expected 6 values (xx, yy, zz, xy, yz, xz)");
  }
};

/// The drives of a serial arm (SPEC 9), per joint (a scalar applies to every joint):
/// the rotor inertia Jm and gear ratio G add Jm G² to M_ii; the viscous B (at the motor)
/// adds B G² q'; Coulomb adds |G| Tc_pos when q' > 0, |G| Tc_neg (≤ 0) when q' < 0.
struct DrivesConfig {
  Diag Jm = 0.0;      ///< kg m²
  Diag G = 1.0;       ///< gear ratio (sign: the motor's sense)
  Diag B = 0.0;       ///< N m s/rad at the motor
  Diag Tc_pos = 0.0;  ///< N m at the motor, q' > 0
  Diag Tc_neg = 0.0;  ///< N m at the motor, q' < 0 (≤ 0)
  template <class A>
  void visit(A& a) {
    a("Jm", Jm, Spec::nonnegative("kg*m^2"));
    a("G", G, Spec::any());
    a("B", B, Spec::nonnegative("N*m*s/rad"));
    a("Tc_pos", Tc_pos, Spec::nonnegative("N*m"));
    a("Tc_neg", Tc_neg, Spec::any("N*m").at_most(0));
  }
};

/// Where frame 0 of a DH table (or the URDF's root) sits in the world frame, whose −z gravity pulls along.
struct BaseConfig {
  std::vector<double> xyz{0.0, 0.0, 0.0};  ///< m
  std::vector<double> rpy{0.0, 0.0, 0.0};  ///< rad, roll-pitch-yaw (URDF's convention: Rz(y) Ry(p) Rx(r))
  template <class A>
  void visit(A& a) {
    a("xyz", xyz, Spec::any("m"));
    a("rpy", rpy, Spec::any("rad"));
    a.check(xyz.size() == 3, "xyz", "expected 3 values");
    a.check(rpy.size() == 3, "rpy", "expected 3 values");
  }
};

/// A tool frame fixed on a link of a serial arm (model/kinematics.h): the link, and the tool's
/// origin and axes in the link's body frame. Given, the run logs the tool's pose and sigma_min.
struct ToolConfig {
  std::string link;                        ///< the link's name (plant.links[i].name, or the URDF's)
  std::vector<double> xyz{0.0, 0.0, 0.0};  ///< m
  std::vector<double> rpy{0.0, 0.0, 0.0};  ///< rad, roll-pitch-yaw (URDF's convention: Rz(y) Ry(p) Rx(r))
  template <class A>
  void visit(A& a) {
    a("link", link);
    a("xyz", xyz, Spec::any("m"));
    a("rpy", rpy, Spec::any("rad"));
    a.check(!link.empty(), "link", "expected the name of the link the tool is fixed on");
    a.check(xyz.size() == 3, "xyz", "expected 3 values");
    a.check(rpy.size() == 3, "rpy", "expected 3 values");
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
  // serial, flexible_serial: an arm of n joints from a URDF file or a DH table (model/serial_arm.h).
  std::string urdf;                           ///< URDF file (relative to the scenario's folder)
  std::string convention = "standard";        ///< DH form: standard or modified (Craig)
  std::vector<std::vector<double>> dh;        ///< rows [d, a, alpha] or [d, a, alpha, offset]
  std::vector<LinkConfig> links;              ///< DH: one per row
  DrivesConfig drives;
  std::optional<BaseConfig> base;
  std::optional<ToolConfig> tool;             ///< serial: a tool frame, its pose and sigma_min logged
  /// The arm described by urdf or dh, attached when the scenario is loaded (not a key).
  std::shared_ptr<const SerialDescription> arm;

  /// The keys of plant type `t` (for messages: a misspelt key is matched among them).
  static bool key_applies(const std::string& t, const std::string& key) {
    return key == "type" || plant_type_has(t, key);
  }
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
    if (mine("urdf")) {
      // The writer states the form given: the file, or the table.
      if (!A::kWriting || !urdf.empty()) a("urdf", urdf);
      if (!A::kWriting || urdf.empty()) {
        a("convention", convention, Spec::one_of({"standard", "modified"}));
        a("dh", dh, Spec::any("m, m, rad, rad"));
        a("links", links);
      }
      a("drives", drives);
      a("base", base);
      if (mine("tool")) a("tool", tool);
      if (A::kWriting && (type == "serial" || type == "flexible_serial")) a("g0", g0, Spec::nonnegative("m/s^2"));
      const bool serial = type == "serial" || type == "flexible_serial";
      if (serial) {
        a.check(urdf.empty() != dh.empty(), urdf.empty() ? "type" : "dh",
                "a serial arm is described by urdf (a file) or dh (a table), one of them");
        a.check(urdf.empty() || !a.has("links"), "links", "a URDF file carries its links' inertial data");
        a.check(urdf.empty() || !a.has("convention"), "convention", "the DH convention belongs to a dh table");
        for (std::size_t i = 0; i < dh.size(); ++i)
          a.check(dh[i].size() == 3 || dh[i].size() == 4, "dh." + std::to_string(i),
                  "expected a row [d, a, alpha] or [d, a, alpha, offset] (m, m, rad, rad), found a row of " +
                      std::to_string(dh[i].size()));
        a.check(type != "flexible_serial" || drives.Jm.values == std::vector<double>{0.0}, "drives.Jm",
                "a flexible joint's rotor is its actuator (Ja): give Jm only on a rigid serial arm");
        a.check(dh.empty() || links.size() == dh.size(), "links",
                "expected one entry per dh row (" + std::to_string(dh.size()) + "), found " +
                    std::to_string(links.size()));
      }
    }
  }
};

}  // namespace racsim::model
