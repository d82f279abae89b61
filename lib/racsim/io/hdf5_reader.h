#pragma once
// The one checked reader of HDF5 files racsim did not necessarily write (a sweep's shards for
// `merge`, a summary for `--resume`): every attribute and dataset is checked for its class,
// rank, shape and range before it is read, so that no call site can read an array into a
// scalar or more values than its buffer holds. Every refusal is an InputError that names the
// file and the object ("m.h5: /runs/seed: expected 4 unsigned integers (rank 1), found a
// string dataset of rank 1 and 4 values").
//
// Objects are named by their absolute path ("/", "/runs", "/runs/values"); a dataset or an
// attribute by its name in that object, which must be one plain link name (no '/', not "."
// or ".."), so that a name read from the file cannot reach elsewhere in it.

#include <hdf5.h>

#include <cstdint>
#include <string>
#include <vector>

namespace racsim::io {

class H5Reader {
 public:
  /// Opens `path` read-only (InputError: it cannot be read, or it is not HDF5).
  explicit H5Reader(const std::string& path);
  ~H5Reader();
  H5Reader(const H5Reader&) = delete;
  H5Reader& operator=(const H5Reader&) = delete;

  const std::string& path() const { return path_; }

  /// True when the group `obj` has the attribute `name`.
  bool has_attr(const std::string& obj, const std::string& name) const;
  /// True when the group `obj` has a link `name` (a dataset or group).
  bool has(const std::string& obj, const std::string& name) const;

  /// A scalar string attribute of at most max_bytes bytes.
  std::string attr_string(const std::string& obj, const std::string& name, std::size_t max_bytes = 1 << 24) const;
  /// A 1-D string-array attribute of at most max_count strings, or a scalar string split at
  /// '\n' (racsim 0.1.0's files); an array of one empty string is the empty list.
  std::vector<std::string> attr_strings(const std::string& obj, const std::string& name, std::size_t max_count) const;
  /// A scalar integer attribute in [lo, hi] (a negative value of a signed type is refused).
  std::uint64_t attr_u64(const std::string& obj, const std::string& name, std::uint64_t lo, std::uint64_t hi) const;

  /// The class of a dataset's values (H5T_FLOAT, H5T_INTEGER, H5T_STRING, ...).
  H5T_class_t dataset_class(const std::string& obj, const std::string& name) const;
  /// A float or integer dataset of n values (cols = 0: rank 1) or n x cols values (rank 2).
  std::vector<double> doubles(const std::string& obj, const std::string& name, std::size_t n, std::size_t cols = 0) const;
  /// An unsigned (or non-negative signed) integer dataset of n values, rank 1.
  std::vector<std::uint64_t> u64s(const std::string& obj, const std::string& name, std::size_t n) const;
  /// A string dataset of n values, rank 1.
  std::vector<std::string> strings(const std::string& obj, const std::string& name, std::size_t n) const;
  /// The same three, of the rows [first, first + count) of a dataset of n rows (checked whole as
  /// above, read as a hyperslab): a summary of 10^6 rows read a block at a time.
  std::vector<double> doubles(const std::string& obj, const std::string& name, std::size_t n, std::size_t cols,
                              std::size_t first, std::size_t count) const;
  std::vector<std::uint64_t> u64s(const std::string& obj, const std::string& name, std::size_t n, std::size_t first,
                                  std::size_t count) const;
  std::vector<std::string> strings(const std::string& obj, const std::string& name, std::size_t n, std::size_t first,
                                   std::size_t count) const;

  /// An InputError "<file>: <object>: <what>".
  [[noreturn]] void refuse(const std::string& object, const std::string& what) const;

 private:
  std::string object(const std::string& obj, const std::string& name) const;
  std::string path_;
  hid_t file_ = -1;
};

}  // namespace racsim::io
