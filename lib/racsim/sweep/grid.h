#pragma once
// Sweep grids: which scenario values each run of a sweep gets.
//
//   --grid PATH=v1,v2,...      values (YAML scalars: numbers, names)
//   --grid PATH=lin(a,b,n)     n values from a to b, evenly spaced
//   --grid PATH=log(a,b,n)     n values from a to b, evenly spaced in log
//   --zip  PATH=...            paired with the other --zip axes (same length)
//
// The runs are the cartesian product of the --grid axes and the zipped group
// (one axis), in the order given, the last axis varying fastest. Run i of N is
// always the same point, so shards and resumes agree on indices.

#include <cstdint>
#include <string>
#include <vector>

#include "racsim/sweep/run_list.h"

namespace racsim::sweep {

/// One swept key and its values, as YAML text (numbers in shortest exact form).
struct Axis {
  std::string path;
  std::vector<std::string> values;
  bool zipped = false;
};

/// The most runs a sweep takes unless --max-runs raises it (each run's row costs memory and
/// the grid is validated whole before the first run).
constexpr std::size_t kDefaultMaxRuns = 1000000;

/// Parses "PATH=SPEC" (throws InputError naming the argument); at most max_values values.
Axis parse_axis(const std::string& arg, bool zipped, std::size_t max_values = kDefaultMaxRuns);

/// The values "v1,v2", "lin(a,b,n)" or "log(a,b,n)" expand to (at most max_values).
std::vector<std::string> expand_values(const std::string& spec, const std::string& context,
                                       std::size_t max_values = kDefaultMaxRuns);

class Grid {
 public:
  /// Throws InputError when the grid has more than max_runs runs.
  explicit Grid(std::vector<Axis> axes, std::size_t max_runs = kDefaultMaxRuns);
  std::size_t size() const { return size_; }
  const std::vector<Axis>& axes() const { return axes_; }
  /// The PATH=VALUE assignments of run i, one per axis.
  std::vector<std::string> assignments(std::size_t i) const;
  /// The value of each axis at run i.
  std::vector<std::string> values(std::size_t i) const;
  /// A canonical text of the grid (for the sweep's identity).
  std::string canonical() const;

 private:
  std::vector<Axis> axes_;
  std::vector<std::size_t> dims_;  // per independent dimension (grids, then the zip group)
  std::vector<int> dim_of_axis_;
  std::size_t size_ = 1;
};

/// The grid of --grid and --zip arguments ("PATH=SPEC" each): the number of runs (the product
/// of the axes' counts) is checked against max_runs before any axis is expanded.
Grid parse_grid(const std::vector<std::string>& grids, const std::vector<std::string>& zips,
                std::size_t max_runs = kDefaultMaxRuns);

/// Run indices of shard i of n (1-based i): index mod n == i − 1 (a progression, not a list).
RunList shard_indices(std::size_t total, int i, int n);
/// Parses "i/N".
std::pair<int, int> parse_shard(const std::string& s);

/// The seed of run i: splitmix64(base + i), so runs differ and shards agree.
std::uint64_t derived_seed(std::uint64_t base, std::size_t i);

}  // namespace racsim::sweep
