#include "racsim/io/hdf5_util.h"

#include <stdexcept>

#include "racsim/core/error.h"

namespace racsim::io {

void h5_init() {
  static const bool done = [] {
    H5dont_atexit();
    H5Eset_auto2(H5E_DEFAULT, nullptr, nullptr);
    return true;
  }();
  (void)done;
}

std::string h5_system_error() {
  std::string reason;
  auto visit = [](unsigned, const H5E_error2_t* e, void* out) -> herr_t {
    // The sec2 driver's entry: "..., errno = 28, error message = 'No space left on device', ...".
    const std::string d = e->desc ? e->desc : "";
    const std::string key = "error message = '";
    const auto at = d.find(key);
    if (at != std::string::npos && static_cast<std::string*>(out)->empty()) {
      const auto end = d.find('\'', at + key.size());
      *static_cast<std::string*>(out) = d.substr(at + key.size(), end == std::string::npos ? end : end - at - key.size());
    }
    return 0;
  };
  H5Ewalk2(H5E_DEFAULT, H5E_WALK_UPWARD, visit, &reason);
  return reason;
}

void h5_fail(const std::string& what) { h5_fail(what, h5_system_error()); }

void h5_fail(const std::string& what, const std::string& reason) {
  if (!reason.empty()) throw OutputError("HDF5: " + what + " failed: " + reason);
  throw std::runtime_error("HDF5: " + what + " failed");
}

hid_t h5_create_private(const std::string& path, hid_t access) {
  const hid_t fapl = access == H5P_DEFAULT ? H5Pcreate(H5P_FILE_ACCESS) : H5Pcopy(access);
  H5Pset_file_locking(fapl, 0, 1);
  const hid_t f = H5Fcreate(path.c_str(), H5F_ACC_TRUNC, H5P_DEFAULT, fapl);
  const std::string why = f < 0 ? h5_system_error() : std::string();
  H5Pclose(fapl);
  if (f < 0) h5_fail("create " + path, why);
  return f;
}

hid_t h5_check(hid_t id, const std::string& what) {
  if (id < 0) h5_fail(what);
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
  const std::string reason = ok < 0 ? h5_system_error() : std::string();
  H5Aclose(a), H5Sclose(sp), H5Tclose(t);
  if (ok < 0) h5_fail(name, reason);
}

void h5_attr(hid_t obj, const char* name, std::uint64_t value) {
  const hid_t sp = H5Screate(H5S_SCALAR);
  const hid_t a = h5_check(H5Acreate2(obj, name, H5T_STD_U64LE, sp, H5P_DEFAULT, H5P_DEFAULT), name);
  const herr_t ok = H5Awrite(a, H5T_NATIVE_UINT64, &value);
  const std::string reason = ok < 0 ? h5_system_error() : std::string();
  H5Aclose(a), H5Sclose(sp);
  if (ok < 0) h5_fail(name, reason);
}

void h5_attr(hid_t obj, const char* name, const double* values, hsize_t n) {
  const hid_t sp = n == 1 ? H5Screate(H5S_SCALAR) : H5Screate_simple(1, &n, nullptr);
  const hid_t a = h5_check(H5Acreate2(obj, name, H5T_IEEE_F64LE, sp, H5P_DEFAULT, H5P_DEFAULT), name);
  const herr_t ok = H5Awrite(a, H5T_NATIVE_DOUBLE, values);
  const std::string reason = ok < 0 ? h5_system_error() : std::string();
  H5Aclose(a), H5Sclose(sp);
  if (ok < 0) h5_fail(name, reason);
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

void h5_put(hid_t g, const std::string& name, hid_t file_type, hid_t mem_type, const void* data, hsize_t n, hsize_t cols,
            const char* units, const char* description) {
  const hsize_t dims[2] = {n, cols};
  const hid_t sp = H5Screate_simple(cols == 1 ? 1 : 2, dims, nullptr);
  const hid_t d = h5_check(H5Dcreate2(g, name.c_str(), file_type, sp, H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT), name);
  if (n > 0 && H5Dwrite(d, mem_type, H5S_ALL, H5S_ALL, H5P_DEFAULT, data) < 0) h5_fail("write " + name);
  if (units) h5_attr(d, "units", std::string(units));
  if (description) h5_attr(d, "description", std::string(description));
  H5Dclose(d), H5Sclose(sp);
}

void h5_put_doubles(hid_t g, const std::string& name, const std::vector<double>& v, hsize_t cols, const char* units,
                    const char* description) {
  h5_put(g, name, H5T_IEEE_F64LE, H5T_NATIVE_DOUBLE, v.data(), v.size() / cols, cols, units, description);
}

void h5_put_strings(hid_t g, const std::string& name, const std::vector<std::string>& v) {
  std::vector<const char*> p;
  for (const auto& s : v) p.push_back(s.c_str());
  const hid_t t = h5_vlen_string();
  h5_put(g, name, t, t, p.data(), v.size(), 1);
  H5Tclose(t);
}

}  // namespace racsim::io
