#include "racsim/io/hdf5_util.h"

#include <hdf5_hl.h>

#include <algorithm>
#include <cmath>
#include <sstream>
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

hid_t h5_fixed_cache_access(std::size_t bytes) {
  const hid_t fapl = H5Pcreate(H5P_FILE_ACCESS);
  H5AC_cache_config_t mdc{};
  mdc.version = H5AC__CURR_CACHE_CONFIG_VERSION;
  H5Pget_mdc_config(fapl, &mdc);
  mdc.set_initial_size = 1;
  mdc.initial_size = mdc.min_size = mdc.max_size = bytes;
  mdc.incr_mode = H5C_incr__off;
  mdc.flash_incr_mode = H5C_flash_incr__off;
  mdc.decr_mode = H5C_decr__off;
  H5Pset_mdc_config(fapl, &mdc);
  return fapl;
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

hid_t h5_string_xfer(std::size_t n) {
  const hid_t dxpl = h5_check(H5Pcreate(H5P_DATASET_XFER), "transfer properties");
  H5Pset_buffer(dxpl, std::clamp<std::size_t>(n * sizeof(char*), 1 << 10, 1 << 20), nullptr, nullptr);
  return dxpl;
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

void h5_attr(hid_t obj, const char* name, const std::vector<std::string>& values) {
  std::vector<const char*> p;
  for (const auto& v : values) p.push_back(v.c_str());
  if (p.empty()) p.push_back("");
  const hsize_t n = p.size();
  const hid_t t = h5_vlen_string(), sp = H5Screate_simple(1, &n, nullptr);
  const hid_t a = h5_check(H5Acreate2(obj, name, t, sp, H5P_DEFAULT, H5P_DEFAULT), name);
  const herr_t ok = H5Awrite(a, t, p.data());
  const std::string reason = ok < 0 ? h5_system_error() : std::string();
  H5Aclose(a), H5Sclose(sp), H5Tclose(t);
  if (ok < 0) h5_fail(name, reason);
}

void h5_make_dimension(hid_t ds, const char* name) {
  if (H5DSset_scale(ds, name) < 0) h5_fail(std::string("dimension ") + name);
}

void h5_attach_dimension(hid_t ds, hid_t scale, unsigned axis) {
  if (H5DSattach_scale(ds, scale, axis) < 0) h5_fail("attach a dimension");
}

void DimensionLinks::attach(hid_t ds, int rank, hid_t scale, unsigned axis) {
  auto d = std::find_if(datasets_.begin(), datasets_.end(), [&](const Axes& a) { return a.ds == ds; });
  if (d == datasets_.end()) d = datasets_.insert(d, Axes{ds, std::vector<hid_t>(static_cast<std::size_t>(rank), -1)});
  d->scales.at(axis) = scale;
  auto s = std::find_if(scales_.begin(), scales_.end(), [&](const Users& u) { return u.scale == scale; });
  if (s == scales_.end()) s = scales_.insert(s, Users{scale, {}});
  s->datasets.emplace_back(ds, axis);
}

namespace {
hobj_ref_t reference(hid_t obj) {
  hobj_ref_t r{};
  if (H5Rcreate(&r, obj, ".", H5R_OBJECT, -1) < 0) h5_fail("reference to a dimension");
  return r;
}
void write_attribute(hid_t obj, const char* name, hid_t type, hsize_t n, const void* data) {
  const hid_t sp = H5Screate_simple(1, &n, nullptr);
  const hid_t a = H5Acreate2(obj, name, type, sp, H5P_DEFAULT, H5P_DEFAULT);
  const herr_t ok = a < 0 ? -1 : H5Awrite(a, type, data);
  const std::string reason = ok < 0 ? h5_system_error() : std::string();
  if (a >= 0) H5Aclose(a);
  H5Sclose(sp);
  if (ok < 0) h5_fail(name, reason);
}
}  // namespace

void DimensionLinks::write() {
  // DIMENSION_LIST: per axis a variable-length list of references to its scales (here one or none).
  const hid_t list = h5_check(H5Tvlen_create(H5T_STD_REF_OBJ), "DIMENSION_LIST type");
  try {
    for (const Axes& d : datasets_) {
      std::vector<hobj_ref_t> refs(d.scales.size());
      std::vector<hvl_t> axes(d.scales.size(), hvl_t{0, nullptr});
      for (std::size_t k = 0; k < d.scales.size(); ++k)
        if (d.scales[k] >= 0) refs[k] = reference(d.scales[k]), axes[k] = hvl_t{1, &refs[k]};
      write_attribute(d.ds, "DIMENSION_LIST", list, axes.size(), axes.data());
    }
  } catch (...) {
    H5Tclose(list);
    throw;
  }
  H5Tclose(list);
  // REFERENCE_LIST: the (dataset, axis) pairs a scale serves, the compound H5DS defines.
  struct Entry {
    hobj_ref_t ref;
    int dim_idx;
  };
  const hid_t entry = h5_check(H5Tcreate(H5T_COMPOUND, sizeof(Entry)), "REFERENCE_LIST type");
  H5Tinsert(entry, "dataset", HOFFSET(Entry, ref), H5T_STD_REF_OBJ);
  H5Tinsert(entry, "dimension", HOFFSET(Entry, dim_idx), H5T_NATIVE_INT);
  try {
    for (const Users& s : scales_) {
      std::vector<Entry> e;
      for (const auto& [ds, axis] : s.datasets) e.push_back({reference(ds), static_cast<int>(axis)});
      write_attribute(s.scale, "REFERENCE_LIST", entry, e.size(), e.data());
    }
  } catch (...) {
    H5Tclose(entry);
    throw;
  }
  H5Tclose(entry);
  datasets_.clear();
  scales_.clear();
}

namespace {
hid_t dimension_dataset(hid_t loc, const std::string& name, hid_t file_type, hid_t mem_type, const void* data,
                        hsize_t n, const std::string& long_name, hid_t xfer = H5P_DEFAULT) {
  const hid_t sp = H5Screate_simple(1, &n, nullptr);
  const hid_t d = H5Dcreate2(loc, name.c_str(), file_type, sp, H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT);
  H5Sclose(sp);
  h5_check(d, "dataset " + name);
  if (n > 0 && H5Dwrite(d, mem_type, H5S_ALL, H5S_ALL, xfer, data) < 0) {
    H5Dclose(d);
    h5_fail("write " + name);
  }
  const auto slash = name.rfind('/');  // the dimension's name is the dataset's own
  h5_make_dimension(d, slash == std::string::npos ? name.c_str() : name.c_str() + slash + 1);
  h5_attr(d, "long_name", long_name);
  return d;
}
}  // namespace

hid_t h5_string_dimension(hid_t loc, const std::string& name, const std::vector<std::string>& values,
                          const std::string& long_name) {
  std::vector<const char*> p;
  for (const auto& v : values) p.push_back(v.c_str());
  const hid_t t = h5_vlen_string(), xfer = h5_string_xfer(p.size());
  const hid_t d = dimension_dataset(loc, name, t, t, p.data(), p.size(), long_name, xfer);
  H5Tclose(t), H5Pclose(xfer);
  return d;
}

hid_t h5_number_dimension(hid_t loc, const std::string& name, std::size_t count, const std::string& long_name) {
  std::vector<std::int32_t> v(count);
  for (std::size_t i = 0; i < count; ++i) v[i] = static_cast<std::int32_t>(i + 1);
  const hid_t d = dimension_dataset(loc, name, H5T_STD_I32LE, H5T_NATIVE_INT32, v.data(), count, long_name);
  h5_attr(d, "units", std::string("1"));
  return d;
}

void h5_nan_fill(hid_t dcpl) {
  const double nan = std::nan("");
  H5Pset_fill_value(dcpl, H5T_NATIVE_DOUBLE, &nan);
}

void h5_nan_fill_attr(hid_t ds) {
  const double nan = std::nan("");
  h5_attr(ds, "_FillValue", &nan, 1);
}

namespace {

/// The dataset `name` of any rank (shape {} for a scalar) with its meta, axis k on scales[k]
/// (-1 or absent: none); returned open.
hid_t put_shaped(hid_t g, const std::string& name, hid_t file_type, hid_t mem_type, const void* data,
                 const std::vector<hsize_t>& shape, const H5Meta& meta, const std::vector<hid_t>& scales, hid_t xfer) {
  const hid_t sp = shape.empty() ? H5Screate(H5S_SCALAR)
                                 : H5Screate_simple(static_cast<int>(shape.size()), shape.data(), nullptr);
  const hid_t dcpl = H5Pcreate(H5P_DATASET_CREATE);
  if (meta.nan_fill) h5_nan_fill(dcpl);
  const hid_t d = h5_check(H5Dcreate2(g, name.c_str(), file_type, sp, H5P_DEFAULT, dcpl, H5P_DEFAULT), name);
  H5Pclose(dcpl), H5Sclose(sp);
  hsize_t count = 1;
  for (const hsize_t n : shape) count *= n;
  if (count > 0 && H5Dwrite(d, mem_type, H5S_ALL, H5S_ALL, xfer, data) < 0) h5_fail("write " + name);
  if (meta.units) h5_attr(d, "units", std::string(meta.units));
  if (!meta.description.empty()) {
    h5_attr(d, "description", meta.description);
    h5_attr(d, "long_name", meta.description);  // CF's name of the variable for people
  }
  if (meta.nan_fill) h5_nan_fill_attr(d);
  for (std::size_t axis = 0; axis < shape.size() && axis < scales.size(); ++axis)
    if (scales[axis] >= 0) h5_attach_dimension(d, scales[axis], static_cast<unsigned>(axis));
  return d;
}

}  // namespace

hid_t h5_put_open(hid_t g, const std::string& name, hid_t file_type, hid_t mem_type, const void* data, hsize_t n,
                  hsize_t cols, const H5Meta& meta, const H5Dims& dims, hid_t xfer) {
  const std::vector<hsize_t> shape = cols == 0 ? std::vector<hsize_t>{n} : std::vector<hsize_t>{n, cols};
  return put_shaped(g, name, file_type, mem_type, data, shape, meta, {dims.rows, dims.cols}, xfer);
}

void h5_put_array(hid_t g, const std::string& name, const std::vector<hsize_t>& shape, const double* data,
                  const H5Meta& meta, const std::vector<hid_t>& scales) {
  H5Dclose(put_shaped(g, name, H5T_IEEE_F64LE, H5T_NATIVE_DOUBLE, data, shape, meta, scales, H5P_DEFAULT));
}

void h5_put(hid_t g, const std::string& name, hid_t file_type, hid_t mem_type, const void* data, hsize_t n, hsize_t cols,
            const H5Meta& meta, const H5Dims& dims, hid_t xfer) {
  H5Dclose(h5_put_open(g, name, file_type, mem_type, data, n, cols, meta, dims, xfer));
}

void h5_put_doubles(hid_t g, const std::string& name, const std::vector<double>& v, hsize_t cols, const H5Meta& meta,
                    const H5Dims& dims) {
  h5_put(g, name, H5T_IEEE_F64LE, H5T_NATIVE_DOUBLE, v.data(), v.size() / std::max<hsize_t>(cols, 1), cols, meta, dims);
}

void h5_put_strings(hid_t g, const std::string& name, const std::vector<std::string>& v, const H5Meta& meta,
                    const H5Dims& dims) {
  std::vector<const char*> p;
  for (const auto& s : v) p.push_back(s.c_str());
  const hid_t t = h5_vlen_string(), xfer = h5_string_xfer(p.size());
  h5_put(g, name, t, t, p.data(), v.size(), 0, meta, dims, xfer);
  H5Tclose(t), H5Pclose(xfer);
}

}  // namespace racsim::io
