#pragma once
// Diag: a per-joint (or per-parameter) value given in YAML as a scalar (c I),
// a vector (its diagonal) or a diagonal matrix. Gains, noise amplitudes and
// saturation limits use it.

#include <cmath>
#include <vector>

#include <Eigen/Dense>

namespace racsim {

struct Diag {
  std::vector<double> values;  ///< 1 value (scalar) or n values (the diagonal); empty = not given

  Diag() = default;
  Diag(double scalar) : values{scalar} {}  // NOLINT(google-explicit-constructor): a scalar gain reads naturally
  Diag(std::vector<double> v) : values(std::move(v)) {}  // NOLINT

  bool empty() const { return values.empty(); }
  /// True when this can be expanded to n entries.
  bool fits(int n) const { return values.size() == 1 || values.size() == static_cast<std::size_t>(n); }
  /// The n-vector diagonal (a scalar is repeated).
  template <class Vec = Eigen::VectorXd>
  Vec expand(int n) const {
    if constexpr (Vec::MaxSizeAtCompileTime != Eigen::Dynamic)  // bounds the copy (and tells the compiler so)
      n = n < 0 ? 0 : n > Vec::MaxSizeAtCompileTime ? Vec::MaxSizeAtCompileTime : n;
    Vec v(n);
    for (int i = 0; i < n; ++i) v(i) = values.size() == 1 ? values[0] : values.at(i);
    return v;
  }
};

}  // namespace racsim
