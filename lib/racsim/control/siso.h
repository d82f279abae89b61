#pragma once
// Chapter 2's single-input schemes for the mass-spring-damper, at their task's
// period T (one output per sample; the scheduler's delay and ZOH apply).
//
// Self-tuning regulator (2.2): recursive least squares (2.2.12)-(2.2.13) on
//   y_i = φ_{i−1}ᵀ θ,  φ_{i−1} = (y_{i−1}, y_{i−2}, u_{i−1}, u_{i−2}),  θ = (α1, α2, α3, α4)
// (u_j is the input the plant received over [t_j, t_{j+1}), so with a delay of
// d samples the regulator's own output of d samples earlier), then the
// one-step-ahead law with input weight λ (2.2.21):
//   u_i = α3 (r_{i+1} − α1 y_i − α2 y_{i−1} − α4 u_{i−1}) / (α3² + λ).
// Closed-loop poles (2.2.24): the roots of (α3 + λ/α3) z² + (α4 − λ α1/α3) z − λ α2/α3.
//
// MRAC by Lyapunov's method (2.3.2.1), e = y_m − y with the reference model's
// y_m, y_m', y_m'' (the trajectory), z = (p2 e + p3 e')/k_a, ρ2 = p2/p3 and P
// from Aᵀ P + P A = −Q, A = [0 1; −k_p/k_a −k_v/k_a] (2.3.19):
//   design (i), acceleration measured (2.3.25)-(2.3.26):
//     u = k_a y_m'' + k_v e' + k_p e + m_e y'' + d_e y' + k_e y,
//     m_e' = β2 z y'', d_e' = β3 z y', k_e' = β4 z y
//   design (ii), no acceleration (2.3.32)-(2.3.33):
//     u = k_a y_m'' + k_v e' + k_p e + m_e (y_m'' + ρ2 e') + d_e y' + k_e y,
//     m_e' = β2 z (y_m'' + ρ2 e'), d_e' = β3 z y', k_e' = β4 z y
//   (the scan prints d_e' = β3 z y in (2.3.31); (2.3.30)'s factor (d − d_e)
//   multiplies z y', which is what racsim uses). The estimates tend to
//   (m − k_a, d, k). Integrals by Tustin at T; the update uses the current sample.

#include <array>
#include <memory>
#include <string>

#include "racsim/control/tustin.h"
#include "racsim/core/channel.h"
#include "racsim/core/state_visitor.h"

namespace racsim::control {

/// One sample of a SISO loop: measured output and its derivatives, the
/// reference (model output) now and the reference at the next sample.
struct SisoSample {
  double t = 0;
  double y = 0, yd = 0, ydd = 0;  ///< measured (ydd only for MRAC design (i))
  double r = 0, rd = 0, rdd = 0;  ///< reference at t
  double r_next = 0;              ///< reference at t + T (the STR's target)
};

class SisoController {
 public:
  virtual ~SisoController() = default;
  /// u_k from the sample at t_k.
  virtual double update(const SisoSample& s) = 0;
  virtual void channels(ChannelList& out) const = 0;
  /// ‖estimates‖ for divergence checks.
  virtual double estimate_norm() const = 0;
  /// Number of estimated parameters and their true values for plant (m, d, k).
  virtual int parameter_count() const = 0;
  virtual void true_parameters(double m, double d, double k, double* out) const = 0;
  virtual const char* name() const = 0;
  /// Hands its state from sample to sample to v (core/state_visitor.h).
  virtual void visit_state(StateVisitor& v) = 0;
  /// Becomes a copy of o, a controller of the same kind and configuration (its sample count too).
  virtual void copy_from(const SisoController& o) = 0;
};

/// Recursive least squares (2.2.12)-(2.2.13) for y_i = φ_{i−1}ᵀ θ:
///   θ_i = θ_{i−1} + Ψ φ (y − φᵀ θ_{i−1})/(1 + φᵀ Ψ φ),  Ψ ← Ψ − Ψ φ φᵀ Ψ/(1 + φᵀ Ψ φ).
class RecursiveLeastSquares {
 public:
  RecursiveLeastSquares(const Eigen::Vector4d& theta0, const Eigen::Vector4d& psi0_diag)
      : theta_(theta0), Psi_(psi0_diag.asDiagonal()) {}
  void update(const Eigen::Vector4d& phi, double y) {
    const Eigen::Vector4d Pphi = Psi_ * phi;
    const double den = 1.0 + phi.dot(Pphi);
    theta_ += Pphi / den * (y - phi.dot(theta_));
    Psi_ -= Pphi * Pphi.transpose() / den;
  }
  const Eigen::Vector4d& theta() const { return theta_; }
  /// θ and Ψ's upper triangle (Ψ is symmetric: its 16 entries are 10 states; written back
  /// symmetric).
  void visit_state(StateVisitor& v, std::string_view owner) {
    v(owner, "theta", theta_.data(), 4, StateKind::estimate);
    double up[10];
    int k = 0;
    for (int j = 0; j < 4; ++j)
      for (int i = 0; i <= j; ++i) up[k++] = Psi_(i, j);
    v(owner, "Psi", up, 10, StateKind::estimate);
    k = 0;
    for (int j = 0; j < 4; ++j)
      for (int i = 0; i <= j; ++i) Psi_(i, j) = Psi_(j, i) = up[k++];
  }

 private:
  Eigen::Vector4d theta_;
  Eigen::Matrix4d Psi_;
};

class SelfTuningRegulator final : public SisoController {
 public:
  /// delay: samples between an output and the interval it acts on (the task's delay_samples).
  SelfTuningRegulator(const std::array<double, 4>& theta0, const std::array<double, 4>& psi0_diag, double lambda,
                      double T, int delay);
  double update(const SisoSample& s) override;
  void channels(ChannelList& out) const override;
  double estimate_norm() const override { return rls_.theta().norm(); }
  int parameter_count() const override { return 4; }
  void true_parameters(double m, double d, double k, double* out) const override;
  const char* name() const override { return "str"; }
  void visit_state(StateVisitor& v) override;
  void copy_from(const SisoController& o) override { *this = dynamic_cast<const SelfTuningRegulator&>(o); }
  /// Roots of (2.2.24) for θ and λ: (re1, im1, re2, im2).
  static std::array<double, 4> closed_loop_poles(const Eigen::Vector4d& theta, double lambda);

 private:
  RecursiveLeastSquares rls_;
  double lambda_, T_;
  int delay_;
  double y1_ = 0, y2_ = 0;  // y_{i−1}, y_{i−2}
  Eigen::VectorXd outputs_;  // ring of the last delay + 3 outputs
  long k_ = 0;
  std::array<double, 4> poles_{};
  double applied(long j) const;  // the input applied over [t_j, t_{j+1})
};

class MracLyapunov final : public SisoController {
 public:
  /// design: true = (i) with measured acceleration, false = (ii) auxiliary signal.
  MracLyapunov(bool acceleration, double ka, double kv, double kp, const Eigen::Matrix2d& Q,
               const Eigen::Vector3d& beta, const Eigen::Vector3d& x0, double T);
  double update(const SisoSample& s) override;
  void channels(ChannelList& out) const override;
  double estimate_norm() const override { return est_.state().norm(); }
  int parameter_count() const override { return 3; }
  void true_parameters(double m, double d, double k, double* out) const override;
  const char* name() const override { return "mrac"; }
  void visit_state(StateVisitor& v) override { est_.visit_state(v, "mrac", "estimates", "estimates.in_prev", StateKind::estimate, true); }
  void copy_from(const SisoController& o) override { *this = dynamic_cast<const MracLyapunov&>(o); }
  const Eigen::Matrix2d& P() const { return P_; }

 private:
  bool accel_;
  double ka_, kv_, kp_, rho1_, rho2_;
  Eigen::Matrix2d P_;
  TustinFilter<Eigen::Vector3d> est_;  // (m_e, d_e, k_e)
  double z_ = 0;
};

}  // namespace racsim::control
