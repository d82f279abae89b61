#include "racsim/io/hdf5_reader.h"

#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <limits>
#include <sstream>
#include <stdexcept>

#include "racsim/core/error.h"
#include "racsim/io/hdf5_util.h"

namespace racsim::io {

namespace {

constexpr std::size_t kMaxFixedString = 1 << 16;  // bytes of a fixed-length string racsim reads

// An HDF5 id closed when it goes out of scope.
struct Id {
  hid_t id = -1;
  herr_t (*close)(hid_t) = nullptr;
  Id(hid_t i, herr_t (*c)(hid_t)) : id(i), close(c) {}
  ~Id() {
    if (id >= 0) close(id);
  }
  Id(const Id&) = delete;
  Id& operator=(const Id&) = delete;
  operator hid_t() const { return id; }
};

const char* class_name(H5T_class_t c) {
  switch (c) {
    case H5T_INTEGER: return "integer";
    case H5T_FLOAT: return "float";
    case H5T_STRING: return "string";
    case H5T_COMPOUND: return "compound";
    case H5T_ARRAY: return "array";
    case H5T_VLEN: return "variable-length";
    case H5T_ENUM: return "enum";
    case H5T_REFERENCE: return "reference";
    case H5T_OPAQUE: return "opaque";
    case H5T_BITFIELD: return "bitfield";
    case H5T_TIME: return "time";
    default: return "unknown";
  }
}

// What an attribute or dataset is: its class, rank and extent.
struct Shape {
  H5T_class_t cls = H5T_NO_CLASS;
  bool is_signed = false, vlen_string = false;
  std::size_t string_size = 0;  // a fixed-length string's bytes
  int rank = -1;                // 0: scalar; -1: null or unreadable dataspace
  std::vector<hsize_t> dims;
  std::string text(const char* what) const {
    std::ostringstream s;
    s << "a" << (cls == H5T_INTEGER ? "n " : " ") << class_name(cls) << " " << what;
    if (rank < 0) return s.str() + " with no dataspace";
    if (rank == 0) return s.str() + " (scalar)";
    s << " of rank " << rank << " and shape (";
    for (std::size_t k = 0; k < dims.size(); ++k) s << (k ? ", " : "") << dims[k];
    return s.str() + ")";
  }
  hsize_t points() const {
    hsize_t n = 1;
    for (hsize_t d : dims) n = d != 0 && n > std::numeric_limits<hsize_t>::max() / d ? std::numeric_limits<hsize_t>::max() : n * d;
    return n;
  }
};

Shape shape_of(hid_t type, hid_t space) {
  Shape s;
  s.cls = H5Tget_class(type);
  if (s.cls == H5T_INTEGER) s.is_signed = H5Tget_sign(type) == H5T_SGN_2;
  if (s.cls == H5T_STRING) {
    s.vlen_string = H5Tis_variable_str(type) > 0;
    s.string_size = H5Tget_size(type);
    if (!s.vlen_string && (s.string_size == 0 || s.string_size > kMaxFixedString)) s.cls = H5T_NO_CLASS;  // not one we read
  }
  const H5S_class_t sc = H5Sget_simple_extent_type(space);
  if (sc == H5S_SCALAR) {
    s.rank = 0;
  } else if (sc == H5S_SIMPLE) {
    const int r = H5Sget_simple_extent_ndims(space);
    if (r >= 0 && r <= H5S_MAX_RANK) {
      s.dims.resize(static_cast<std::size_t>(r));
      if (H5Sget_simple_extent_dims(space, s.dims.data(), nullptr) == r) s.rank = r;
    }
  }
  return s;
}

bool plain_name(const std::string& name) {
  return !name.empty() && name != "." && name != ".." && name.find('/') == std::string::npos &&
         name.find('\0') == std::string::npos;
}

std::string count_text(std::size_t n, const char* one, const char* many) {
  return std::to_string(n) + " " + (n == 1 ? one : many);
}

}  // namespace

H5Reader::H5Reader(const std::string& path) : path_(path) {
  h5_init();
  if (::access(path.c_str(), R_OK) != 0) throw InputError(path + ": cannot open: " + std::strerror(errno));
  struct stat st {};
  if (::stat(path.c_str(), &st) != 0 || !S_ISREG(st.st_mode))
    throw InputError(path + ": not a regular file (racsim reads HDF5 files only from regular files)");
  if (H5Fis_hdf5(path.c_str()) <= 0) throw InputError(path + ": cannot open as HDF5 (not an HDF5 file)");
  const hid_t fapl = H5Pcreate(H5P_FILE_ACCESS);
  H5Pset_file_locking(fapl, 0, 1);  // reading only; a writer's lock is not ours to take
  file_ = H5Fopen(path.c_str(), H5F_ACC_RDONLY, fapl);
  H5Pclose(fapl);
  if (file_ < 0) throw InputError(path + ": cannot open as HDF5 (damaged)");
}

H5Reader::~H5Reader() {
  if (file_ >= 0) H5Fclose(file_);
}

void H5Reader::refuse(const std::string& object, const std::string& what) const {
  throw InputError(path_ + ": " + object + ": " + what);
}

std::string H5Reader::object(const std::string& obj, const std::string& name) const {
  const std::string full = (obj == "/" ? std::string() : obj) + "/" + name;
  if (!plain_name(name)) refuse(obj, "the name \"" + name + "\" is not one link name (a '/', '.' or '..')");
  return full;
}

bool H5Reader::has_attr(const std::string& obj, const std::string& name) const {
  if (!plain_name(name)) return false;
  if (obj != "/" && H5Lexists(file_, obj.c_str(), H5P_DEFAULT) <= 0) return false;
  return H5Aexists_by_name(file_, obj.c_str(), name.c_str(), H5P_DEFAULT) > 0;
}

bool H5Reader::has(const std::string& obj, const std::string& name) const {
  if (!plain_name(name)) return false;
  if (obj != "/" && H5Lexists(file_, obj.c_str(), H5P_DEFAULT) <= 0) return false;
  const std::string full = (obj == "/" ? std::string() : obj) + "/" + name;
  return H5Lexists(file_, full.c_str(), H5P_DEFAULT) > 0;
}

namespace {

// Reads `n` strings of type `ft` with `read(mem_type, buffer)`: variable-length or fixed.
template <class Read>
bool read_strings(const Shape& s, std::size_t n, std::vector<std::string>& out, Read read) {
  out.clear();
  if (n == 0) return true;
  if (s.vlen_string) {
    const hid_t t = h5_vlen_string();
    std::vector<char*> p(n, nullptr);
    const bool ok = read(t, p.data()) >= 0;
    for (char* c : p) {
      if (ok) out.emplace_back(c ? c : "");
      if (c) H5free_memory(c);
    }
    H5Tclose(t);
    return ok;
  }
  const hid_t t = H5Tcopy(H5T_C_S1);
  H5Tset_size(t, s.string_size);
  std::vector<char> buf(n * s.string_size);
  const bool ok = read(t, buf.data()) >= 0;
  H5Tclose(t);
  for (std::size_t k = 0; ok && k < n; ++k) {
    const char* c = buf.data() + k * s.string_size;
    out.emplace_back(c, strnlen(c, s.string_size));
  }
  return ok;
}

// The attribute `name` of `obj` opened (refused through the reader when it is missing).
hid_t open_attr(const H5Reader& r, hid_t file, const std::string& obj, const std::string& name,
                const std::string& where) {
  if (!r.has_attr(obj, name)) r.refuse(where, "missing");
  return H5Aopen_by_name(file, obj.c_str(), name.c_str(), H5P_DEFAULT, H5P_DEFAULT);
}

// An attribute of `obj` opened for reading, with its shape; a missing or damaged one is refused
// (through the reader, naming the file).
struct OpenAttr {
  std::string where;
  Id a, t, sp;
  Shape s;
  OpenAttr(const H5Reader& r, hid_t file, const std::string& obj, const std::string& name)
      : where("attribute " + name + " of " + obj),
        a(open_attr(r, file, obj, name, where), H5Aclose),
        t(a < 0 ? -1 : H5Aget_type(a), H5Tclose),
        sp(a < 0 ? -1 : H5Aget_space(a), H5Sclose) {
    if (a < 0) r.refuse(where, "cannot be opened (damaged)");
    s = shape_of(t, sp);
  }
};

}  // namespace

std::string H5Reader::attr_string(const std::string& obj, const std::string& name, std::size_t max_bytes) const {
  const OpenAttr at(*this, file_, obj, name);
  const std::string& where = at.where;
  const Id& a = at.a;
  const Shape& s = at.s;
  if (s.cls != H5T_STRING || s.rank != 0) refuse(where, "expected a scalar string, found " + s.text("attribute"));
  std::vector<std::string> v;
  if (!read_strings(s, 1, v, [&](hid_t mt, void* buf) { return H5Aread(a, mt, buf); }))
    refuse(where, "cannot be read (damaged)");
  if (v[0].size() > max_bytes) refuse(where, "longer than " + std::to_string(max_bytes) + " bytes");
  return v[0];
}

std::vector<std::string> H5Reader::attr_strings(const std::string& obj, const std::string& name,
                                                std::size_t max_count) const {
  const OpenAttr at(*this, file_, obj, name);
  const std::string& where = at.where;
  const Id& a = at.a;
  const Shape& s = at.s;
  if (s.cls != H5T_STRING || (s.rank != 0 && s.rank != 1))
    refuse(where, "expected strings (a scalar or rank 1), found " + s.text("attribute"));
  const std::size_t n = s.rank == 0 ? 1 : static_cast<std::size_t>(std::min<hsize_t>(s.dims[0], max_count + 1));
  if (s.rank == 1 && s.dims[0] > max_count)
    refuse(where, "expected at most " + count_text(max_count, "string", "strings") + ", found " + s.text("attribute"));
  std::vector<std::string> out;
  if (!read_strings(s, n, out, [&](hid_t mt, void* buf) { return H5Aread(a, mt, buf); }))
    refuse(where, "cannot be read (damaged)");
  if (s.rank == 0) {  // the older layout: one string, a line each
    std::vector<std::string> lines;
    std::stringstream ss(out[0]);
    for (std::string l; std::getline(ss, l);) lines.push_back(l);
    if (lines.size() > max_count)
      refuse(where, "expected at most " + count_text(max_count, "line", "lines") + ", found " + std::to_string(lines.size()));
    return lines;
  }
  if (out.size() == 1 && out[0].empty()) out.clear();  // the empty list (see h5_attr)
  return out;
}

std::uint64_t H5Reader::attr_u64(const std::string& obj, const std::string& name, std::uint64_t lo,
                                 std::uint64_t hi) const {
  const OpenAttr at(*this, file_, obj, name);
  const std::string& where = at.where;
  const Id& a = at.a;
  const Shape& s = at.s;
  if (s.cls != H5T_INTEGER || s.rank != 0) refuse(where, "expected a scalar integer, found " + s.text("attribute"));
  std::uint64_t v = 0;
  if (s.is_signed) {
    std::int64_t x = 0;
    if (H5Aread(a, H5T_NATIVE_INT64, &x) < 0) refuse(where, "cannot be read (damaged)");
    if (x < 0) refuse(where, "expected an integer from " + std::to_string(lo) + " to " + std::to_string(hi) +
                                 ", found " + std::to_string(x));
    v = static_cast<std::uint64_t>(x);
  } else if (H5Aread(a, H5T_NATIVE_UINT64, &v) < 0) {
    refuse(where, "cannot be read (damaged)");
  }
  if (v < lo || v > hi)
    refuse(where, "expected an integer from " + std::to_string(lo) + " to " + std::to_string(hi) + ", found " +
                      std::to_string(v));
  return v;
}

H5T_class_t H5Reader::dataset_class(const std::string& obj, const std::string& name) const {
  const std::string full = object(obj, name);
  if (H5Lexists(file_, obj.c_str(), H5P_DEFAULT) <= 0 || H5Lexists(file_, full.c_str(), H5P_DEFAULT) <= 0)
    refuse(full, "missing");
  const Id d(H5Dopen2(file_, full.c_str(), H5P_DEFAULT), H5Dclose);
  if (d < 0) refuse(full, "not a dataset, or damaged");
  const Id t(H5Dget_type(d), H5Tclose);
  return H5Tget_class(t);
}

namespace {

// Opens obj/name as a dataset of exactly n (x cols) values of one of `classes`; refuses otherwise.
struct CheckedDataset {
  hid_t d = -1;
  Shape s;
  ~CheckedDataset() {
    if (d >= 0) H5Dclose(d);
  }
};

}  // namespace

// One function for the three dataset reads: the checks (the dataset has exactly n rows), then
// `read(dataset, shape, memory space, file space)` of its rows [first, first + count).
template <class Read>
static void read_dataset(const H5Reader& r, hid_t file, const std::string& full, std::initializer_list<H5T_class_t> classes,
                         const char* expected, std::size_t n, std::size_t cols, std::size_t first, std::size_t count,
                         Read read) {
  if (H5Lexists(file, full.c_str(), H5P_DEFAULT) <= 0) r.refuse(full, "missing");
  CheckedDataset c;
  c.d = H5Dopen2(file, full.c_str(), H5P_DEFAULT);
  if (c.d < 0) r.refuse(full, "not a dataset, or damaged");
  {
    const Id t(H5Dget_type(c.d), H5Tclose), sp(H5Dget_space(c.d), H5Sclose);
    c.s = shape_of(t, sp);
  }
  bool ok_class = false;
  for (H5T_class_t k : classes) ok_class = ok_class || c.s.cls == k;
  const int rank = cols == 0 ? 1 : 2;
  const bool ok_shape = c.s.rank == rank && c.s.dims[0] == n && (cols == 0 || c.s.dims[1] == cols);
  if (!ok_class || !ok_shape) {
    std::string want = "expected " + std::string(expected) + " of shape (" + std::to_string(n) +
                       (cols ? ", " + std::to_string(cols) : std::string()) + ")";
    r.refuse(full, want + ", found " + c.s.text("dataset"));
  }
  if (first > n || count > n - first) throw std::logic_error(full + ": rows beyond the dataset's");
  if (count == 0) return;
  bool ok = false;
  if (first == 0 && count == n) {
    ok = read(c.d, c.s, H5S_ALL, H5S_ALL);
  } else {  // the rows as a hyperslab
    const std::vector<hsize_t> start{first, 0}, extent{count, cols};
    const Id fs(H5Dget_space(c.d), H5Sclose), ms(H5Screate_simple(rank, extent.data(), nullptr), H5Sclose);
    ok = fs >= 0 && ms >= 0 && H5Sselect_hyperslab(fs, H5S_SELECT_SET, start.data(), nullptr, extent.data(), nullptr) >= 0 &&
         read(c.d, c.s, ms.id, fs.id);
  }
  if (!ok) r.refuse(full, "cannot be read (damaged)");
}

std::vector<double> H5Reader::doubles(const std::string& obj, const std::string& name, std::size_t n,
                                      std::size_t cols) const {
  return doubles(obj, name, n, cols, 0, n);
}

std::vector<double> H5Reader::doubles(const std::string& obj, const std::string& name, std::size_t n, std::size_t cols,
                                      std::size_t first, std::size_t count) const {
  std::vector<double> v;
  read_dataset(*this, file_, object(obj, name), {H5T_FLOAT, H5T_INTEGER}, "numbers", n, cols, first, count,
               [&](hid_t d, const Shape&, hid_t ms, hid_t fs) {
                 v.resize(count * std::max<std::size_t>(cols, 1));
                 return H5Dread(d, H5T_NATIVE_DOUBLE, ms, fs, H5P_DEFAULT, v.data()) >= 0;
               });
  return v;
}

std::vector<std::uint64_t> H5Reader::u64s(const std::string& obj, const std::string& name, std::size_t n) const {
  return u64s(obj, name, n, 0, n);
}

std::vector<std::uint64_t> H5Reader::u64s(const std::string& obj, const std::string& name, std::size_t n, std::size_t first,
                                          std::size_t count) const {
  std::vector<std::uint64_t> v;
  const std::string full = object(obj, name);
  read_dataset(*this, file_, full, {H5T_INTEGER}, "integers", n, 0, first, count, [&](hid_t d, const Shape& s, hid_t ms, hid_t fs) {
    if (!s.is_signed) {
      v.resize(count);
      return H5Dread(d, H5T_NATIVE_UINT64, ms, fs, H5P_DEFAULT, v.data()) >= 0;
    }
    std::vector<std::int64_t> x(count);
    if (H5Dread(d, H5T_NATIVE_INT64, ms, fs, H5P_DEFAULT, x.data()) < 0) return false;
    for (std::size_t k = 0; k < count; ++k) {
      if (x[k] < 0)
        refuse(full, "expected non-negative integers, found " + std::to_string(x[k]) + " at row " + std::to_string(first + k));
      v.push_back(static_cast<std::uint64_t>(x[k]));
    }
    return true;
  });
  return v;
}

std::vector<std::string> H5Reader::strings(const std::string& obj, const std::string& name, std::size_t n) const {
  return strings(obj, name, n, 0, n);
}

std::vector<std::string> H5Reader::strings(const std::string& obj, const std::string& name, std::size_t n, std::size_t first,
                                           std::size_t count) const {
  std::vector<std::string> v;
  read_dataset(*this, file_, object(obj, name), {H5T_STRING}, "strings", n, 0, first, count,
               [&](hid_t d, const Shape& s, hid_t ms, hid_t fs) {
                 return read_strings(s, count, v, [&](hid_t mt, void* buf) { return H5Dread(d, mt, ms, fs, H5P_DEFAULT, buf); });
               });
  return v;
}

}  // namespace racsim::io
