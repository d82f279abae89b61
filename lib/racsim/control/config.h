#pragma once
// Controller configuration: the composite law of SPEC 3 as blocks, each on a
// task (period, delay). Named schemes preset the blocks and the thesis's gains;
// `composite` uses exactly the blocks given.
//
//   u = W Σ_j x̄_j                 feedforward (regressor W, adaptation x̄_j' + P2j x̄_j = P1j W^T y)
//     + O(s) y                    feedback, O = K1 δ(s+β)/((s+γ)(s+δ)), by default K1 y
//     + K2 f, f' + P3 f = K2 y    integral (PI when P3 = 0)
//     + Σ_j z_j ∘ F̂_j[y ∘ z_j]    adaptive feedback, z_j = F̌_j[y]

#include <algorithm>
#include <cmath>
#include <optional>
#include <string>
#include <vector>

#include "racsim/core/diag.h"
#include "racsim/core/named_map.h"
#include "racsim/core/strings.h"
#include "racsim/model/config_spec.h"
#include "racsim/model/regressor.h"

namespace racsim::control {

struct TaskConfig {
  double period = 0.002;  ///< s
  int delay_samples = 1;  ///< output applied this many periods after its sample
  template <class A>
  void visit(A& a) {
    a("period", period, Spec::positive("s"));
    a("delay_samples", delay_samples, Spec::nonnegative("samples").at_most(1000));
  }
};

/// Initial estimate x̄(0): "zero", "true" (the plant's parameters at t = 0,
/// resolved when the scenario is loaded), explicit values, or fractions of the
/// true values. After resolution only `values` is used.
struct InitialEstimate {
  enum class Kind { zero, true_values, values, fraction_of_true };
  Kind kind = Kind::zero;
  std::vector<double> values;  ///< values, or fractions for fraction_of_true
  /// fraction_of_true: the fractions are a pattern repeated over the m parameters (the
  /// presets' (1/2, 1/4, 1/2, ...)); not a key: a file gives m fractions, or one for all.
  bool cyclic = false;
};

struct FeedforwardConfig {
  std::string task = "feedforward";
  /// A regressor of the plant's family (model/regressor.h); "auto" is resolved to the
  /// one the thesis uses with the scheme on this arm (resolve()).
  std::string regressor = "auto";
  double rho = 0.0;  ///< 1/s, ρ in a = σ'' + ρ y
  InitialEstimate x0;
  /// Compute the ρ M̄ y part of W x̄ on this task (a feedback rate) instead of with
  /// W x̄: M̄ ρ y = [W(q, q', 0, ρ y) − W(q, q', 0, 0)] x̄. Empty: with W x̄.
  std::optional<std::string> rho_task;
  /// The parts of the model W x̄ compensates (a serial arm's regressors): inertia (M a),
  /// coriolis (C v), gravity (g), friction (f). Empty: all of them.
  std::vector<std::string> compensate;
  template <class A>
  void visit(A& a) {
    a("task", task);
    a("regressor", regressor);  // checked against the plant's regressors (Scenario)
    a("rho", rho, Spec::nonnegative("1/s"));
    a("x0", x0, Spec::any("parameter units"));
    a("rho_task", rho_task);
    if (!A::kWriting || !compensate.empty()) a("compensate", compensate);
    for (std::size_t i = 0; i < compensate.size(); ++i)
      a.check_choice(compensate[i], {"inertia", "coriolis", "gravity", "friction"}, "compensate." + std::to_string(i));
  }
};

/// x̄' + P2 x̄ = P W^T y (4.4.13), per parameter, Tustin at the period of the
/// task that updates it. The leak P2 is fixed (law sigma: P2 = 0 is the pure
/// integrator, P2 > 0 σ-modification) or switched on bounds x* (thesis's
/// improved laws):
///   deadzone_abs (4.4.19): p2_i = 0 if |x̄_i| < x*_i, else p5_i (|x̄_i| − x*_i)
///   deadzone_pos (4.4.20): p2_i = 0 if 0 < x̄_i < x*_i, else p5_i
/// evaluated on the previous estimate x̄_{k−1}.
struct AdaptationConfig {
  Diag P;                     ///< adaptation gain P (= P1), scalar or per parameter
  Diag P2 = 0.0;              ///< law sigma: the leak, 1/s
  std::string law = "sigma";  ///< sigma, deadzone_abs, deadzone_pos
  Diag x_star;                ///< deadzone laws: bounds per parameter (parameter units)
  Diag p5;                    ///< deadzone laws: leak gain outside the bounds
  std::optional<std::string> task;  ///< task whose period updates x̄ (default: the feedforward's)
  /// true: P is divided, per parameter, by the mean squared norm of the regressor's column along
  /// the reference (W at q = r, q' = v = r', a = r''), so that every estimate adapts at a
  /// comparable rate (what the thesis's 10 and 20 do for its gravity columns). resolve() writes
  /// the resulting per-parameter P.
  std::optional<bool> normalize;
  template <class A>
  void visit(A& a) {
    a("P", P, Spec::nonnegative());
    a("normalize", normalize);
    a("P2", P2, Spec::nonnegative("1/s"));
    a("law", law, Spec::one_of({"sigma", "deadzone_abs", "deadzone_pos"}));
    a("x_star", x_star, Spec::nonnegative("parameter units"));
    a("p5", p5, Spec::nonnegative());
    a("task", task);
    const bool dz = law != "sigma";
    a.check(!dz || (!x_star.empty() && !p5.empty()), "law", "the deadzone laws need x_star and p5");
    a.check(dz || (!a.has("x_star") && !a.has("p5")), a.has("x_star") ? "x_star" : "p5",
            "x_star and p5 belong to the deadzone laws (law: deadzone_abs or deadzone_pos)");
  }
};

/// A further adaptation filter x̄_j (j ≥ 2), x̄_j(0) = 0, sharing W (4.4.12):
/// {P, P2}, or chapter 3's F_j = a b/(s + b) as {a, b} (P = a b, P2 = b).
struct ExtraAdaptationConfig {
  Diag P, P2 = 0.0;
  Diag a, b;
  template <class A>
  void visit(A& ar) {
    ar("P", P, Spec::nonnegative());
    ar("P2", P2, Spec::nonnegative("1/s"));
    ar("a", a, Spec::nonnegative());
    ar("b", b, Spec::nonnegative("1/s"));
    const bool ch3 = ar.has("a") || ar.has("b");
    ar.check(!ch3 || (ar.has("a") && ar.has("b") && !ar.has("P") && !ar.has("P2")), ar.has("a") ? "a" : "b",
             "give {P, P2} or chapter 3's {a, b}, not a mix");
    ar.check(ch3 || !P.empty(), "P", "required: the adaptation gain (or give a and b)");
  }
  /// (P, P2) of either form, m values each.
  std::pair<Diag, Diag> gains() const;
};

/// O(s) = K1 δ (s + β)/((s + γ)(s + δ)) (3.4.26) per joint; δ = .inf gives
/// K1 (s + β)/(s + γ), and γ = β a plain gain K1 (the default).
struct FeedbackConfig {
  std::string task = "feedback";
  Diag K1;            ///< N·m·s/rad, per joint (ch. 3: α)
  Diag beta = 0.0;    ///< 1/s
  Diag gamma = 0.0;   ///< 1/s (0: an integrator)
  Diag delta = HUGE_VAL;  ///< 1/s, .inf allowed
  template <class A>
  void visit(A& a) {
    a("task", task);
    a("K1", K1, Spec::nonnegative("N*m*s/rad"));
    a("beta", beta, Spec::nonnegative("1/s"));
    a("gamma", gamma, Spec::nonnegative("1/s"));
    a("delta", delta, Spec::positive("1/s").inf_allowed());
  }
  /// True when O(s) is the plain gain K1 (γ = β and δ = ∞ on every joint of n).
  bool plain_gain(int n) const;
};

/// Adaptive feedback block (SPEC 3): z = F̌[y], ĥ = F̂[y ∘ z], u = z ∘ ĥ.
/// Chapter 3 form (3.4.28): F̌ = ǎ b̌/(s + b̌), F̂ = â b̂/(s + b̂).
/// Chapters 4-6 form: Y_f' + P_f Y_f = P_f Y, h' + P4 h = K3 Y_f y, u = K3 Y_f h,
/// the same block with ǎ = 1, b̌ = P_f, b̂ = P4, â b̂ = K3².
struct AdaptiveFeedbackConfig {
  std::string task = "feedback";
  std::optional<Diag> Pf, K3, P4;                      ///< chapters 4-6
  std::optional<Diag> a_check, b_check, a_hat, b_hat;  ///< chapter 3
  template <class A>
  void visit(A& a) {
    a("task", task);
    a("Pf", Pf, Spec::nonnegative("1/s"));
    a("K3", K3, Spec::nonnegative());
    a("P4", P4, Spec::nonnegative("1/s"));
    a("a_check", a_check, Spec::nonnegative());
    a("b_check", b_check, Spec::nonnegative("1/s"));
    a("a_hat", a_hat, Spec::nonnegative());
    a("b_hat", b_hat, Spec::nonnegative("1/s"));
    const bool ch4 = Pf || K3 || P4, ch3 = a_check || b_check || a_hat || b_hat;
    a.check(!(ch4 && ch3), ch4 ? (Pf ? "Pf" : K3 ? "K3" : "P4") : "a_check",
            "give chapters 4-6's {Pf, K3, P4} or chapter 3's {a_check, b_check, a_hat, b_hat}, not a mix");
    a.check(!ch4 || (Pf && K3 && P4), Pf ? (K3 ? "K3" : "Pf") : "Pf", "chapters 4-6 form needs Pf, K3 and P4");
    a.check(!ch3 || (a_check && b_check && a_hat && b_hat), "a_check",
            "chapter 3 form needs a_check, b_check, a_hat and b_hat");
    a.check(ch3 || ch4, "task", "give {Pf, K3, P4} or {a_check, b_check, a_hat, b_hat}");
  }
  /// Internal form per joint: z = cz/(s + bz)[y], ĥ = ch/(s + bh)[y z].
  struct Gains {
    JVec cz, bz, ch, bh;
  };
  /// The gains for n joints.
  Gains gains(int n) const;
};

struct IntegralConfig {
  std::string task = "feedback";
  Diag K2;        ///< per joint
  Diag P3 = 0.0;  ///< 1/s; 0 = pure integral (PI)
  template <class A>
  void visit(A& a) {
    a("task", task);
    a("K2", K2, Spec::nonnegative("sqrt(N*m/rad)"));
    a("P3", P3, Spec::nonnegative("1/s"));
  }
};

/// Chapter 2's self-tuning regulator (control/siso.h), for the mass-spring-damper.
struct StrConfig {
  std::string task = "control";
  double lambda = 0.0;           ///< input weight λ of (2.2.19)
  std::vector<double> theta0;    ///< θ̂0 = (α1, α2, α3, α4), required
  Diag Psi0 = 1000.0;            ///< Ψ0 (diagonal) of (2.2.5)
  template <class A>
  void visit(A& a) {
    a("task", task);
    a("lambda", lambda, Spec::nonnegative());
    a("theta0", theta0, Spec::any());
    a("Psi0", Psi0, Spec::positive());
  }
};

/// Chapter 2's MRAC by Lyapunov's method (control/siso.h), for the mass-spring-damper.
struct MracConfig {
  std::string task = "control";
  std::string design = "auxiliary";  ///< acceleration (2.3.25) or auxiliary (2.3.32)
  double ka = 0.5;                   ///< acceleration gain, 0 < k_a < m
  double kv = 20.0;                  ///< velocity gain
  double kp = 100.0;                 ///< position gain
  Diag Q = 1.0;                      ///< Q of (2.3.19), diagonal (2 values)
  Diag beta = 10.0;                  ///< (β2, β3, β4), adaptation gains of m_e, d_e, k_e
  std::vector<double> x0{0.0, 0.0, 0.0};  ///< (m_e, d_e, k_e) at t = 0
  template <class A>
  void visit(A& a) {
    a("task", task);
    a("design", design, Spec::one_of({"acceleration", "auxiliary"}));
    a("ka", ka, Spec::positive());
    a("kv", kv, Spec::positive());
    a("kp", kp, Spec::positive());
    a("Q", Q, Spec::positive());
    a("beta", beta, Spec::nonnegative());
    a("x0", x0, Spec::any());
    a.check(Q.fits(2), "Q", "expected a scalar or 2 values");
    a.check(beta.fits(3), "beta", "expected a scalar or 3 values (beta2, beta3, beta4)");
    a.check(x0.size() == 3, "x0", "expected 3 values (m_e, d_e, k_e)");
  }
};

/// Flexibility compensator (SPEC 3, (6.2.11), (6.2.16), (6.5.7)-(6.5.9)) on its own task:
///   ua = K_nt N⁻¹ u_ta + uc,   uc = −H2(s) (K_cv v' + K_cp v),   H2 = P6/(s + P6)
/// with v, v' from the measured link and actuator signals (Tustin for H2).
/// K_nt given directly, or from a nominal stiffness: K_nt = (N⁻¹ K_nc + K_cp) K_nc⁻¹ N.
struct FlexibilityConfig {
  std::string task = "flexibility";
  Diag Kcv;          ///< N*m*s/rad (actuator side per unit v')
  Diag Kcp;          ///< N*m/rad
  Diag P6 = 300.0;   ///< 1/s, low-pass break of H2
  Diag Knt;          ///< gain on the link-side torque (resolved from Knc when not given)
  Diag Knc;          ///< N*m/rad, nominal stiffness for K_nt
  template <class A>
  void visit(A& a) {
    a("task", task);
    a("Kcv", Kcv, Spec::nonnegative("N*m*s/rad"));
    a("Kcp", Kcp, Spec::nonnegative("N*m/rad"));
    a("P6", P6, Spec::positive("1/s"));
    a("Knt", Knt, Spec::positive());
    a("Knc", Knc, Spec::positive("N*m/rad"));
    if constexpr (A::kReading)
      if (a.has("Knc") && !a.has("Knt")) Knt = Diag();  // K_nt will come from K_nc
    a.check(!Kcv.empty() && !Kcp.empty(), "Kcv", "required: Kcv and Kcp");
    a.check(!(a.has("Knt") && a.has("Knc")), "Knc", "give Knt or Knc, not both");
    a.check(!Knt.empty() || !Knc.empty(), "Knt", "required: Knt, or Knc to derive it (6.2.16)");
  }
};

/// A selection's checks at key `motion`: 6 entries, each 0 (force) or 1 (motion), so that
/// S = R diag(motion) Rᵀ is an orthogonal projection.
template <class A>
void check_selection(A& a, const std::vector<double>& motion) {
  a.check(motion.size() == 6, "motion", "expected 6 values, one per direction (x, y, z, rx, ry, rz)");
  for (std::size_t i = 0; i < motion.size(); ++i)
    a.check(motion[i] == 0.0 || motion[i] == 1.0, "motion." + std::to_string(i),
            "expected 0 (a force direction) or 1 (a motion direction), found " + format_number(motion[i]) +
                ": the selection S = R diag(motion) R^T must be an orthogonal projection (S^2 = S)");
}

/// A per-direction gain at key `key`: unset (when `optional`), a scalar, or 6 values.
template <class A>
void check_six(A& a, const char* key, const Diag& d, bool optional = false) {
  a.check((optional && d.empty()) || d.fits(6), key, "expected a scalar or 6 values (x, y, z, rx, ry, rz)");
}
/// A wrench at key `key`: 6 values.
template <class A>
void check_wrench(A& a, const char* key, const std::vector<double>& w) {
  a.check(w.size() == 6, key, "expected 6 values (fx, fy, fz, nx, ny, nz)");
}

/// From time t on, the selection `motion` (a phase of a task: approach, press, lift-off).
struct TaskPhaseConfig {
  double t = 0;  ///< s
  std::vector<double> motion{1.0, 1.0, 1.0, 1.0, 1.0, 1.0};
  template <class A>
  void visit(A& a) {
    a("t", t, Spec::nonnegative("s"));
    a("motion", motion, Spec::any("1"));
    check_selection(a, motion);
  }
};

/// The task frame of the task-space blocks (force_blocks.h, task_space.h) and its selection: the
/// frame's axes in base coordinates, and per direction (x, y, z, rx, ry, rz of those axes) 1 for
/// motion or 0 for force. Any other entry would not make S a projection.
struct TaskSpaceConfig {
  std::vector<double> rpy{0.0, 0.0, 0.0};              ///< rad, roll-pitch-yaw (URDF's Rz(y) Ry(p) Rx(r))
  std::vector<double> motion{1.0, 1.0, 1.0, 1.0, 1.0, 1.0};  ///< 1 motion, 0 force, per direction
  /// true: every joint-space block sees the joint signals of the motion directions only: e, e'
  /// projected by P = J+ S J (J+ by damped least squares), y = P e' + Lambda P e, sigma' = q' + y,
  /// sigma'' = P r'' + Lambda P e' (the adaptive hybrid law's motion part; docs/force_control.md).
  bool project = false;
  /// Later selections, in time order: from phases[i].t on (at the samples), motion is phases[i].motion.
  std::vector<TaskPhaseConfig> phases;
  template <class A>
  void visit(A& a) {
    a("rpy", rpy, Spec::any("rad"));
    a("motion", motion, Spec::any("1"));
    a("project", project);
    a("phases", phases);
    for (std::size_t i = 1; i < phases.size(); ++i)
      a.check(phases[i].t > phases[i - 1].t, "phases." + std::to_string(i) + ".t",
              "expected the phases in time order (after " + format_number(phases[i - 1].t) + " s)");
    a.check(rpy.size() == 3, "rpy", "expected 3 values (roll, pitch, yaw)");
    check_selection(a, motion);
  }
};

/// The motion directions' PD of a hybrid law: F = S (Kp e_x + Kd e_v), u = J^T F (force_blocks.h).
/// Gains per direction of the task frame (a scalar for all six).
struct TaskMotionConfig {
  std::string task = "feedback";
  Diag Kp;  ///< N/m (x, y, z), N*m/rad (rx, ry, rz)
  Diag Kd;  ///< N*s/m, N*m*s/rad
  template <class A>
  void visit(A& a) {
    a("task", task);
    a("Kp", Kp, Spec::nonnegative("N/m, N*m/rad"));
    a("Kd", Kd, Spec::nonnegative("N*s/m, N*m*s/rad"));
    a.check(!Kp.empty() && !Kd.empty(), Kp.empty() ? "Kp" : "Kd", "required: Kp and Kd (no thesis values)");
    check_six(a, "Kp", Kp);
    check_six(a, "Kd", Kd);
  }
};

/// The environment's stiffness estimated along one force direction (force_blocks.h): the force
/// block's Kf and Ki are designed for K_ref and scaled by K_ref / K_hat.
struct StiffnessConfig {
  std::string task = "feedback";
  double K_ref = 0;         ///< N/m: the stiffness the force gains are designed for (required)
  double K0 = 0;            ///< N/m: the first estimate (0: K_ref)
  double forgetting = 0.995;  ///< rho of the recursive least squares, (0, 1]
  double F_min = 1.0;       ///< N: samples with a smaller applied force (no contact) do not update
  std::optional<int> direction;  ///< 0, 1, 2 (x, y, z of the task frame); default: the first force one
  template <class A>
  void visit(A& a) {
    a("task", task);
    a("K_ref", K_ref, Spec::positive("N/m"));
    a("K0", K0, Spec::nonnegative("N/m"));
    a("forgetting", forgetting, Spec::positive().at_most(1.0));
    a("F_min", F_min, Spec::nonnegative("N"));
    a("direction", direction);
    a.check(K_ref > 0, "K_ref", "required: the stiffness the force gains are designed for (> 0)");
    a.check(!direction || (*direction >= 0 && *direction <= 2), "direction", "expected 0, 1 or 2 (x, y, z)");
  }
};

/// The force directions' loop of a hybrid law: F = (I - S)(F_d + Kf e_F + Ki int e_F - Kd v),
/// e_F = F_d - (the wrench the tool applies), v the tool's measured twist, u = J^T F (force_blocks.h).
struct ForceConfig {
  std::string task = "feedback";
  std::vector<double> F_d{0.0, 0.0, 0.0, 0.0, 0.0, 0.0};  ///< N, N*m: the wrench to apply, task frame
  Diag Kf = 0.0;        ///< 1: proportional gain on the force error
  Diag Ki;              ///< 1/s: integral gain
  Diag Kd = 0.0;        ///< N*s/m, N*m*s/rad: damping of the force directions (active damping)
  Diag windup = HUGE_VAL;  ///< N*s, N*m*s: |int e_F| at most this, per direction
  std::optional<StiffnessConfig> stiffness;  ///< Kf, Ki scaled by K_ref / K_hat
  template <class A>
  void visit(A& a) {
    a("task", task);
    a("F_d", F_d, Spec::any("N, N*m"));
    a("Kf", Kf, Spec::nonnegative("1"));
    a("Ki", Ki, Spec::nonnegative("1/s"));
    a("Kd", Kd, Spec::nonnegative("N*s/m, N*m*s/rad"));
    a("windup", windup, Spec::positive("N*s, N*m*s").inf_allowed());
    a("stiffness", stiffness);
    check_wrench(a, "F_d", F_d);
    a.check(!Ki.empty(), "Ki", "required: the force loop's integral gain (0 for none)");
    for (const auto& [k, d] : {std::pair<const char*, const Diag*>{"Kf", &Kf}, {"Ki", &Ki}, {"Kd", &Kd}, {"windup", &windup}})
      check_six(a, k, *d, true);
  }
};

/// Impedance control: F = K e_x + D e_v + F_d in every direction of the task frame, u = J^T F.
struct ImpedanceConfig {
  std::string task = "feedback";
  Diag K;  ///< N/m, N*m/rad
  Diag D;  ///< N*s/m, N*m*s/rad
  std::vector<double> F_d{0.0, 0.0, 0.0, 0.0, 0.0, 0.0};  ///< N, N*m, task frame
  template <class A>
  void visit(A& a) {
    a("task", task);
    a("K", K, Spec::nonnegative("N/m, N*m/rad"));
    a("D", D, Spec::nonnegative("N*s/m, N*m*s/rad"));
    a("F_d", F_d, Spec::any("N, N*m"));
    a.check(!K.empty() && !D.empty(), K.empty() ? "K" : "D", "required: K and D");
    check_six(a, "K", K);
    check_six(a, "D", D);
    check_wrench(a, "F_d", F_d);
  }
};

/// Admittance control: the reference's offset per direction, M dx'' + D dx' + K dx = e_F, moves the
/// joint reference by J+ dx; the block's own joint PD u = K1 (y + dq' + Lambda dq) tracks it.
struct AdmittanceConfig {
  std::string task = "feedback";
  Diag M = 0.0;  ///< kg, kg*m^2: the admittance's mass (0: first order)
  Diag D;        ///< N*s/m, N*m*s/rad (> 0)
  Diag K = 0.0;  ///< N/m, N*m/rad
  std::vector<double> F_d{0.0, 0.0, 0.0, 0.0, 0.0, 0.0};  ///< N, N*m: the wrench to apply, task frame
  Diag K1;       ///< N*m*s/rad per joint: the joint position loop's gain on y
  template <class A>
  void visit(A& a) {
    a("task", task);
    a("M", M, Spec::nonnegative("kg, kg*m^2"));
    a("D", D, Spec::positive("N*s/m, N*m*s/rad"));
    a("K", K, Spec::nonnegative("N/m, N*m/rad"));
    a("F_d", F_d, Spec::any("N, N*m"));
    a("K1", K1, Spec::nonnegative("N*m*s/rad"));
    a.check(!D.empty(), "D", "required: the admittance's damping (> 0)");
    a.check(!K1.empty(), "K1", "required: the joint position loop's gain");
    for (const auto& [k, d] : {std::pair<const char*, const Diag*>{"M", &M}, {"D", &D}, {"K", &K}})
      check_six(a, k, *d, true);
    check_wrench(a, "F_d", F_d);
  }
};

/// True for the single-input schemes of chapter 2 (they need plant type msd).
inline bool is_siso_scheme(const std::string& s) { return s == "str" || s == "mrac"; }

/// Scheme names and the blocks each one uses.
std::vector<std::string> scheme_names();
/// Sections (feedforward, adaptation, feedback, integral) scheme `name` uses; all for composite.
std::vector<std::string> scheme_sections(const std::string& name);

struct ControllerConfig {
  std::string scheme = "slotine_li";
  Diag lambda = 20.0;     ///< Λ, 1/s
  bool prestart = false;  ///< held outputs at t = 0 equal the outputs computed at t = 0
  NamedMap<TaskConfig> tasks;
  std::optional<FeedforwardConfig> feedforward;
  std::optional<AdaptationConfig> adaptation;
  std::vector<ExtraAdaptationConfig> extra_adaptation;
  std::optional<FeedbackConfig> feedback;
  std::optional<IntegralConfig> integral;
  std::vector<AdaptiveFeedbackConfig> adaptive_feedback;
  std::optional<StrConfig> str;
  std::optional<MracConfig> mrac;
  std::optional<FlexibilityConfig> flexibility;
  std::optional<TaskSpaceConfig> task_space;
  std::optional<TaskMotionConfig> task_motion;
  std::optional<ForceConfig> force;
  std::optional<ImpedanceConfig> impedance;
  std::optional<AdmittanceConfig> admittance;

  /// True when a block acts in task space (it needs the run's task-space signals and a tool).
  bool task_space_blocks() const { return task_motion || force || impedance || admittance; }
  /// True when the run must fill the task-space signals: a task-space block, or joint signals
  /// projected onto the motion directions.
  bool needs_task_signals() const { return task_space_blocks() || (task_space && task_space->project); }
  /// True when a block reads the force/torque sensor.
  bool force_blocks() const { return force || admittance; }

  /// The configuration of scheme `name` with the thesis's defaults.
  static ControllerConfig preset(const std::string& name);
  /// Replace everything but the scheme name with the scheme's thesis defaults.
  void apply_scheme_defaults() { *this = preset(scheme); }

  template <class A>
  void visit(A& a) {
    a("scheme", scheme, Spec::one_of(scheme_names()));
    if constexpr (A::kReading) apply_scheme_defaults();
    a("lambda", lambda, Spec::positive("1/s"));
    a("prestart", prestart);
    a("tasks", tasks);
    a("feedforward", feedforward);
    a("adaptation", adaptation);
    a("extra_adaptation", extra_adaptation);
    a("feedback", feedback);
    a("integral", integral);
    a("adaptive_feedback", adaptive_feedback);
    a("str", str);
    a("mrac", mrac);
    a("flexibility", flexibility);
    a("task_space", task_space);
    a("task_motion", task_motion);
    a("force", force);
    a("impedance", impedance);
    a("admittance", admittance);
    // A named scheme takes only its own blocks (an empty list adds none).
    const auto allowed = scheme_sections(scheme);
    for (const char* s : {"feedforward", "adaptation", "extra_adaptation", "feedback", "integral", "adaptive_feedback",
                          "str", "mrac", "flexibility", "task_space", "task_motion", "force", "impedance", "admittance"}) {
      const bool ok = std::find(allowed.begin(), allowed.end(), s) != allowed.end();
      const std::string k = s;
      const bool empty_list = (k == "extra_adaptation" && extra_adaptation.empty()) ||
                              (k == "adaptive_feedback" && adaptive_feedback.empty());
      a.check(ok || !a.has(s) || empty_list, s,
              std::string("not a block of scheme ") + scheme + " (use scheme: composite to combine blocks freely)");
    }
    cross_checks(a);
  }

 private:
  template <class A>
  void cross_checks(A& a) {
    const auto task_names = tasks.names();
    a.check(feedforward.has_value() == adaptation.has_value(), feedforward ? "feedforward" : "adaptation",
            "feedforward and adaptation go together");
    a.check(feedforward || extra_adaptation.empty(), "extra_adaptation", "needs a feedforward");
    if (feedforward) {
      a.check_choice(feedforward->task, task_names, "feedforward.task");
      if (feedforward->rho_task) a.check_choice(*feedforward->rho_task, task_names, "feedforward.rho_task");
      if (adaptation) {
        a.check(!adaptation->P.empty(), "adaptation.P", "required: the adaptation gain");
        if (adaptation->task) a.check_choice(*adaptation->task, task_names, "adaptation.task");
      }
    }
    if (feedback) {
      a.check_choice(feedback->task, task_names, "feedback.task");
      a.check(!feedback->K1.empty(), "feedback.K1", "required: the feedback gain");
    }
    if (integral) {
      a.check_choice(integral->task, task_names, "integral.task");
      a.check(!integral->K2.empty(), "integral.K2", "required (the thesis gives no default for K2)");
    }
    for (std::size_t j = 0; j < adaptive_feedback.size(); ++j)
      a.check_choice(adaptive_feedback[j].task, task_names, "adaptive_feedback." + std::to_string(j) + ".task");
    if (str) {
      a.check_choice(str->task, task_names, "str.task");
      a.check(str->theta0.size() == 4, "str.theta0", "required: 4 values (alpha1, alpha2, alpha3, alpha4) of (2.2.2)");
      a.check(str->Psi0.fits(4), "str.Psi0", "expected a scalar or 4 values");
    }
    if (mrac) a.check_choice(mrac->task, task_names, "mrac.task");
    if (flexibility) a.check_choice(flexibility->task, task_names, "flexibility.task");
    if (task_motion) a.check_choice(task_motion->task, task_names, "task_motion.task");
    if (force) a.check_choice(force->task, task_names, "force.task");
    if (force && force->stiffness) a.check_choice(force->stiffness->task, task_names, "force.stiffness.task");
    if (impedance) a.check_choice(impedance->task, task_names, "impedance.task");
    if (admittance) a.check_choice(admittance->task, task_names, "admittance.task");
    const int task_laws = (impedance ? 1 : 0) + (admittance ? 1 : 0) + (task_motion || force ? 1 : 0);
    a.check(task_laws <= 1, impedance ? "impedance" : "admittance",
            "impedance, admittance and a hybrid law (task_motion, force) act on the same directions: give one of them");
    a.check(feedforward || feedback || integral || !adaptive_feedback.empty() || str || mrac || task_space_blocks(),
            "scheme",
            "the controller has no blocks");
    // Every task the YAML names runs a block: one that no block names is misspelt (--set creates it).
    std::vector<std::string> used;
    auto use = [&](const std::string& t) {
      if (std::find(used.begin(), used.end(), t) == used.end()) used.push_back(t);
    };
    if (feedforward) {
      use(feedforward->task);
      if (feedforward->rho_task) use(*feedforward->rho_task);
      if (adaptation && adaptation->task) use(*adaptation->task);
    }
    if (feedback) use(feedback->task);
    if (integral) use(integral->task);
    for (const auto& af : adaptive_feedback) use(af.task);
    if (str) use(str->task);
    if (mrac) use(mrac->task);
    if (flexibility) use(flexibility->task);
    if (task_motion) use(task_motion->task);
    if (force) use(force->task);
    if (force && force->stiffness) use(force->stiffness->task);
    if (impedance) use(impedance->task);
    if (admittance) use(admittance->task);
    for (const auto& name : task_names) {  // (a scheme's own default tasks may go unused)
      if (std::find(used.begin(), used.end(), name) != used.end() || !a.has_path("tasks." + name)) continue;
      std::string msg = "task \"" + name + "\" runs no block";
      const std::string close = closest_match(name, used);
      if (!close.empty()) msg += "; did you mean \"" + close + "\"?";
      a.check(false, "tasks." + name, msg + " (the blocks run on: " + join(used, ", ") + ")");
    }
  }

 public:
  /// The checks that need the plant: every per-joint gain fits n joints, every
  /// per-parameter gain the regressor's m parameters (m < 0: no feedforward).
  /// Keys are reported under `prefix` ("controller.").
  template <class A>
  void size_checks(A& a, const std::string& prefix, int n, int m) const {
    const std::string per_joint = "expected a scalar or " + std::to_string(n) + " values, one per joint (the plant has " +
                                  std::to_string(n) + (n == 1 ? " joint)" : " joints)");
    auto joint = [&](const Diag& d, const std::string& key) {
      const bool thesis_default = n != 2 && d.values.size() == 2 && !a.has_path(prefix + key);
      a.check(d.empty() || d.fits(n), prefix + key,
              thesis_default ? per_joint + "; the default is the thesis's two-link value, give this key" : per_joint);
    };
    joint(lambda, "lambda");
    if (admittance) joint(admittance->K1, "admittance.K1");
    if (feedback) {
      const std::pair<const char*, const Diag*> gains[] = {
          {"K1", &feedback->K1}, {"beta", &feedback->beta}, {"gamma", &feedback->gamma}, {"delta", &feedback->delta}};
      for (const auto& [k, d] : gains) joint(*d, std::string("feedback.") + k);
      if (feedback->beta.fits(n) && feedback->gamma.fits(n) && feedback->delta.fits(n)) {
        const JVec b = feedback->beta.expand<JVec>(n), g = feedback->gamma.expand<JVec>(n),
                   d = feedback->delta.expand<JVec>(n);
        for (int i = 0; i < n; ++i) {
          a.check(b(i) >= g(i), prefix + "feedback.gamma", "(3.4.26) needs beta >= gamma");
          a.check(d(i) > b(i) || (b(i) == g(i) && std::isinf(d(i))), prefix + "feedback.delta",
                  "(3.4.26) needs delta > beta");
        }
      }
    }
    if (integral) {
      joint(integral->K2, "integral.K2");
      joint(integral->P3, "integral.P3");
    }
    for (std::size_t j = 0; j < adaptive_feedback.size(); ++j) {
      const auto& b = adaptive_feedback[j];
      const std::string p = "adaptive_feedback." + std::to_string(j) + ".";
      const std::pair<const char*, const std::optional<Diag>*> gains[] = {
          {"Pf", &b.Pf},           {"K3", &b.K3},         {"P4", &b.P4},       {"a_check", &b.a_check},
          {"b_check", &b.b_check}, {"a_hat", &b.a_hat}, {"b_hat", &b.b_hat}};
      for (const auto& [k, d] : gains)
        if (*d) joint(**d, p + k);
    }
    if (flexibility) {
      const std::pair<const char*, const Diag*> gains[] = {
          {"Kcv", &flexibility->Kcv}, {"Kcp", &flexibility->Kcp}, {"P6", &flexibility->P6},
          {"Knt", &flexibility->Knt}, {"Knc", &flexibility->Knc}};
      for (const auto& [k, d] : gains) joint(*d, std::string("flexibility.") + k);
    }
    if (!feedforward || m < 0) return;
    const std::string nm = "expected a scalar or " + std::to_string(m) + " values (regressor " +
                           feedforward->regressor + " has " + std::to_string(m) + " parameters)";
    const auto& x0 = feedforward->x0;
    using K = InitialEstimate::Kind;
    const bool x0_ok = x0.kind == K::zero || x0.kind == K::true_values ||
                       x0.values.size() == static_cast<std::size_t>(m) ||
                       (x0.kind == K::fraction_of_true && (x0.cyclic || x0.values.size() == 1));
    a.check(x0_ok, prefix + "feedforward.x0",
            "expected " + std::to_string(m) + " values for regressor " + feedforward->regressor +
                (x0.kind == K::fraction_of_true ? " (or one fraction for all)" : ""));
    if (adaptation) {
      a.check(adaptation->P.empty() || adaptation->P.fits(m), prefix + "adaptation.P", nm);
      a.check(adaptation->P2.fits(m), prefix + "adaptation.P2", nm);
      a.check(adaptation->x_star.empty() || adaptation->x_star.fits(m), prefix + "adaptation.x_star", nm);
      a.check(adaptation->p5.empty() || adaptation->p5.fits(m), prefix + "adaptation.p5", nm);
    }
    for (std::size_t j = 0; j < extra_adaptation.size(); ++j) {
      const auto [P, P2] = extra_adaptation[j].gains();
      a.check(P.fits(m) && P2.fits(m), prefix + "extra_adaptation." + std::to_string(j), nm);
    }
  }
};

}  // namespace racsim::control
