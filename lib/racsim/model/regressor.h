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

/// Joint-wise 10-parameter regressor (4.6.5)-(4.6.6): joint 1 owns columns 1-6,
/// joint 2 columns 7-10; the damping columns use q' (not σ'), so
/// W x = M a + C v + D q' + g. True vector (x1, x2, x3, x4, x6/10, x7/20, x1, x2, x5, x6/10).
class JointRegressor10 final : public Regressor {
 public:
  const char* name() const override { return "jointwise10"; }
  int size() const override { return 10; }
  void evaluate(const Vec2& q, const Vec2& qd, const Vec2& v, const Vec2& a, RegressorMat& W) const override;
  ParamVec true_parameters(const ArmX& x) const override;
  std::vector<std::string> parameter_names() const override;
};

/// Joint-wise 11-parameter regressor with actuator terms (6.6.11)-(6.6.12): as
/// jointwise10 plus w9 = a2 for joint 2's reflected actuator inertia, w10 = q2',
/// w11 = 10 cos(q1+q2). True vector (x1, x2, x3 + Je1, x4 + Be1, x6/10, x7/20,
/// x1, x2, Je2, x5 + Be2, x6/10) with Je = K_t⁻¹ N² Ja, Be = K_t⁻¹ N² Ba (6.3.5):
/// true_parameters() gives it with Je = Be = 0 (the link side); add_actuator()
/// adds them.
class JointRegressor11 final : public Regressor {
 public:
  const char* name() const override { return "jointwise11"; }
  int size() const override { return 11; }
  void evaluate(const Vec2& q, const Vec2& qd, const Vec2& v, const Vec2& a, RegressorMat& W) const override;
  ParamVec true_parameters(const ArmX& x) const override;
  std::vector<std::string> parameter_names() const override;
  /// Adds the reflected actuator terms Je, Be (per joint) to a true vector.
  static void add_actuator(ParamVec& p, const Vec2& Je, const Vec2& Be);
};

/// Decoupled regressor (5.3.11): W x = M_d a + D v with diagonal M_d and D,
/// W = [a1 0 v1 0; 0 a2 0 v2], parameters (M_d11, M_d22, D1, D2). M depends on
/// q2, so M_d has no single true value: the logged one is the diagonal of M
/// averaged over q2, (x1 + x3, x1), with (x4, x5).
class DecoupledRegressor4 final : public Regressor {
 public:
  const char* name() const override { return "decoupled4"; }
  int size() const override { return 4; }
  void evaluate(const Vec2& q, const Vec2& qd, const Vec2& v, const Vec2& a, RegressorMat& W) const override;
  ParamVec true_parameters(const ArmX& x) const override;
  std::vector<std::string> parameter_names() const override;
};

/// Names accepted by make_regressor.
std::vector<std::string> regressor_names();
/// The regressor called `name` (one of regressor_names()).
std::unique_ptr<Regressor> make_regressor(const std::string& name);

}  // namespace racsim::model
