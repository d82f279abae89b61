#pragma once
// Regressors W(q, q', v, a) with W x = M(q) a + C(q, q') v + D v + g(q) (3.4.11).
// In the controller v = σ' and a = σ'' + ρ y. Each regressor has its own
// parameter vector; true_parameters() maps the plant's x1..x7 onto it (for
// logging and for "x0: true"; the controller never reads the plant).

#include <memory>
#include <string>
#include <vector>

#include "racsim/core/types.h"
#include "racsim/model/rigid_arm.h"

namespace racsim::model {

/// Largest parameter count of any regressor (storage bound, no heap use).
inline constexpr int kMaxParams = 16;
using ParamVec = Eigen::Matrix<double, Eigen::Dynamic, 1, 0, kMaxParams, 1>;
using RegressorMat = Eigen::Matrix<double, kJoints, Eigen::Dynamic, 0, kJoints, kMaxParams>;

class Regressor {
 public:
  virtual ~Regressor() = default;
  virtual const char* name() const = 0;
  /// m, the number of parameters.
  virtual int size() const = 0;
  /// Fills W (2 x m).
  virtual void evaluate(const Vec2& q, const Vec2& qd, const Vec2& v, const Vec2& a, RegressorMat& W) const = 0;
  /// The regressor's true parameter vector (m) for plant parameters x1..x7.
  virtual ParamVec true_parameters(const ArmX& x) const = 0;
  /// Units of each parameter, for the output file.
  virtual std::vector<std::string> parameter_names() const = 0;
};

/// Coupled 7-parameter regressor (3.6.10)-(3.6.11). Gravity columns scaled by
/// 10 and 20, so the true vector is (x1, x2, x3, x4, x5, x6/10, x7/20).
class CoupledRegressor7 final : public Regressor {
 public:
  const char* name() const override { return "coupled7"; }
  int size() const override { return 7; }
  void evaluate(const Vec2& q, const Vec2& qd, const Vec2& v, const Vec2& a, RegressorMat& W) const override;
  ParamVec true_parameters(const ArmX& x) const override;
  std::vector<std::string> parameter_names() const override;
};

/// Names accepted by make_regressor.
std::vector<std::string> regressor_names();
/// The regressor called `name` (one of regressor_names()).
std::unique_ptr<Regressor> make_regressor(const std::string& name);

}  // namespace racsim::model
