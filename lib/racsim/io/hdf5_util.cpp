#include "racsim/io/hdf5_util.h"

#include <stdexcept>

namespace racsim::io {

hid_t h5_check(hid_t id, const std::string& what) {
  if (id < 0) throw std::runtime_error("HDF5: " + what + " failed");
  return id;
}

hid_t h5_vlen_string() {
  const hid_t t = h5_check(H5Tcopy(H5T_C_S1), "string type");
  H5Tset_size(t, H5T_VARIABLE);
  H5Tset_cset(t, H5T_CSET_UTF8);
  return t;
}

void h5_attr(hid_t obj, const char* name, const std::string& value) {
  const hid_t t = h5_vlen_string(), sp = H5Screate(H5S_SCALAR);
  const hid_t a = h5_check(H5Acreate2(obj, name, t, sp, H5P_DEFAULT, H5P_DEFAULT), name);
  const char* p = value.c_str();
  const herr_t ok = H5Awrite(a, t, &p);
  H5Aclose(a), H5Sclose(sp), H5Tclose(t);
  h5_check(ok, name);
}

void h5_attr(hid_t obj, const char* name, std::uint64_t value) {
  const hid_t sp = H5Screate(H5S_SCALAR);
  const hid_t a = h5_check(H5Acreate2(obj, name, H5T_STD_U64LE, sp, H5P_DEFAULT, H5P_DEFAULT), name);
  const herr_t ok = H5Awrite(a, H5T_NATIVE_UINT64, &value);
  H5Aclose(a), H5Sclose(sp);
  h5_check(ok, name);
}

void h5_attr(hid_t obj, const char* name, const double* values, hsize_t n) {
  const hid_t sp = n == 1 ? H5Screate(H5S_SCALAR) : H5Screate_simple(1, &n, nullptr);
  const hid_t a = h5_check(H5Acreate2(obj, name, H5T_IEEE_F64LE, sp, H5P_DEFAULT, H5P_DEFAULT), name);
  const herr_t ok = H5Awrite(a, H5T_NATIVE_DOUBLE, values);
  H5Aclose(a), H5Sclose(sp);
  h5_check(ok, name);
}

std::string h5_attr_string(hid_t obj, const char* name) {
  const hid_t a = h5_check(H5Aopen(obj, name, H5P_DEFAULT), std::string("attribute ") + name);
  const hid_t t = h5_vlen_string();
  char* p = nullptr;
  H5Aread(a, t, &p);
  std::string s = p ? p : "";
  H5free_memory(p);
  H5Tclose(t), H5Aclose(a);
  return s;
}

std::uint64_t h5_attr_u64(hid_t obj, const char* name) {
  const hid_t a = h5_check(H5Aopen(obj, name, H5P_DEFAULT), std::string("attribute ") + name);
  std::uint64_t v = 0;
  H5Aread(a, H5T_NATIVE_UINT64, &v);
  H5Aclose(a);
  return v;
}

}  // namespace racsim::io
