#pragma once
// Small HDF5 (C API) helpers shared by the run writer and the sweep summary:
// attributes of the types racsim writes, and a checked id.

#include <hdf5.h>

#include <cstdint>
#include <string>

namespace racsim::io {

/// id, or throws std::runtime_error("HDF5: <what> failed") when it is negative.
hid_t h5_check(hid_t id, const std::string& what);
/// A variable-length UTF-8 string type (close it with H5Tclose).
hid_t h5_vlen_string();

void h5_attr(hid_t obj, const char* name, const std::string& value);
void h5_attr(hid_t obj, const char* name, std::uint64_t value);
/// n doubles (scalar for n = 1).
void h5_attr(hid_t obj, const char* name, const double* values, hsize_t n);

std::string h5_attr_string(hid_t obj, const char* name);
std::uint64_t h5_attr_u64(hid_t obj, const char* name);

}  // namespace racsim::io
