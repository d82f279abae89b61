#pragma once
// Mass-spring-damper (thesis (2.2.1), (2.3.9), SPEC 1.3), single input, single output:
//
//   m y'' + d y' + k y = u          state (y, y'), units m (or rad), N (or N·m)
//
// and its exact zero-order-hold equivalent at period T (2.2.2):
//
//   y_i = α1 y_{i−1} + α2 y_{i−2} + α3 u_{i−1} + α4 u_{i−2}
//
// with Φ = e^{A T}, Γ = ∫_0^T e^{A s} ds B: α1 = tr Φ, α2 = −det Φ,
// α3 = C Γ, α4 = C Φ Γ − tr Φ · C Γ  (C = [1 0]), from the transfer function
// C (zI − Φ)⁻¹ Γ = (α3 z + α4)/(z² − α1 z − α2).

#include <array>
#include <string>

#include <Eigen/Dense>

#include "racsim/model/config_spec.h"

namespace racsim::model {

class MassSpringDamper {
 public:
  using State = Eigen::Vector2d;  ///< (y, y')
  MassSpringDamper(double m, double d, double k) : m_(m), d_(d), k_(k) {}
  State derivatives(double /*t*/, const State& s, double u) const {
    return State(s(1), (u - d_ * s(1) - k_ * s(0)) / m_);
  }
  /// Event: "m", "d" or "k" := value, *= value or += value.
  void apply(const std::string& name, ParamOp op, double value);
  double m() const { return m_; }
  double d() const { return d_; }
  double k() const { return k_; }

 private:
  double m_, d_, k_;
};

/// The mass-spring-damper as a one-joint arm of sim/rigid_run.h, for the blocks schemes
/// without a feedforward (pd, pid, decentralized): y is q, u is the joint's input (N).
class MsdJoint {
 public:
  static constexpr int kDof = 1;
  static constexpr bool kInputAffine = false;
  static constexpr bool kLinear = true;  // m, m/s, N
  using State = Eigen::Vector2d;
  MsdJoint(double m, double d, double k) : p_(m, d, k) {}
  int dof() const { return 1; }
  template <class U>
  State derivatives(double t, const State& s, const U& u) const { return p_.derivatives(t, s, u(0)); }
  void apply(const std::string& name, ParamOp op, double value) {
    p_.apply(name, op, value);
    mdk_ = {p_.m(), p_.d(), p_.k()};
  }
  /// No regressor: nothing to compare estimates with.
  const Eigen::VectorXd& parameters() const { return none_; }
  template <class Channels>
  void channels(Channels& c) const {
    c.push_back({"plant/mdk", "", "m, d, k after events", 3, mdk_.data(), {"m [kg]", "d [N*s/m]", "k [N/m]"}});
  }

 private:
  MassSpringDamper p_;
  std::array<double, 3> mdk_{p_.m(), p_.d(), p_.k()};
  Eigen::VectorXd none_;
};

/// Exact ZOH sampling of m y'' + d y' + k y = u at period T: (y, y')_{k+1} =
/// Φ (y, y')_k + Γ u_k with Φ = e^{AT}, Γ = ∫_0^T e^{As} ds B.
void zoh_discretize(double m, double d, double k, double T, Eigen::Matrix2d* Phi, Eigen::Vector2d* Gamma);

/// (α1, α2, α3, α4) of the ZOH equivalent at period T.
std::array<double, 4> zoh_arma(double m, double d, double k, double T);

}  // namespace racsim::model
