#include "racsim/model/msd.h"

#include <stdexcept>
#include <unsupported/Eigen/MatrixFunctions>

namespace racsim::model {

void MassSpringDamper::apply(const std::string& name, ParamOp op, double value) {
  double* p = name == "m" ? &m_ : name == "d" ? &d_ : name == "k" ? &k_ : nullptr;
  if (!p) throw std::invalid_argument("unknown plant parameter for an event: " + name);
  apply_op(*p, op, value);
}

void zoh_discretize(double m, double d, double k, double T, Eigen::Matrix2d* Phi, Eigen::Vector2d* Gamma) {
  // exp of [[A T, B T], [0, 0]] gives Φ and Γ together.
  Eigen::Matrix3d M = Eigen::Matrix3d::Zero();
  M(0, 1) = T;
  M(1, 0) = -k / m * T;
  M(1, 1) = -d / m * T;
  M(1, 2) = T / m;
  const Eigen::Matrix3d E = M.exp();
  *Phi = E.topLeftCorner<2, 2>();
  *Gamma = E.topRightCorner<2, 1>();
}

std::array<double, 4> zoh_arma(double m, double d, double k, double T) {
  Eigen::Matrix2d Phi;
  Eigen::Vector2d Gamma;
  zoh_discretize(m, d, k, T, &Phi, &Gamma);
  const double tr = Phi.trace();
  const double cg = Gamma(0);
  const double cpg = (Phi * Gamma)(0);
  return {tr, -Phi.determinant(), cg, cpg - tr * cg};
}

}  // namespace racsim::model
