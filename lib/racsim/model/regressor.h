#pragma once
// Regressors W(q, q', v, a) with W x = M(q) a + C(q, q') v + D v + g(q) (3.4.11),
// n x m for an arm of n joints. In the controller v = σ' and a = σ'' + ρ y.
// Each regressor has its own parameter vector; true_parameters() maps the
// plant's parameters onto it (for logging and for "x0: true"; the controller
// never reads the plant). A plant's link model offers a family of them
// (RegressorFamily), named in the scenario's feedforward.regressor.

#include <memory>
#include <string>
#include <vector>

#include "racsim/core/types.h"

namespace racsim::model {

/// Largest parameter count of any regressor (storage bound, no heap use).
inline constexpr int kMaxParams = 256;
using ParamVec = Eigen::Matrix<double, Eigen::Dynamic, 1, 0, kMaxParams, 1>;
using RegressorMat = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, 0, kMaxJoints, kMaxParams>;

/// What a regressor's true vector is made of: the plant's own parameters
/// (x1..x7 of the two-link arm; a serial arm's standard parameters) and, on a
/// flexible-joint arm under the compensator, the reflected actuator inertia and
/// damping per joint, Je = K_t⁻¹ N² Ja and Be = K_t⁻¹ N² Ba (6.3.5); empty on a rigid arm.
struct PlantParameters {
  ParamVec link;
  JVec Je, Be;
};

class Regressor {
 public:
  virtual ~Regressor() = default;
  virtual const char* name() const = 0;
  /// n, the number of joints (rows).
  virtual int dof() const = 0;
  /// m, the number of parameters.
  virtual int size() const = 0;
  /// Fills W (n x m).
  virtual void evaluate(const JVec& q, const JVec& qd, const JVec& v, const JVec& a, RegressorMat& W) const = 0;
  /// The regressor's true parameter vector (m) for the plant's parameters.
  virtual ParamVec true_parameters(const PlantParameters& p) const = 0;
  /// Each parameter's name and unit ("x1 [kg*m^2]"), for the output file.
  virtual std::vector<std::string> parameter_names() const = 0;
};

/// y = W x with the sum over columns in order (the order the results are pinned to).
inline void regressor_times(const RegressorMat& W, const ParamVec& x, JVec& y) {
  const Eigen::Index n = W.rows(), m = W.cols();
  const double* w = W.data();  // column-major, n rows
  const double* xv = x.data();
  y.resize(n);
  for (Eigen::Index i = 0; i < n; ++i) {
    double s = 0;
    for (Eigen::Index j = 0; j < m; ++j) s += w[i + j * n] * xv[j];
    y(i) = s;
  }
}
/// g = W^T y with the sum over rows in order.
inline void regressor_transpose_times(const RegressorMat& W, const JVec& y, ParamVec& g) {
  const Eigen::Index n = W.rows(), m = W.cols();
  const double* w = W.data();
  const double* yv = y.data();
  g.resize(m);
  for (Eigen::Index j = 0; j < m; ++j) {
    const double* col = w + j * n;
    double s = col[0] * yv[0];
    for (Eigen::Index i = 1; i < n; ++i) s += col[i] * yv[i];
    g(j) = s;
  }
}

/// The regressors a plant's link model offers, by name.
class RegressorFamily {
 public:
  virtual ~RegressorFamily() = default;
  /// The names feedforward.regressor accepts (besides "auto").
  virtual std::vector<std::string> names() const = 0;
  /// The regressor called `name` (throws std::invalid_argument for another name).
  virtual std::unique_ptr<Regressor> make(const std::string& name) const = 0;
  /// What "auto" means for a scheme: the regressor the thesis uses with it on this arm.
  virtual std::string default_for(const std::string& scheme) const = 0;
  /// True when its regressors can leave parts of the model out (feedforward.compensate).
  virtual bool partial_models() const { return false; }
};

/// The two-link arm's regressors: coupled7, jointwise10, jointwise11, decoupled4.
class TwoLinkRegressors final : public RegressorFamily {
 public:
  std::vector<std::string> names() const override;
  std::unique_ptr<Regressor> make(const std::string& name) const override;
  std::string default_for(const std::string& scheme) const override;
};

/// Coupled 7-parameter regressor (3.6.10)-(3.6.11). Gravity columns scaled by
/// 10 and 20, so the true vector is (x1, x2, x3, x4, x5, x6/10, x7/20).
class CoupledRegressor7 final : public Regressor {
 public:
  const char* name() const override { return "coupled7"; }
  int dof() const override { return 2; }
  int size() const override { return 7; }
  void evaluate(const JVec& q, const JVec& qd, const JVec& v, const JVec& a, RegressorMat& W) const override;
  ParamVec true_parameters(const PlantParameters& p) const override;
  std::vector<std::string> parameter_names() const override;
};

/// Joint-wise 10-parameter regressor (4.6.5)-(4.6.6): joint 1 owns columns 1-6,
/// joint 2 columns 7-10; the damping columns use q' (not σ'), so
/// W x = M a + C v + D q' + g. True vector (x1, x2, x3, x4, x6/10, x7/20, x1, x2, x5, x6/10).
class JointRegressor10 final : public Regressor {
 public:
  const char* name() const override { return "jointwise10"; }
  int dof() const override { return 2; }
  int size() const override { return 10; }
  void evaluate(const JVec& q, const JVec& qd, const JVec& v, const JVec& a, RegressorMat& W) const override;
  ParamVec true_parameters(const PlantParameters& p) const override;
  std::vector<std::string> parameter_names() const override;
};

/// Joint-wise 11-parameter regressor with actuator terms (6.6.11)-(6.6.12): as
/// jointwise10 plus w9 = a2 for joint 2's reflected actuator inertia, w10 = q2',
/// w11 = 10 cos(q1+q2). True vector (x1, x2, x3 + Je1, x4 + Be1, x6/10, x7/20,
/// x1, x2, Je2, x5 + Be2, x6/10) with Je = K_t⁻¹ N² Ja, Be = K_t⁻¹ N² Ba (6.3.5)
/// (Je = Be = 0 when the plant parameters have none).
class JointRegressor11 final : public Regressor {
 public:
  const char* name() const override { return "jointwise11"; }
  int dof() const override { return 2; }
  int size() const override { return 11; }
  void evaluate(const JVec& q, const JVec& qd, const JVec& v, const JVec& a, RegressorMat& W) const override;
  ParamVec true_parameters(const PlantParameters& p) const override;
  std::vector<std::string> parameter_names() const override;
};

/// Decoupled regressor (5.3.11): W x = M_d a + D v with diagonal M_d and D,
/// W = [a1 0 v1 0; 0 a2 0 v2], parameters (M_d11, M_d22, D1, D2). M depends on
/// q2, so M_d has no single true value: the logged one is the diagonal of M
/// averaged over q2, (x1 + x3, x1), with (x4, x5).
class DecoupledRegressor4 final : public Regressor {
 public:
  const char* name() const override { return "decoupled4"; }
  int dof() const override { return 2; }
  int size() const override { return 4; }
  void evaluate(const JVec& q, const JVec& qd, const JVec& v, const JVec& a, RegressorMat& W) const override;
  ParamVec true_parameters(const PlantParameters& p) const override;
  std::vector<std::string> parameter_names() const override;
};


}  // namespace racsim::model
