#pragma once
// Fixed-size linear algebra types used throughout racsim. All are Eigen
// fixed-size objects, so nothing in the step loop touches the heap.

#include <Eigen/Dense>

namespace racsim {

/// Number of joints of the two-link arm (links 2 and 3 of a PUMA 560).
inline constexpr int kJoints = 2;

using Vec2 = Eigen::Vector2d;
using Mat2 = Eigen::Matrix2d;

}  // namespace racsim
