#pragma once
// Linear algebra types used throughout racsim. The number of joints n comes
// from the scenario; per-joint vectors and matrices are Eigen objects of
// dynamic size with a fixed maximum, so nothing in the step loop touches the
// heap for any n up to kMaxJoints. The closed-form two-link arm keeps its own
// fixed-size types (Vec2, Mat2) inside its plant.

#include <Eigen/Dense>

namespace racsim {

/// Largest number of joints of a plant (a 7-joint arm on a linear axis fits).
inline constexpr int kMaxJoints = 8;

/// Per-joint vector (n entries, n <= kMaxJoints).
using JVec = Eigen::Matrix<double, Eigen::Dynamic, 1, 0, kMaxJoints, 1>;
/// Joint-space matrix (n x n).
using JMat = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, 0, kMaxJoints, kMaxJoints>;

/// The two-link arm's own fixed-size types.
using Vec2 = Eigen::Vector2d;
using Mat2 = Eigen::Matrix2d;

}  // namespace racsim
