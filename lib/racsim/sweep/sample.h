#pragma once
// Sampling beyond grids (issue 21): N points of a d-dimensional box of scenario values, for maps
// in more dimensions than a grid affords, and a first-order sensitivity ranking of the sampled
// keys on a metric.
//
//   lhs     Latin hypercube: each key's range cut into N equal cells, one point in each, the
//           cells paired by seeded random permutations, the point uniform in its cell;
//   sobol   Sobol' points (Joe & Kuo's direction numbers, up to 12 keys), unscrambled: the first
//           2^k points stratify every key's range into 2^k cells and the first two keys' square
//           into every elementary box of area 2^-k (a (0, k, 2)-net);
//   random  independent uniform coordinates.
//
// A point's coordinate u in [0, 1) becomes lo + u (hi − lo) on a lin(lo, hi) range and
// lo (hi / lo)^u on a log(lo, hi) one. The random numbers are splitmix64's, the same bits with
// any compiler. The points go to the sweep as one zipped group: run i is point i.

#include <cstdint>
#include <string>
#include <vector>

#include "racsim/sweep/grid.h"

namespace racsim::sweep {

enum class SampleMethod { lhs, sobol, random };

/// "lhs", "sobol" or "random" (throws InputError otherwise, with a "did you mean").
SampleMethod parse_sample_method(const std::string& s);
const char* sample_method_name(SampleMethod m);

/// One sampled key: "PATH=lin(a,b)" or "PATH=log(a,b)" (0 < a for log), a < b.
struct SampleRange {
  std::string path;
  double lo = 0, hi = 1;
  bool log = false;
  double value(double u) const;  ///< the key's value at coordinate u in [0, 1)
};
/// Parses "PATH=lin(a,b)" or "PATH=log(a,b)" (throws InputError naming the argument).
SampleRange parse_range(const std::string& arg);

/// Most keys sobol takes (its table of direction numbers).
constexpr std::size_t kSobolMaxKeys = 12;

/// n points of [0, 1)^d; out[i][j] is point i's coordinate j. seed is lhs's and random's.
std::vector<std::vector<double>> unit_sample(SampleMethod m, std::size_t n, std::size_t d, std::uint64_t seed);

/// The zipped axes of a sample: key j's n values (shortest exact text), point i in row i; `unit`
/// gets the points' coordinates when given.
std::vector<Axis> sample_axes(const std::vector<SampleRange>& keys, SampleMethod m, std::size_t n, std::uint64_t seed,
                              std::vector<std::vector<double>>* unit = nullptr);

/// First-order sensitivity of y on each coordinate: the correlation ratio
/// η²_j = Σ_b n_b (ȳ_b − ȳ)² / Σ_i (y_i − ȳ)², the coordinate cut into `bins` equal cells (the
/// share of y's variance that coordinate j alone explains; for y additive in independent uniform
/// inputs, Sobol's first-order index up to the binning's bias). Points whose y is not finite are
/// left out; NaN when fewer than 2 bins are filled or y does not vary.
std::vector<double> correlation_ratios(const std::vector<std::vector<double>>& unit, const std::vector<double>& y,
                                       int bins);

}  // namespace racsim::sweep
