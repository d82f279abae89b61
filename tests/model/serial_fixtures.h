#pragma once
// Plant descriptions the serial-arm tests share: the 6-DOF PUMA 560 of SPEC 9
// (Corke & Armstrong-Hélouvry 1994, standard DH, drives on) and the thesis's
// two-link arm written as a serial arm (point masses at the link ends, a base
// that turns joint 1's axis horizontal, viscous drives G = 1).

#include <cmath>
#include <vector>

#include "racsim/model/plant_config.h"

namespace racsim::testing_support {

inline model::PlantConfig puma560_dh() {
  model::PlantConfig c;
  c.type = "serial";
  const double p2 = M_PI / 2;
  c.dh = {{0.672, 0, p2}, {0, 0.4318, 0}, {0.15005, 0.0203, -p2}, {0.4318, 0, p2}, {0, 0, -p2}, {0, 0, 0}};
  auto link = [](double m, std::vector<double> r, std::vector<double> I) {
    model::LinkConfig l;
    l.m = m;
    l.r = std::move(r);
    l.I = std::move(I);
    return l;
  };
  c.links = {link(0, {0, 0, 0}, {0, 0.35, 0, 0, 0, 0}),
             link(17.4, {-0.3638, 0.006, 0.2275}, {0.13, 0.524, 0.539, 0, 0, 0}),
             link(4.8, {-0.0203, -0.0141, 0.070}, {0.066, 0.086, 0.0125, 0, 0, 0}),
             link(0.82, {0, 0.019, 0}, {1.8e-3, 1.3e-3, 1.8e-3, 0, 0, 0}),
             link(0.34, {0, 0, 0}, {0.3e-3, 0.4e-3, 0.3e-3, 0, 0, 0}),
             link(0.09, {0, 0, 0.032}, {0.15e-3, 0.15e-3, 0.04e-3, 0, 0, 0})};
  c.drives.Jm = Diag(std::vector<double>{200e-6, 200e-6, 200e-6, 33e-6, 33e-6, 33e-6});
  c.drives.G = Diag(std::vector<double>{-62.6111, 107.815, -53.7063, 76.0364, 71.923, 76.686});
  c.drives.B = Diag(std::vector<double>{1.48e-3, 0.817e-3, 1.38e-3, 71.2e-6, 82.6e-6, 36.7e-6});
  c.drives.Tc_pos = Diag(std::vector<double>{0.395, 0.126, 0.132, 11.2e-3, 9.26e-3, 3.96e-3});
  c.drives.Tc_neg = Diag(std::vector<double>{-0.435, -0.071, -0.105, -16.9e-3, -14.5e-3, -10.5e-3});
  return c;
}

inline model::PlantConfig thesis_two_link_dh() {
  model::PlantConfig c;
  c.type = "serial";
  c.dh = {{0, 0.432, 0}, {0, 0.432, 0}};
  model::LinkConfig l1, l2;
  l1.m = 15.91;
  l2.m = 11.36;
  c.links = {l1, l2};
  c.drives.B = Diag(std::vector<double>{10.8, 3.2});
  c.base = model::BaseConfig{{0, 0, 0}, {M_PI / 2, 0, 0}};
  return c;
}

}  // namespace racsim::testing_support
