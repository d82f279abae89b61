#include "racsim/model/regressor.h"

#include <cmath>
#include <stdexcept>

namespace racsim::model {

void CoupledRegressor7::evaluate(const JVec& q, const JVec& qd, const JVec& v, const JVec& a,
                                 RegressorMat& W) const {
  const double c2 = std::cos(q(1)), s2 = std::sin(q(1));
  const double c12 = std::cos(q(0) + q(1)), c1 = std::cos(q(0));
  W.setZero(2, 7);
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

ParamVec CoupledRegressor7::true_parameters(const PlantParameters& pp) const {
  const ParamVec& x = pp.link;
  ParamVec p(7);
  p << x(0), x(1), x(2), x(3), x(4), x(5) / 10, x(6) / 20;
  return p;
}

std::vector<std::string> CoupledRegressor7::parameter_names() const {
  return {"x1 [kg*m^2]", "x2 [kg*m^2]", "x3 [kg*m^2]", "x4 [N*m*s/rad]",
          "x5 [N*m*s/rad]", "x6/10 [N*m]", "x7/20 [N*m]"};
}

namespace {
// Joint-wise W (4.6.5)-(4.6.6): joint 1 in columns 0-5, joint 2 from column 6:
// (a1 + a2, a1 c2 + q1' v1 s2, [a2 if `actuator`], q2', 10 c12) — (6.6.12) adds a2.
void fill_jointwise(const JVec& q, const JVec& qd, const JVec& v, const JVec& a, bool actuator, RegressorMat& W) {
  const double c2 = std::cos(q(1)), s2 = std::sin(q(1));
  const double c12 = std::cos(q(0) + q(1)), c1 = std::cos(q(0));
  W.setZero(2, actuator ? 11 : 10);
  W(0, 0) = a(0) + a(1);
  W(0, 1) = (2 * a(0) + a(1)) * c2 - (qd(1) * v(0) + qd(0) * v(1) + qd(1) * v(1)) * s2;
  W(0, 2) = a(0);
  W(0, 3) = qd(0);
  W(0, 4) = 10 * c12;
  W(0, 5) = 20 * c1;
  int col = 6;
  W(1, col++) = a(0) + a(1);
  W(1, col++) = a(0) * c2 + qd(0) * v(0) * s2;
  if (actuator) W(1, col++) = a(1);
  W(1, col++) = qd(1);
  W(1, col) = 10 * c12;
}
}  // namespace

void JointRegressor10::evaluate(const JVec& q, const JVec& qd, const JVec& v, const JVec& a, RegressorMat& W) const {
  fill_jointwise(q, qd, v, a, false, W);
}

ParamVec JointRegressor10::true_parameters(const PlantParameters& pp) const {
  const ParamVec& x = pp.link;
  ParamVec p(10);
  p << x(0), x(1), x(2), x(3), x(5) / 10, x(6) / 20, x(0), x(1), x(4), x(5) / 10;
  return p;
}

std::vector<std::string> JointRegressor10::parameter_names() const {
  return {"x1 [kg*m^2]",  "x2 [kg*m^2]",  "x3 [kg*m^2]", "x4 [N*m*s/rad]", "x6/10 [N*m]",
          "x7/20 [N*m]", "x1 (joint 2) [kg*m^2]", "x2 (joint 2) [kg*m^2]", "x5 [N*m*s/rad]", "x6/10 (joint 2) [N*m]"};
}

void JointRegressor11::evaluate(const JVec& q, const JVec& qd, const JVec& v, const JVec& a, RegressorMat& W) const {
  fill_jointwise(q, qd, v, a, true, W);
}

ParamVec JointRegressor11::true_parameters(const PlantParameters& pp) const {
  const ParamVec& x = pp.link;
  ParamVec p(11);
  p << x(0), x(1), x(2), x(3), x(5) / 10, x(6) / 20, x(0), x(1), 0.0, x(4), x(5) / 10;
  if (pp.Je.size() == 2) {  // the reflected actuator terms (6.3.5)
    p(2) += pp.Je(0);
    p(3) += pp.Be(0);
    p(8) += pp.Je(1);
    p(9) += pp.Be(1);
  }
  return p;
}

std::vector<std::string> JointRegressor11::parameter_names() const {
  return {"x1 [kg*m^2]", "x2 [kg*m^2]", "x3+Je1 [kg*m^2]", "x4+Be1 [N*m*s/rad]", "x6/10 [N*m]", "x7/20 [N*m]",
          "x1 (joint 2) [kg*m^2]", "x2 (joint 2) [kg*m^2]", "Je2 [kg*m^2]", "x5+Be2 [N*m*s/rad]", "x6/10 (joint 2) [N*m]"};
}

void DecoupledRegressor4::evaluate(const JVec&, const JVec&, const JVec& v, const JVec& a, RegressorMat& W) const {
  W.setZero(2, 4);
  W(0, 0) = a(0);
  W(1, 1) = a(1);
  W(0, 2) = v(0);
  W(1, 3) = v(1);
}

ParamVec DecoupledRegressor4::true_parameters(const PlantParameters& pp) const {
  const ParamVec& x = pp.link;
  ParamVec p(4);
  p << x(0) + x(2), x(0), x(3), x(4);
  return p;
}

std::vector<std::string> DecoupledRegressor4::parameter_names() const {
  return {"Md11 [kg*m^2]", "Md22 [kg*m^2]", "D1 [N*m*s/rad]", "D2 [N*m*s/rad]"};
}

std::vector<std::string> TwoLinkRegressors::names() const {
  return {"coupled7", "jointwise10", "jointwise11", "decoupled4"};
}

std::string TwoLinkRegressors::default_for(const std::string& scheme) const {
  if (scheme == "robust") return "jointwise10";     // (4.6.5)-(4.6.6)
  if (scheme == "flexible") return "jointwise11";   // (6.6.11)-(6.6.12)
  if (scheme == "decentralized") return "decoupled4";  // (5.3.11)
  return "coupled7";                                // (3.6.10)-(3.6.11)
}

std::unique_ptr<Regressor> TwoLinkRegressors::make(const std::string& name) const {
  if (name == "coupled7") return std::make_unique<CoupledRegressor7>();
  if (name == "jointwise10") return std::make_unique<JointRegressor10>();
  if (name == "jointwise11") return std::make_unique<JointRegressor11>();
  if (name == "decoupled4") return std::make_unique<DecoupledRegressor4>();
  throw std::invalid_argument("unknown regressor: " + name);
}

}  // namespace racsim::model
