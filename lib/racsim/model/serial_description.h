#pragma once
// Building a SerialDescription (model/serial_arm.h) from a scenario's DH table
// (the URDF reader is io/urdf_reader.h), the drives and the base pose both
// forms share, and the physical checks of a link's inertial data.

#include <memory>
#include <string>
#include <vector>

#include "racsim/model/plant_config.h"
#include "racsim/model/serial_arm.h"

namespace racsim::model {

/// The arm of a DH table (cfg.dh, cfg.links, cfg.convention), without drives or base.
SerialDescription serial_from_dh(const PlantConfig& cfg);

/// Sets every link's drive (cfg.drives, per joint) and places the base (cfg.base); then every
/// link's fixed rotations A_i and P_i go through exact_quarter_turns.
void apply_drives_and_base(const PlantConfig& cfg, SerialDescription& d);

/// A rotation within 4 ulp (8.9e-16), entry by entry, of a signed permutation (a product of quarter
/// turns: a DH α of ±π/2 as a double, whose cosine is 6.1e-17, or the same angles in a URDF's rpy)
/// as that permutation exactly; any other rotation unchanged. The arm is then the one its author
/// wrote, and the kernels skip its products with 0 and ±1 (model/serial_arm.cpp).
Eigen::Matrix3d exact_quarter_turns(const Eigen::Matrix3d& R);

/// Rotation of roll-pitch-yaw angles, URDF's convention Rz(yaw) Ry(pitch) Rx(roll).
Eigen::Matrix3d rpy_rotation(double roll, double pitch, double yaw);
/// The inertia tensor of (xx, yy, zz, xy, yz, xz).
Eigen::Matrix3d inertia_tensor(double xx, double yy, double zz, double xy, double yz, double xz);

/// What is wrong with a link's inertial data: an error (a negative mass, an inertia with a
/// negative eigenvalue) or "" in `error`; usable but physically odd data (a zero mass, an
/// inertia that breaks the triangle inequality) as warnings, each naming the link.
void check_link_physics(const SerialLink& l, std::string* error, std::vector<std::string>* warnings);

/// The description of a serial plant: attached to cfg.arm when the scenario is loaded
/// (io/scenario_yaml.cpp), or built here from its DH table when it was not.
std::shared_ptr<const SerialDescription> serial_description(const PlantConfig& cfg);

}  // namespace racsim::model
