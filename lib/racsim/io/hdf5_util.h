#pragma once
// Small HDF5 (C API) helpers shared by the run writer and the sweep summary:
// attributes of the types racsim writes, and a checked id.

#include <hdf5.h>

#include <cstdint>
#include <string>
#include <vector>

namespace racsim::io {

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
/// id, or h5_fail(what) when it is negative.
hid_t h5_check(hid_t id, const std::string& what);
/// A variable-length UTF-8 string type (close it with H5Tclose).
hid_t h5_vlen_string();

void h5_attr(hid_t obj, const char* name, const std::string& value);
void h5_attr(hid_t obj, const char* name, std::uint64_t value);
/// n doubles (scalar for n = 1).
void h5_attr(hid_t obj, const char* name, const double* values, hsize_t n);

/// A dataset of n x cols values (1-D when cols = 1) under g, with a "units" attribute when given.
void h5_put(hid_t g, const std::string& name, hid_t file_type, hid_t mem_type, const void* data, hsize_t n, hsize_t cols,
            const char* units = nullptr, const char* description = nullptr);
/// v.size() / cols rows of doubles.
void h5_put_doubles(hid_t g, const std::string& name, const std::vector<double>& v, hsize_t cols, const char* units,
                    const char* description = nullptr);
/// Variable-length UTF-8 strings.
void h5_put_strings(hid_t g, const std::string& name, const std::vector<std::string>& v);

std::string h5_attr_string(hid_t obj, const char* name);
std::uint64_t h5_attr_u64(hid_t obj, const char* name);

}  // namespace racsim::io
