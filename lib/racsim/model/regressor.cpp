#include "racsim/model/regressor.h"

#include <cmath>
#include <stdexcept>

namespace racsim::model {

void CoupledRegressor7::evaluate(const Vec2& q, const Vec2& qd, const Vec2& v, const Vec2& a,
                                 RegressorMat& W) const {
  const double c2 = std::cos(q(1)), s2 = std::sin(q(1));
  const double c12 = std::cos(q(0) + q(1)), c1 = std::cos(q(0));
  W.setZero(kJoints, 7);
  // Row 1 (joint 1).
  W(0, 0) = a(0) + a(1);
  W(0, 1) = c2 * (2 * a(0) + a(1)) - s2 * (qd(1) * v(0) + qd(0) * v(1) + qd(1) * v(1));
  W(0, 2) = a(0);
  W(0, 3) = v(0);
  W(0, 5) = 10 * c12;
  W(0, 6) = 20 * c1;
  // Row 2 (joint 2).
  W(1, 0) = a(0) + a(1);
  W(1, 1) = c2 * a(0) + s2 * qd(0) * v(0);
  W(1, 4) = v(1);
  W(1, 5) = 10 * c12;
}

ParamVec CoupledRegressor7::true_parameters(const ArmX& x) const {
  ParamVec p(7);
  p << x(0), x(1), x(2), x(3), x(4), x(5) / 10, x(6) / 20;
  return p;
}

std::vector<std::string> CoupledRegressor7::parameter_names() const {
  return {"x1 [kg*m^2]", "x2 [kg*m^2]", "x3 [kg*m^2]", "x4 [N*m*s/rad]",
          "x5 [N*m*s/rad]", "x6/10 [N*m]", "x7/20 [N*m]"};
}

std::vector<std::string> regressor_names() { return {"coupled7"}; }

std::unique_ptr<Regressor> make_regressor(const std::string& name) {
  if (name == "coupled7") return std::make_unique<CoupledRegressor7>();
  throw std::invalid_argument("unknown regressor: " + name);
}

}  // namespace racsim::model
