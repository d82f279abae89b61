#pragma once
// Reading a serial arm from a URDF file (TinyXML into urdfdom_headers' types):
// masses, centres of mass, inertia tensors, joint axes and origins, limits and
// <dynamics damping friction> (link-side viscous and Coulomb friction).
//
// The arm is the chain of movable joints (revolute, continuous, prismatic) from
// the root link; fixed joints are folded in: the transforms before the first
// movable joint into its origin, a link hanging on a fixed joint (a tool, a
// sensor) lumped into the movable link it hangs from. Bad input throws an
// InputError that names the file, the line and the element: a file that is not
// URDF, a tree that is not a chain (branches of movable joints, loops), a
// floating or planar joint, a movable link without <inertial>, a negative mass,
// an inertia tensor with a negative eigenvalue, a number that is not decimal, limits out of order,
// a negative effort, velocity, damping or friction, a zero axis, derived quantities that are not
// finite. The reader is iterative and linear in the file's size: the text is checked for its
// nesting depth, element and link counts, and one <robot> with nothing after it, before TinyXML
// parses it. Physically odd but usable data
// (a zero mass, an inertia that breaks the triangle inequality) are warnings.

#include <string>
#include <vector>

#include "racsim/model/serial_arm.h"

namespace racsim::io {

/// Limits of the XML read, checked on the text before it is parsed (docs/reliability.md): the
/// shipped PUMA 560 nests 5 deep and has 8 links and 83 elements.
constexpr int kMaxUrdfDepth = 64;
constexpr std::size_t kMaxUrdfElements = 200000;
constexpr std::size_t kMaxUrdfLinks = 10000;

/// The arm of the URDF file at `path` (as given in messages), its warnings in `warnings`.
model::SerialDescription read_urdf(const std::string& path, std::vector<std::string>* warnings);

}  // namespace racsim::io
