#pragma once
// Controller configuration: the composite law of SPEC 3 as blocks, each on a
// task (period, delay). Named schemes (pd, pid, slotine_li) preset the blocks
// and the thesis's gains; `composite` uses exactly the blocks given.
//
//   u = W x̄                    feedforward (regressor W, adaptation x̄' + P2 x̄ = P W^T y)
//     + K1 y                   feedback (the ch. 3 α)
//     + K2 f, f' + P3 f = K2 y integral (PI when P3 = 0)

#include <algorithm>
#include <optional>
#include <string>
#include <vector>

#include "racsim/core/diag.h"
#include "racsim/core/named_map.h"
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
};

struct FeedforwardConfig {
  std::string task = "feedforward";
  std::string regressor = "coupled7";
  double rho = 0.0;  ///< 1/s, ρ in a = σ'' + ρ y
  InitialEstimate x0;
  template <class A>
  void visit(A& a) {
    a("task", task);
    a("regressor", regressor, Spec::one_of(model::regressor_names()));
    a("rho", rho, Spec::nonnegative("1/s"));
    a("x0", x0, Spec::any("parameter units"));
  }
};

/// x̄' + P2 x̄ = P W^T y (4.4.13); P2 = 0 is the pure integrator of ch. 3.
struct AdaptationConfig {
  Diag P;         ///< adaptation gain P (= P1), scalar or per parameter
  Diag P2 = 0.0;  ///< σ-modification leak, 1/s
  template <class A>
  void visit(A& a) {
    a("P", P, Spec::nonnegative());
    a("P2", P2, Spec::nonnegative("1/s"));
  }
};

struct FeedbackConfig {
  std::string task = "feedback";
  Diag K1;  ///< N·m·s/rad, per joint (ch. 3: α)
  template <class A>
  void visit(A& a) {
    a("task", task);
    a("K1", K1, Spec::nonnegative("N*m*s/rad"));
  }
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
  std::optional<FeedbackConfig> feedback;
  std::optional<IntegralConfig> integral;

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
    const auto allowed = scheme_sections(scheme);
    for (const char* s : {"feedforward", "adaptation", "feedback", "integral"}) {
      const bool ok = std::find(allowed.begin(), allowed.end(), s) != allowed.end();
      a.check(ok || !a.has(s), s,
              std::string("not a block of scheme ") + scheme + " (use scheme: composite to combine blocks freely)");
    }
    a("feedforward", feedforward);
    a("adaptation", adaptation);
    a("feedback", feedback);
    a("integral", integral);
    // Cross-checks: sizes, task names, required gains.
    a.check(lambda.fits(kJoints), "lambda", "expected a scalar or 2 values");
    a.check(feedforward.has_value() == adaptation.has_value(), feedforward ? "feedforward" : "adaptation",
            "feedforward and adaptation go together");
    const auto task_names = tasks.names();
    if (feedforward) {
      a.check_choice(feedforward->task, task_names, "feedforward.task");
      const int m = model::make_regressor(feedforward->regressor)->size();
      const auto& x0 = feedforward->x0;
      a.check(x0.kind == InitialEstimate::Kind::zero || x0.kind == InitialEstimate::Kind::true_values ||
                  x0.values.size() == static_cast<std::size_t>(m),
              "feedforward.x0", "expected " + std::to_string(m) + " values for regressor " + feedforward->regressor);
      if (adaptation) {
        a.check(!adaptation->P.empty(), "adaptation.P", "required: the adaptation gain");
        a.check(adaptation->P.empty() || adaptation->P.fits(m), "adaptation.P",
                "expected a scalar or " + std::to_string(m) + " values");
        a.check(adaptation->P2.fits(m), "adaptation.P2", "expected a scalar or " + std::to_string(m) + " values");
      }
    }
    if (feedback) {
      a.check_choice(feedback->task, task_names, "feedback.task");
      a.check(!feedback->K1.empty(), "feedback.K1", "required: the feedback gain");
      a.check(feedback->K1.empty() || feedback->K1.fits(kJoints), "feedback.K1", "expected a scalar or 2 values");
    }
    if (integral) {
      a.check_choice(integral->task, task_names, "integral.task");
      a.check(!integral->K2.empty(), "integral.K2", "required (the thesis gives no default for K2)");
      a.check(integral->K2.empty() || integral->K2.fits(kJoints), "integral.K2", "expected a scalar or 2 values");
      a.check(integral->P3.fits(kJoints), "integral.P3", "expected a scalar or 2 values");
    }
    a.check(feedforward || feedback || integral, "scheme", "the controller has no blocks");
  }
};

}  // namespace racsim::control
