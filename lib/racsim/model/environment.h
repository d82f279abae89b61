#pragma once
// A compliant environment the tool frame touches (issue 23, item 3; docs/contact.md): a plane
// through `point` with unit normal n (pointing out of the material, into free space), of normal
// stiffness K_e (N/m), damping B_e (N·s/m) and Coulomb friction μ.
//
// For the tool's origin at p with velocity v (base coordinates):
//   distance   d = n·(p − point) (m; > 0 above the surface), penetration δ = −d, δ' = −n·v
//   normal     F_n = max(0, K_e δ + B_e δ') when δ > 0, else 0: it pushes and never pulls. In the
//              pull-out region (δ > 0, K_e δ + B_e δ' < 0: the tool leaves faster than the
//              surface springs back) the damping would pull: F_n is clamped to 0 there.
//   friction   F_t = −μ F_n tanh(|v_t| / v_s) v_t / |v_t|,  v_t = v − (n·v) n the slip velocity:
//              Coulomb's μ F_n against the slip, regularized over the slip velocity v_s by tanh
//              (smooth in v_t, so the right-hand side stays Lipschitz and as smooth as the
//              integrator's order needs; a linear ramp has a kink at |v_t| = v_s).
//   wrench     (f; n) = (F_n n + F_t; 0) at the tool's origin: a point contact transmits no
//              moment about its own point, so the torque part is zero.
// The arm feels it as τ_ext = Jᵀ (f; n), J the tool's geometric Jacobian (model/kinematics.h).
//
// The contact is active when δ > 0 and K_e δ + B_e δ' > 0. Its switching function, for the
// integrator's event location (sim/integrator.h), is
//   s = max(d, d + (B_e/K_e) d')   (m; > 0 free, ≤ 0 in contact),
// the signed distance when B_e = 0; its two parts are where the force jumps (impact, B_e δ' ≠ 0)
// and where it leaves with a kink (the pull-out clamp). Between the located crossings the
// integrator holds the side (ContactMode): free (no force) or pushing (the law's smooth
// extension, K_e δ + B_e δ' and its friction unclamped), so that no stage of a step sees the switch.

#include <cmath>
#include <optional>
#include <string>
#include <vector>

#include <Eigen/Dense>

#include "racsim/model/config_spec.h"

namespace racsim::model {

/// environment.plane: the plane and its contact law.
struct PlaneConfig {
  std::vector<double> point{0.0, 0.0, 0.0};   ///< m, a point of the surface (base coordinates)
  std::vector<double> normal{0.0, 0.0, 1.0};  ///< the outward normal (normalized when read)
  double K_e = 1e5;                           ///< N/m, normal stiffness
  double B_e = 0.0;                           ///< N*s/m, normal damping
  double mu = 0.0;                            ///< Coulomb friction coefficient
  double slip_velocity = 1e-3;                ///< m/s, v_s of the friction's tanh
  template <class A>
  void visit(A& a) {
    a("point", point, Spec::any("m"));
    a("normal", normal, Spec::any());
    a("K_e", K_e, Spec::positive("N/m"));
    a("B_e", B_e, Spec::nonnegative("N*s/m"));
    a("mu", mu, Spec::nonnegative());
    a("slip_velocity", slip_velocity, Spec::positive("m/s"));
    a.check(point.size() == 3, "point", "expected 3 values");
    a.check(normal.size() == 3, "normal", "expected 3 values");
    double nn = 0;
    for (const double v : normal) nn += v * v;
    a.check(normal.size() != 3 || (nn > 0 && std::isfinite(nn)), "normal",
            "expected a nonzero finite vector (the plane's outward normal)");
  }
};

/// environment: what the tool frame (plant.tool) can touch.
struct EnvironmentConfig {
  std::optional<PlaneConfig> plane;
  template <class A>
  void visit(A& a) {
    a("plane", plane);
    a.check(plane.has_value(), "plane", "expected a surface: plane");
  }
};

using Vector6d = Eigen::Matrix<double, 6, 1>;

/// Which law the contact evaluates: the unilateral one, or a side held between events.
enum class ContactMode { law, free, pushing };

/// The contact at one state of the tool (base coordinates).
struct Contact {
  double penetration = 0;  ///< δ, m (negative above the surface)
  double normal_force = 0; ///< F_n ≥ 0, N
  bool active = false;     ///< F_n > 0, or δ > 0 with the clamp at 0 not acting
  Eigen::Vector3d force = Eigen::Vector3d::Zero();  ///< F_n n + F_t, N
};

class PlaneEnvironment {
 public:
  explicit PlaneEnvironment(const PlaneConfig& c);
  PlaneEnvironment(const Eigen::Vector3d& point, const Eigen::Vector3d& normal, double K_e, double B_e, double mu,
                   double slip_velocity);

  /// d = n·(p − point), m.
  double distance(const Eigen::Vector3d& p) const { return n_.dot(p - p0_); }
  /// The contact force on the tool's origin at p moving at v (the law above).
  Contact contact(const Eigen::Vector3d& p, const Eigen::Vector3d& v) const { return contact(p, v, ContactMode::law); }
  /// The same with a side held: free, 0; pushing, F_n = K_e δ + B_e δ' whatever its sign.
  Contact contact(const Eigen::Vector3d& p, const Eigen::Vector3d& v, ContactMode mode) const;
  /// s = max(d, d + (B_e/K_e) d'), m: > 0 free, ≤ 0 in contact.
  double switching(const Eigen::Vector3d& p, const Eigen::Vector3d& v) const {
    const double d = distance(p);
    return std::max(d, d + tau_ * n_.dot(v));
  }

  const Eigen::Vector3d& normal() const { return n_; }
  const Eigen::Vector3d& point() const { return p0_; }
  double stiffness() const { return K_; }
  double damping() const { return B_; }
  double friction() const { return mu_; }
  double slip_velocity() const { return vs_; }

 private:
  Eigen::Vector3d p0_, n_;
  double K_, B_, mu_, vs_, tau_;  // tau_ = B_e / K_e
};

}  // namespace racsim::model
