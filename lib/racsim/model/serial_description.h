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

/// Sets every link's drive (cfg.drives, per joint) and places the base (cfg.base).
void apply_drives_and_base(const PlantConfig& cfg, SerialDescription& d);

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
