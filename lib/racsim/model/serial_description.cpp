#include "racsim/model/serial_description.h"

#include <cmath>
#include <limits>
#include <stdexcept>

#include <Eigen/Eigenvalues>

#include "racsim/core/strings.h"

namespace racsim::model {

using Eigen::Matrix3d;
using Eigen::Vector3d;

namespace {
Matrix3d rot_x(double a) { return Eigen::AngleAxisd(a, Vector3d::UnitX()).toRotationMatrix(); }
}  // namespace

Matrix3d rpy_rotation(double roll, double pitch, double yaw) {
  return (Eigen::AngleAxisd(yaw, Vector3d::UnitZ()) * Eigen::AngleAxisd(pitch, Vector3d::UnitY()) *
          Eigen::AngleAxisd(roll, Vector3d::UnitX()))
      .toRotationMatrix();
}

Matrix3d inertia_tensor(double xx, double yy, double zz, double xy, double yz, double xz) {
  Matrix3d I;
  I << xx, xy, xz, xy, yy, yz, xz, yz, zz;
  return I;
}

SerialDescription serial_from_dh(const PlantConfig& cfg) {
  SerialDescription d;
  d.source = "plant.dh";
  d.g0 = cfg.g0;
  const bool modified = cfg.convention == "modified";
  for (std::size_t i = 0; i < cfg.dh.size(); ++i) {
    const auto& row = cfg.dh[i];
    const double dd = row.at(0), a = row.at(1), alpha = row.at(2), offset = row.size() > 3 ? row[3] : 0.0;
    SerialLink l;
    l.joint = "joint" + std::to_string(i + 1);
    const LinkConfig& lc = cfg.links.at(i);
    l.name = lc.name.empty() ? "link" + std::to_string(i + 1) : lc.name;
    l.offset = offset;
    if (modified) {  // Craig: Rx(α_{i−1}) Tx(a_{i−1}) Rz(θ_i) Tz(d_i)
      l.RA = rot_x(alpha);
      l.pA = Vector3d(a, 0, 0);
      l.pP = Vector3d(0, 0, dd);
    } else {  // standard: Rz(θ_i) Tz(d_i) Tx(a_i) Rx(α_i)
      l.RP = rot_x(alpha);
      l.pP = Vector3d(a, 0, dd);
    }
    l.m = lc.m;
    l.c = Vector3d(lc.r.at(0), lc.r.at(1), lc.r.at(2));
    l.Ic = inertia_tensor(lc.I.at(0), lc.I.at(1), lc.I.at(2), lc.I.at(3), lc.I.at(4), lc.I.at(5));
    d.links.push_back(l);
  }
  return d;
}

void apply_drives_and_base(const PlantConfig& cfg, SerialDescription& d) {
  const int n = d.dof();
  const auto& dr = cfg.drives;
  const JVec Jm = dr.Jm.expand<JVec>(n), G = dr.G.expand<JVec>(n), B = dr.B.expand<JVec>(n),
             Tp = dr.Tc_pos.expand<JVec>(n), Tn = dr.Tc_neg.expand<JVec>(n);
  for (int i = 0; i < n; ++i) {
    auto& l = d.links[static_cast<std::size_t>(i)];
    l.Jm = Jm(i), l.G = G(i), l.B = B(i), l.Tc_pos = Tp(i), l.Tc_neg = Tn(i);
  }
  d.g0 = cfg.g0;
  if (cfg.base && !d.links.empty()) {  // world <- frame 0, in front of the first joint's own A
    const Matrix3d R = rpy_rotation(cfg.base->rpy.at(0), cfg.base->rpy.at(1), cfg.base->rpy.at(2));
    const Vector3d p(cfg.base->xyz.at(0), cfg.base->xyz.at(1), cfg.base->xyz.at(2));
    auto& first = d.links.front();
    first.pA = p + R * first.pA;
    first.RA = R * first.RA;
  }
  for (auto& l : d.links) l.RA = exact_quarter_turns(l.RA), l.RP = exact_quarter_turns(l.RP);
}

Matrix3d exact_quarter_turns(const Matrix3d& R) {
  constexpr double tol = 4 * std::numeric_limits<double>::epsilon();
  Matrix3d P;
  for (int r = 0; r < 3; ++r)
    for (int c = 0; c < 3; ++c) {
      const double x = R(r, c);
      if (std::abs(x) <= tol) {
        P(r, c) = 0;
      } else if (std::abs(std::abs(x) - 1) <= tol) {
        P(r, c) = x > 0 ? 1 : -1;
      } else {
        return R;  // not near a signed permutation
      }
    }
  // One ±1 in every row and column, and the determinant +1 (a rotation, not a reflection).
  for (int k = 0; k < 3; ++k)
    if (P.row(k).cwiseAbs().sum() != 1 || P.col(k).cwiseAbs().sum() != 1) return R;
  return P.determinant() == 1 ? P : R;
}

void check_link_physics(const SerialLink& l, std::string* error, std::vector<std::string>* warnings) {
  error->clear();
  if (!(l.m >= 0)) {
    *error = "a negative mass (" + format_number(l.m) + " kg)";
    return;
  }
  const Eigen::SelfAdjointEigenSolver<Matrix3d> es(l.Ic, Eigen::EigenvaluesOnly);
  const Vector3d ev = es.eigenvalues();  // ascending
  const double scale = std::max(1e-300, ev.cwiseAbs().maxCoeff());
  if (ev(0) < -1e-12 * scale) {
    *error = "an inertia tensor with a negative eigenvalue (" + format_short(ev(0), 4) +
             " kg*m^2): not a physical body";
    return;
  }
  if (l.m == 0) warnings->push_back("link " + l.name + ": zero mass");
  // Principal moments of a real body: each at most the sum of the other two.
  if (ev(2) > (ev(0) + ev(1)) * (1 + 1e-9) + 1e-15 * scale) {
    // A moment at round-off of the largest is printed as the 0 it stands for.
    auto moment = [&](double x) { return format_short(std::abs(x) < 1e-12 * scale ? 0.0 : x, 4); };
    warnings->push_back("link " + l.name + ": its inertia breaks the triangle inequality (principal moments " +
                        moment(ev(0)) + ", " + moment(ev(1)) + ", " + moment(ev(2)) + " kg*m^2)");
  }
}

std::shared_ptr<const SerialDescription> serial_description(const PlantConfig& cfg) {
  if (cfg.arm) return cfg.arm;
  if (!cfg.urdf.empty()) throw std::invalid_argument("the URDF file " + cfg.urdf + " was not read (load the scenario)");
  SerialDescription d = serial_from_dh(cfg);
  apply_drives_and_base(cfg, d);
  return std::make_shared<const SerialDescription>(std::move(d));
}

}  // namespace racsim::model
