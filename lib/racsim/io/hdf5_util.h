#pragma once
// Small HDF5 (C API) helpers shared by the run writer and the sweep summary:
// attributes of the types racsim writes, and a checked id.

#include <hdf5.h>

#include <cstdint>
#include <string>
#include <vector>

namespace racsim::io {

/// The CF conventions every racsim file follows (its root attribute `Conventions`): units that
/// UDUNITS-2 reads, `long_name` beside `description`, `axis` and `standard_name` on `time`.
inline constexpr const char* kCfConventions = "CF-1.10";

/// Before the first HDF5 call of a process: no automatic error printing (errors become
/// exceptions) and no library shutdown at exit (HDF5 1.10 crashes at exit on a file whose
/// close failed, e.g. on a full disk; every file racsim writes is closed explicitly).
void h5_init();
/// The system's reason for the HDF5 call that just failed ("No space left on device"),
/// read from HDF5's error stack; empty when the failure was not the system's.
std::string h5_system_error();
/// Throws for a failed HDF5 call: OutputError "HDF5: <what> failed: <reason>" when the
/// system refused (disk full, permission), else std::runtime_error "HDF5: <what> failed".
[[noreturn]] void h5_fail(const std::string& what);
/// The same with the reason read before (the next HDF5 call clears the error stack).
[[noreturn]] void h5_fail(const std::string& what, const std::string& reason);
/// Creates `path` (a temporary file of io::AtomicFile, which holds its own lock on it) with
/// HDF5's file locking off: HDF5's flock would collide with the AtomicFile's. `access`: file
/// access properties to start from (e.g. the writer's metadata cache), copied.
hid_t h5_create_private(const std::string& path, hid_t access = H5P_DEFAULT);
/// File access properties with HDF5's metadata cache fixed at `bytes` (its default grows up to
/// 32 MiB with what a long write leaves in it); the caller closes them (H5Pclose).
hid_t h5_fixed_cache_access(std::size_t bytes);
/// id, or h5_fail(what) when it is negative.
hid_t h5_check(hid_t id, const std::string& what);
/// A variable-length UTF-8 string type (close it with H5Tclose).
hid_t h5_vlen_string();
/// Transfer properties for writing n variable-length strings (close with H5Pclose): a type
/// conversion buffer of their size (at least 1 KiB, at most HDF5's default 1 MiB), not the 1 MiB
/// HDF5 allocates zeroed for every such write (256 fresh pages, some 4 ms of page faults on the
/// project's virtual machine for a handful of column names).
hid_t h5_string_xfer(std::size_t n);

void h5_attr(hid_t obj, const char* name, const std::string& value);
void h5_attr(hid_t obj, const char* name, std::uint64_t value);
/// n doubles (scalar for n = 1).
void h5_attr(hid_t obj, const char* name, const double* values, hsize_t n);

/// The netCDF dimensions (dimension scales) a dataset's rows and, when it is 2-D, its columns
/// are on; -1: none.
struct H5Dims {
  hid_t rows = -1, cols = -1;
};
/// What a dataset says of itself: `units` (a parsable unit string, or none), `description`
/// (prose), and for doubles NaN where undefined (_FillValue).
struct H5Meta {
  const char* units = nullptr;
  std::string description;
  bool nan_fill = false;
};
/// A dataset of n x cols values under g (n values, 1-D, for cols = 0), with its meta, on the
/// dimensions `dims`; returned open.
hid_t h5_put_open(hid_t g, const std::string& name, hid_t file_type, hid_t mem_type, const void* data, hsize_t n,
                  hsize_t cols, const H5Meta& meta, const H5Dims& dims = {}, hid_t xfer = H5P_DEFAULT);
/// The same, closed.
void h5_put(hid_t g, const std::string& name, hid_t file_type, hid_t mem_type, const void* data, hsize_t n, hsize_t cols,
            const H5Meta& meta, const H5Dims& dims = {}, hid_t xfer = H5P_DEFAULT);
/// Doubles of any rank, row-major (shape {}: a scalar), with their meta; axis k on the dimension
/// scale scales[k] (-1 or absent: none).
void h5_put_array(hid_t g, const std::string& name, const std::vector<hsize_t>& shape, const double* data,
                  const H5Meta& meta, const std::vector<hid_t>& scales = {});
/// v.size() / cols rows of doubles (cols = 0: v.size() values, 1-D).
void h5_put_doubles(hid_t g, const std::string& name, const std::vector<double>& v, hsize_t cols, const H5Meta& meta,
                    const H5Dims& dims = {});
/// Variable-length UTF-8 strings, 1-D (the conversion buffer sized to them: h5_string_xfer).
void h5_put_strings(hid_t g, const std::string& name, const std::vector<std::string>& v, const H5Meta& meta,
                    const H5Dims& dims = {});
/// A 1-D array of variable-length UTF-8 strings (netCDF-4's string attribute); an empty list is
/// stored as one empty string (HDF5 has no empty array attribute that every reader takes).
void h5_attr(hid_t obj, const char* name, const std::vector<std::string>& values);

// Reading: io::H5Reader (hdf5_reader.h), which checks every object before it reads it.

// ---- netCDF-4 dimensions (docs/output.md, "Dimensions") -----------------------------------
// racsim's files follow the conventions netCDF-C and h5netcdf read: a dimension is a 1-D
// HDF5 dimension scale named after its dataset (the coordinate variable), visible in its
// group and every group below it; a dataset's axes list their scales (DIMENSION_LIST).

/// Makes the 1-D dataset `ds` the dimension scale of the dimension `name` (its own name).
void h5_make_dimension(hid_t ds, const char* name);
/// Attaches the dimension scale `scale` to axis `axis` of `ds` (H5DSattach_scale).
void h5_attach_dimension(hid_t ds, hid_t scale, unsigned axis);

/// Many attachments written at once by write(): each dataset's DIMENSION_LIST and each scale's
/// REFERENCE_LIST, in the layout H5DSattach_scale gives them (the HDF5 dimension scale
/// specification; H5DSis_attached, h5py and h5netcdf read them back in the tests), without its
/// read-modify-write of both attributes at every attachment: the run file's ~70 attachments
/// cost 6 million instructions through H5DSattach_scale, ~1 through this (docs/performance.md).
/// The ids stay the caller's and must stay open until write().
class DimensionLinks {
 public:
  void attach(hid_t ds, int rank, hid_t scale, unsigned axis);
  void write();

 private:
  struct Axes {
    hid_t ds;
    std::vector<hid_t> scales;  // per axis, -1 for none
  };
  struct Users {
    hid_t scale;
    std::vector<std::pair<hid_t, unsigned>> datasets;  // (dataset, axis)
  };
  std::vector<Axes> datasets_;
  std::vector<Users> scales_;
};
/// A coordinate variable `name` (a path below `loc`; the dimension is named by its last
/// component): a dimension of the given strings (column names) or of the numbers 1..n
/// (`count`, e.g. joints); returns the open dataset (close it with H5Dclose).
hid_t h5_string_dimension(hid_t loc, const std::string& name, const std::vector<std::string>& values,
                          const std::string& long_name);
hid_t h5_number_dimension(hid_t loc, const std::string& name, std::size_t count, const std::string& long_name);
/// A double dataset's fill value, NaN: its `_FillValue` attribute (netCDF, CF) and HDF5's own.
void h5_nan_fill(hid_t dcpl);
void h5_nan_fill_attr(hid_t ds);

}  // namespace racsim::io
