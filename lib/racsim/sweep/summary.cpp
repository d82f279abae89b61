// The sweep summary on disk: HDF5 (column datasets under /runs) and CSV.
#include <hdf5.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cfloat>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <exception>
#include <memory>
#include <fstream>
#include <sstream>
#include <stdexcept>

#include "racsim/core/error.h"
#include "racsim/core/strings.h"
#include "racsim/io/hdf5_reader.h"
#include "racsim/io/hdf5_util.h"
#include "racsim/io/output_file.h"
#include "racsim/io/scenario_yaml.h"
#include "racsim/sim/ensemble.h"
#include "racsim/sweep/sweep.h"

namespace racsim::sweep {

namespace {

// ---- HDF5 helpers --------------------------------------------------------------------

using io::h5_attr;
hid_t check(hid_t id, const std::string& what) { return io::h5_check(id, what); }

// The dimensions every per-run dataset is on (docs/sweeps.md): `run` (/runs/run, the runs'
// indices in the grid; /points/point for /points) on its rows, the root's `joint` on a
// per-joint metric's columns.
using Dims = io::H5Dims;
using io::h5_put;
using io::h5_put_doubles;
using io::h5_put_open;
using io::h5_put_strings;

/// The unit of a swept key's value as a parsable unit string, or "" when the schema's is prose
/// (a list's units, "parameter units"): the description then holds it.
/// The most swept keys a summary may list (a grid of more axes is not a grid people sweep).
constexpr std::size_t kMaxSweptKeys = 1000;

std::string swept_unit(const std::string& path) {
  const std::string u = io::key_unit(path);
  if (u == "samples") return "1";  // a count
  if (u.find_first_of(", ") != std::string::npos || u.find("units") != std::string::npos) return "";
  return u;
}

bool numeric(const std::string& s) {
  char* end = nullptr;
  std::strtod(s.c_str(), &end);
  return !s.empty() && *end == '\0';
}

// ---- CSV ------------------------------------------------------------------------------------

std::string csv_field(const std::string& s) {
  if (s.find_first_of(",\"\n") == std::string::npos) return s;
  std::string q = "\"";
  for (char c : s) q += c == '"' ? std::string("\"\"") : std::string(1, c);
  return q + "\"";
}

/// The fields of a CSV line into `out` (its strings reused: a journal of 10^6 lines allocates
/// little): a '"' opens a quoted stretch, in which "" is a quote and ',' is text.
void csv_split(const std::string& line, std::vector<std::string>& out) {
  std::size_t n = 0;
  auto field = [&]() -> std::string& {
    if (n == out.size()) out.emplace_back();
    std::string& f = out[n++];
    f.clear();
    return f;
  };
  std::string* cur = &field();
  const std::size_t size = line.size();
  for (std::size_t i = 0; i < size;) {
    std::size_t j = i;  // plain text up to the next ',' or '"'
    while (j < size && line[j] != ',' && line[j] != '"') ++j;
    cur->append(line, i, j - i);
    if (j == size) break;
    if (line[j] == ',') {
      cur = &field();
      i = j + 1;
      continue;
    }
    for (i = j + 1; i < size; ++i) {  // quoted, up to its closing quote
      if (line[i] != '"') {
        cur->push_back(line[i]);
      } else if (i + 1 < size && line[i + 1] == '"') {
        cur->push_back('"');
        ++i;
      } else {
        ++i;
        break;
      }
    }
  }
  out.resize(n);
}

/// What std::stod (std::stoull) reads from s, false where it throws: `fast_ok(v)` says where
/// std::from_chars's v, read from the whole field, is that number; anything else is left to the
/// C function `strto` (strtod, strtoull) as std::sto* leaves it (no number, or ERANGE: false),
/// errno kept as it was.
template <class T, class FastOk, class Strto>
bool std_number(const std::string& s, T* x, FastOk fast_ok, Strto strto) {
  const char* const e = s.data() + s.size();
  T v{};
  const auto r = std::from_chars(s.data(), e, v);
  if (r.ec == std::errc() && r.ptr == e && fast_ok(v)) {
    *x = v;
    return true;
  }
  const int saved = errno;
  errno = 0;
  char* end = nullptr;
  v = strto(s.c_str(), &end);
  const bool ok = end != s.c_str() && errno != ERANGE;
  if (errno == 0) errno = saved;
  if (ok) *x = v;
  return ok;
}

/// The number std::stod reads from s. Both round to nearest, so a field from_chars reads to a
/// normal double above DBL_MIN in magnitude (or "0") is that double; at DBL_MIN and below
/// glibc's strtod may set ERANGE where from_chars does not ("2.2250738585072012e-308" rounds up
/// to DBL_MIN), and spaces, a '+', hex, inf, nan, subnormal or out-of-range values and text
/// after the number are strtod's too.
bool stod_value(const std::string& s, double* x) {
  return std_number(
      s, x, [&](double v) { return (std::isnormal(v) && std::abs(v) > DBL_MIN) || (v == 0 && s == "0"); },
      [](const char* c, char** end) { return std::strtod(c, end); });
}

/// The same for std::stoull (unsigned long long, base 10): from_chars's whole-field reads are its.
bool stoull_value(const std::string& s, unsigned long long* x) {
  return std_number(
      s, x, [](unsigned long long) { return true; }, [](const char* c, char** end) { return std::strtoull(c, end, 10); });
}

std::string num(double x) { return std::isnan(x) ? "" : format_number(x); }

}  // namespace

std::vector<CsvColumn> csv_columns(const std::vector<std::string>& paths, sim::MetricShape shape, bool margin,
                                   const std::string& e_unit, const std::string& u_unit) {
  std::vector<CsvColumn> c;
  c.push_back({"index", "", "integer", "index of the run in the grid (the last axis varies fastest)"});
  for (const auto& p : paths) c.push_back({p, swept_unit(p), "", "the value of " + p});
  c.push_back({"status", "", "string", "completed, diverged, failed or timed_out"});
  c.push_back({"diverged_time", "s", "number", "when the run diverged (empty unless diverged)"});
  c.push_back({"reason", "", "string", "why the run diverged or failed (empty otherwise)"});
  const sim::Metrics m(shape);
  sim::for_each_metric(m, [&](const char* name, int width, bool per_joint, const char* arm_units, const double*) {
    const std::string unit = sim::metric_unit(arm_units, e_unit, u_unit), what = sim::metric_long_name(name);
    if (!per_joint) c.push_back({name, unit, "number", what});
    for (int j = 1; per_joint && j <= width; ++j)
      c.push_back({std::string(name) + "_" + std::to_string(j), unit, "number", what + ", joint " + std::to_string(j)});
  });
  c.push_back({"seed", "", "integer", "the run's noise seed"});
  c.push_back({"wall_time", "s", "number", "the run's wall-clock time"});
  if (margin) {
    c.push_back({"lambda_star", "1/s", "number", "the run's largest non-neutral Lyapunov exponent (racsim analyze)"});
    c.push_back({"resolution", "1/s", "number", "the analysis window's resolution of lambda_star"});
    c.push_back({"rho_max", "1", "number", "the run's largest frozen-time spectral radius (racsim analyze)"});
  }
  return c;
}

std::string csv_header(const std::vector<std::string>& paths, sim::MetricShape shape, bool margin) {
  std::string h;
  for (const auto& c : csv_columns(paths, shape, margin)) h += (h.empty() ? "" : ",") + csv_field(c.name);
  return h;
}

namespace {
// The row's metrics with `joints` per-joint entries. A run that failed or timed out has none:
// NaN (the HDF5 datasets' _FillValue, an empty CSV field). The contact metrics are columns when
// the table's shape has them (a plant with an environment).
sim::Metrics metrics_of(const RunOutcome& o, sim::MetricShape shape) {
  if (o.metrics.dof == shape.joints && o.status != RunStatus::failed && o.status != RunStatus::timed_out) {
    sim::Metrics m = o.metrics;
    if (m.contact && !shape.contact) m.contact = false;  // a table without the contact's columns
    if (!m.contact && shape.contact) {                   // a run without them in a table with them
      m.contact = true;
      sim::for_each_metric(m, [](const char* name, int, bool, const char*, double* v) {
        for (const char* c : sim::kContactMetrics)
          if (std::string(name) == c) *v = std::nan("");
      });
    }
    return m;
  }
  sim::Metrics m(shape);
  sim::for_each_metric(m, [](const char*, int width, bool, const char*, double* v) {
    for (int j = 0; j < width; ++j) v[j] = std::nan("");
  });
  return m;
}
}  // namespace

std::string csv_line(const SweepRow& r, sim::MetricShape shape, bool margin) {
  const auto& o = r.outcome;
  const sim::Metrics m = metrics_of(o, shape);
  std::string l = std::to_string(r.index);
  for (const auto& v : r.values) l += "," + csv_field(v);
  l += std::string(",") + run_status_name(o.status) + "," + (o.status == RunStatus::diverged ? num(o.diverged_time) : "") +
       "," + csv_field(o.reason);
  sim::for_each_metric(m, [&](const char*, int width, bool, const char*, const double* v) {
    for (int j = 0; j < width; ++j) l += "," + num(v[j]);
  });
  l += "," + std::to_string(o.seed) + "," + num(o.wall_time);
  if (margin) l += "," + num(o.lambda_star) + "," + num(o.resolution) + "," + num(o.rho_max);
  return l;
}

std::vector<SweepRow> read_csv_rows(const std::string& path, std::size_t n_paths, sim::MetricShape shape, bool margin) {
  std::vector<SweepRow> rows;
  for_each_csv_row(path, n_paths, shape, margin, [&](SweepRow&& r) { rows.push_back(std::move(r)); });
  return rows;
}

bool parse_csv_row(const std::string& line, std::size_t n_paths, sim::MetricShape shape, bool margin, SweepRow* row) {
  const std::size_t metric_columns = static_cast<std::size_t>(sim::metric_values(shape.joints, shape.contact));
  const std::size_t want = 1 + n_paths + 3 + metric_columns + 2 + (margin ? 3 : 0);
  thread_local std::vector<std::string> f;
  csv_split(line, f);
  if (f.size() != want) return false;  // a line cut short by an interruption
  // The numbers as std::stoul, stod and stoull read them (stod_value): a field they refuse
  // refuses the line.
  SweepRow r;
  std::size_t k = 0;
  unsigned long long u = 0;
  if (!stoull_value(f[k++], &u)) return false;
  r.index = static_cast<std::size_t>(u);
  for (std::size_t p = 0; p < n_paths; ++p) r.values.push_back(f[k++]);
  auto& o = r.outcome;
  try {
    o.status = run_status_from_name(f[k++]);
  } catch (const std::exception&) {
    return false;
  }
  const std::string& dt = f[k++];
  o.diverged_time = 0;
  if (!dt.empty() && !stod_value(dt, &o.diverged_time)) return false;
  o.reason = f[k++];
  o.metrics = sim::Metrics(shape);
  bool ok = true;
  sim::for_each_metric(o.metrics, [&](const char*, int width, bool, const char*, double* v) {
    for (int j = 0; j < width; ++j) {
      const std::string& s = f[k++];
      v[j] = NAN;
      if (!s.empty() && !stod_value(s, &v[j])) ok = false;
    }
  });
  if (!ok || !stoull_value(f[k++], &u)) return false;
  o.seed = u;
  o.wall_time = 0;
  if (!f[k].empty() && !stod_value(f[k], &o.wall_time)) return false;
  ++k;
  for (double* v : {&o.lambda_star, &o.resolution, &o.rho_max})
    if (margin) {
      *v = NAN;
      if (!f[k].empty() && !stod_value(f[k], v)) return false;
      ++k;
    }
  *row = std::move(r);
  return true;
}

void for_each_csv_row(const std::string& path, std::size_t n_paths, sim::MetricShape shape, bool margin,
                      const std::function<void(SweepRow&&)>& each) {
  std::ifstream in(path);
  std::string line;
  std::getline(in, line);  // header
  SweepRow r;
  while (std::getline(in, line))
    if (parse_csv_row(line, n_paths, shape, margin, &r)) each(std::move(r));
}

void append_row(RowColumns& c, const SweepRow& r, sim::MetricShape shape) {
  const auto& o = r.outcome;
  c.index.push_back(r.index);
  c.seed.push_back(o.seed);
  c.status.push_back(o.status);
  c.reason.push_back(o.reason);
  c.diverged_time.push_back(o.diverged_time);
  c.wall_time.push_back(o.wall_time);
  c.lambda_star.push_back(o.lambda_star), c.resolution.push_back(o.resolution), c.rho_max.push_back(o.rho_max);
  const sim::Metrics m = metrics_of(o, shape);
  std::size_t k = 0;
  sim::for_each_metric(m, [&](const char*, int width, bool, const char*, const double* v) {
    if (k == c.metrics.size()) c.metrics.emplace_back();
    auto& col = c.metrics[k++];
    col.insert(col.end(), v, v + width);
  });
  if (c.values.size() < r.values.size()) c.values.resize(r.values.size());
  for (std::size_t p = 0; p < r.values.size(); ++p) c.values[p].push_back(r.values[p]);
}

namespace {
template <class T>
void append_column(std::vector<T>& to, std::vector<T>& from) {
  if (to.empty()) to = std::move(from);
  else to.insert(to.end(), std::make_move_iterator(from.begin()), std::make_move_iterator(from.end()));
  from = std::vector<T>{};
}
}  // namespace

void append_rows(RowColumns& r, RowColumns&& from) {
  append_column(r.index, from.index), append_column(r.seed, from.seed), append_column(r.status, from.status);
  append_column(r.reason, from.reason), append_column(r.diverged_time, from.diverged_time);
  append_column(r.wall_time, from.wall_time), append_column(r.lambda_star, from.lambda_star);
  append_column(r.resolution, from.resolution), append_column(r.rho_max, from.rho_max);
  if (r.metrics.size() < from.metrics.size()) r.metrics.resize(from.metrics.size());
  if (r.values.size() < from.values.size()) r.values.resize(from.values.size());
  for (std::size_t k = 0; k < from.metrics.size(); ++k) append_column(r.metrics[k], from.metrics[k]);
  for (std::size_t k = 0; k < from.values.size(); ++k) append_column(r.values[k], from.values[k]);
}

RowColumns columns_of(const SweepTable& t) {
  RowColumns c;
  c.values.resize(t.paths.size());
  for (const auto& r : t.rows) append_row(c, r, t.shape());
  if (c.metrics.empty()) {  // no rows: the columns still one per metric
    const sim::Metrics m(t.shape());
    sim::for_each_metric(m, [&](const char*, int, bool, const char*, const double*) { c.metrics.emplace_back(); });
  }
  return c;
}

SweepRow row_of(const RowColumns& c, std::size_t k, sim::MetricShape shape) {
  SweepRow r;
  r.index = c.index[k];
  for (const auto& v : c.values) r.values.push_back(v[k]);
  auto& o = r.outcome;
  o.status = c.status[k];
  o.reason = c.reason[k];
  o.diverged_time = c.diverged_time[k];
  o.seed = c.seed[k];
  o.wall_time = c.wall_time[k];
  o.lambda_star = c.lambda_star[k], o.resolution = c.resolution[k], o.rho_max = c.rho_max[k];
  o.metrics = sim::Metrics(shape);
  std::size_t m = 0;
  sim::for_each_metric(o.metrics, [&](const char*, int width, bool, const char*, double* v) {
    const auto w = static_cast<std::size_t>(width);
    std::copy_n(c.metrics[m++].begin() + static_cast<std::ptrdiff_t>(k * w), w, v);
  });
  return r;
}

namespace {
template <class T>
void select(std::vector<T>& v, const std::vector<std::size_t>& order, std::size_t width = 1) {
  std::vector<T> out;
  out.reserve(order.size() * width);
  for (auto k : order) out.insert(out.end(), std::make_move_iterator(v.begin() + static_cast<std::ptrdiff_t>(k * width)),
                                  std::make_move_iterator(v.begin() + static_cast<std::ptrdiff_t>((k + 1) * width)));
  v = std::move(out);
}
}  // namespace

void select_rows(RowColumns& c, const std::vector<std::size_t>& order) {
  const std::size_t n = c.size();
  select(c.index, order), select(c.seed, order), select(c.status, order), select(c.reason, order);
  select(c.diverged_time, order), select(c.wall_time, order);
  select(c.lambda_star, order), select(c.resolution, order), select(c.rho_max, order);
  for (auto& m : c.metrics) select(m, order, n ? m.size() / n : 1);
  for (auto& v : c.values) select(v, order);
}

namespace {
/// The ensemble statistics of every grid point with rows in c (sorted by index); firsts gets
/// each point's first row.
std::vector<sim::EnsembleStats> point_stats_of(const RowColumns& c, std::size_t seeds, sim::MetricShape shape,
                                               std::vector<std::size_t>* firsts) {
  std::vector<sim::EnsembleStats> st;
  std::vector<sim::Member> members;
  auto point = [&](std::size_t k) { return seeds ? c.index[k] / seeds : c.index[k]; };
  firsts->clear();
  for (std::size_t k = 0; k <= c.size(); ++k) {  // a point's members are together
    if (k == c.size() || (!firsts->empty() && point(firsts->back()) != point(k))) {
      if (!members.empty()) st.push_back(sim::ensemble_stats(members, shape));
      members.clear();
      if (k == c.size()) break;
    }
    if (members.empty()) firsts->push_back(k);
    const SweepRow r = row_of(c, k, shape);
    sim::Member m;
    m.kind = r.outcome.status == RunStatus::completed  ? sim::Member::completed
             : r.outcome.status == RunStatus::diverged ? sim::Member::diverged
                                                       : sim::Member::failed;
    m.metrics = r.outcome.metrics;
    m.diverged_time = r.outcome.diverged_time;
    members.push_back(std::move(m));
  }
  return st;
}
}  // namespace

std::vector<sim::EnsembleStats> point_stats(const SweepTable& t, std::vector<const SweepRow*>* first_rows) {
  std::vector<std::size_t> firsts;
  auto st = point_stats_of(columns_of(t), t.seeds, t.shape(), &firsts);
  if (first_rows) {
    first_rows->clear();
    for (auto k : firsts) first_rows->push_back(&t.rows[k]);
  }
  return st;
}

Tally tally(const SweepTable& t) { return tally(t, columns_of(t)); }

Tally tally(const SweepTable& head, const RowColumns& rows) {
  Tally y;
  y.rows = rows.size();
  for (const auto s : rows.status) ++y.status[static_cast<int>(s)];
  std::vector<std::size_t> firsts;
  if (!head.seeds) return y;
  for (const auto& st : point_stats_of(rows, head.seeds, head.shape(), &firsts)) {
    ++y.points;
    if (std::isnan(st.p_diverged)) continue;
    y.p_diverged_min = std::isnan(y.p_diverged_min) ? st.p_diverged : std::min(y.p_diverged_min, st.p_diverged);
    y.p_diverged_max = std::isnan(y.p_diverged_max) ? st.p_diverged : std::max(y.p_diverged_max, st.p_diverged);
  }
  return y;
}

void write_lines_atomically(const std::string& path, const std::string& head, std::size_t n,
                            const std::function<std::string(std::size_t)>& line) {
  io::AtomicFile out(path);
  std::string text = head;
  for (std::size_t k = 0; k < n; ++k) {
    text += line(k);
    text += '\n';
    if (text.size() >= (1u << 20)) out.write(text), text.clear();
  }
  out.write(text);
  out.commit();
}

void write_table_csv(const std::string& path, const SweepTable& t) {
  write_lines_atomically(path, csv_header(t.paths, t.shape(), t.margin) + "\n", t.rows.size(),
                         [&](std::size_t k) { return csv_line(t.rows[k], t.shape(), t.margin); });
}

void write_table_csv(const std::string& path, const SweepTable& head, const RowColumns& rows) {
  write_lines_atomically(path, csv_header(head.paths, head.shape(), head.margin) + "\n", rows.size(),
                         [&](std::size_t k) { return csv_line(row_of(rows, k, head.shape()), head.shape(), head.margin); });
}

namespace {

/// A dataset of `shape` under g with the meta and dimension scales h5_put gives one (axis k on
/// scales[k], -1 or absent: none), created contiguous and empty: its rows are written later,
/// block by block (write_rows).
hid_t create_dataset(hid_t g, const std::string& name, hid_t file_type, const std::vector<hsize_t>& shape,
                     const io::H5Meta& meta, const std::vector<hid_t>& scales) {
  const hid_t sp = H5Screate_simple(static_cast<int>(shape.size()), shape.data(), nullptr);
  const hid_t dcpl = H5Pcreate(H5P_DATASET_CREATE);
  if (meta.nan_fill) io::h5_nan_fill(dcpl);
  const hid_t d = check(H5Dcreate2(g, name.c_str(), file_type, sp, H5P_DEFAULT, dcpl, H5P_DEFAULT), name);
  H5Pclose(dcpl), H5Sclose(sp);
  if (meta.units) h5_attr(d, "units", std::string(meta.units));
  if (!meta.description.empty()) {
    h5_attr(d, "description", meta.description);
    h5_attr(d, "long_name", meta.description);  // CF's name of the variable for people
  }
  if (meta.nan_fill) io::h5_nan_fill_attr(d);
  for (std::size_t axis = 0; axis < shape.size() && axis < scales.size(); ++axis)
    if (scales[axis] >= 0) io::h5_attach_dimension(d, scales[axis], static_cast<unsigned>(axis));
  return d;
}

/// Rows [first, first + count) of the dataset d (rows, then the rest of its shape) from `data`.
void write_rows(hid_t d, hid_t mem_type, hsize_t first, hsize_t count, const void* data, hid_t xfer = H5P_DEFAULT) {
  if (count == 0) return;
  const hid_t fs = check(H5Dget_space(d), "dataspace");
  const int rank = H5Sget_simple_extent_ndims(fs);
  std::vector<hsize_t> extent(static_cast<std::size_t>(rank)), start(static_cast<std::size_t>(rank), 0);
  H5Sget_simple_extent_dims(fs, extent.data(), nullptr);
  start[0] = first;
  extent[0] = count;
  H5Sselect_hyperslab(fs, H5S_SELECT_SET, start.data(), nullptr, extent.data(), nullptr);
  const hid_t ms = H5Screate_simple(rank, extent.data(), nullptr);
  const herr_t e = H5Dwrite(d, mem_type, ms, fs, xfer, data);
  H5Sclose(ms), H5Sclose(fs);
  if (e < 0) {
    char name[256] = "";
    H5Iget_name(d, name, sizeof name);
    io::h5_fail(std::string("write ") + name);
  }
}

void write_strings(hid_t d, hsize_t first, const std::vector<const char*>& p) {
  const hid_t t = io::h5_vlen_string(), xfer = io::h5_string_xfer(p.size());
  try {
    write_rows(d, t, first, p.size(), p.data(), xfer);
  } catch (...) {
    H5Tclose(t), H5Pclose(xfer);
    throw;
  }
  H5Tclose(t), H5Pclose(xfer);
}

hid_t vlen_dataset(hid_t g, const std::string& name, hsize_t n, const io::H5Meta& meta, const std::vector<hid_t>& scales) {
  const hid_t t = io::h5_vlen_string();
  const hid_t d = create_dataset(g, name, t, {n}, meta, scales);
  H5Tclose(t);
  return d;
}

/// The `joint` dimension (1..joints) under `parent`: made by the first table written there.
hid_t joint_dimension(hid_t parent, int joints) {
  if (H5Lexists(parent, "joint", H5P_DEFAULT) > 0) return check(H5Dopen2(parent, "joint", H5P_DEFAULT), "dataset joint");
  return io::h5_number_dimension(parent, "joint", static_cast<std::size_t>(joints), "joint number");
}

/// The swept values under g/values, one dataset of n rows per key on the dimension `rows`:
/// numbers as doubles (numeric[p]), anything else as strings; returned open, in key order.
std::vector<hid_t> values_datasets(hid_t g, const std::vector<std::string>& paths, const std::vector<bool>& numeric,
                                   hsize_t n, hid_t rows) {
  const hid_t vg = check(H5Gcreate2(g, "values", H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT), "group values");
  std::vector<hid_t> out;
  for (std::size_t p = 0; p < paths.size(); ++p) {
    const std::string what = "the value of " + paths[p];
    if (numeric.at(p)) {
      const std::string unit = swept_unit(paths[p]);  // the swept key's unit, from the schema
      const std::string prose = io::key_unit(paths[p]);
      out.push_back(create_dataset(
          vg, paths[p], H5T_IEEE_F64LE, {n},
          {unit.empty() ? nullptr : unit.c_str(), unit.empty() && !prose.empty() ? what + " (" + prose + ")" : what, false},
          {rows}));
    } else {
      out.push_back(vlen_dataset(vg, paths[p], n, {nullptr, what, false}, {rows}));
    }
  }
  H5Gclose(vg);
  return out;
}

/// Rows [first, first + count) of the values datasets, from the columns `values` (one per key).
void write_values(const std::vector<hid_t>& ds, const std::vector<bool>& numeric, hsize_t first,
                  const std::vector<std::vector<std::string>>& values, std::size_t count) {
  for (std::size_t p = 0; p < ds.size(); ++p) {
    const auto& col = values.at(p);
    if (numeric[p]) {
      std::vector<double> dv(count);
      for (std::size_t i = 0; i < count; ++i) dv[i] = std::strtod(col[i].c_str(), nullptr);
      write_rows(ds[p], H5T_NATIVE_DOUBLE, first, count, dv.data());
    } else {
      std::vector<const char*> sv(count);
      for (std::size_t i = 0; i < count; ++i) sv[i] = col[i].c_str();
      write_strings(ds[p], first, sv);
    }
  }
}

void close_all(std::vector<hid_t>& ids) {
  for (hid_t& d : ids)
    if (d >= 0) H5Dclose(d), d = -1;
}

}  // namespace

// The writer's parts (not in the anonymous namespace: SummaryWriter::Impl holds them).
namespace summary_h5 {

/// A summary's /runs (or tune's): the layout of docs/sweeps.md, every dataset created at once
/// with its rows, filled block by block.
struct RunsGroup {
  hid_t g = -1;
  Dims dims;
  hid_t seed = -1, status = -1, reason = -1, diverged_time = -1, wall_time = -1;
  hid_t lambda_star = -1, resolution = -1, rho_max = -1, point = -1, member = -1;
  std::vector<hid_t> metrics, values;
  std::vector<bool> numeric;
  std::size_t seeds = 0, written = 0, n = 0;

  RunsGroup(hid_t parent, const char* name, const SweepTable& t, std::size_t rows, const std::vector<bool>& num)
      : numeric(num), seeds(t.seeds), n(rows) {
    g = check(H5Gcreate2(parent, name, H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT), std::string("group ") + name);
    // The run dimension: <name>/run, each row's index in the grid (rows of a shard or of a merge
    // need not be 0..n-1); every dataset below the group (its own and values') is on it.
    dims.rows = create_dataset(g, "run", H5T_STD_U64LE, {n},
                               {nullptr, "index of the run in the grid (the last axis varies fastest, docs/sweeps.md)", false}, {});
    io::h5_make_dimension(dims.rows, "run");
    dims.cols = joint_dimension(parent, t.joints);
    const std::vector<hid_t> on{dims.rows, dims.cols};
    seed = create_dataset(g, "seed", H5T_STD_U64LE, {n}, {nullptr, "the run's noise seed", false}, on);
    status = vlen_dataset(g, "status", n, {nullptr, "completed, diverged, failed or timed_out", false}, on);
    reason = vlen_dataset(g, "reason", n, {nullptr, "why the run diverged or failed (empty otherwise)", false}, on);
    diverged_time = create_dataset(g, "diverged_time", H5T_IEEE_F64LE, {n},
                                   {"s", "when the run diverged (NaN unless diverged)", true}, on);
    const sim::Metrics shape(t.shape());
    sim::for_each_metric(shape, [&](const char* metric, int width, bool per_joint, const char* arm_units, const double*) {
      const std::string units = sim::metric_unit(arm_units, t.e_unit, t.u_unit);
      metrics.push_back(create_dataset(
          g, metric, H5T_IEEE_F64LE, per_joint ? std::vector<hsize_t>{n, static_cast<hsize_t>(width)} : std::vector<hsize_t>{n},
          {units.c_str(), std::string("run metric ") + metric + " (docs/output.md; NaN for a run that failed or timed out)", true},
          on));
    });
    wall_time = create_dataset(g, "wall_time", H5T_IEEE_F64LE, {n}, {"s", "the run's wall-clock time", false}, on);
    if (t.margin) {
      lambda_star = create_dataset(
          g, "lambda_star", H5T_IEEE_F64LE, {n},
          {"1/s", "the run's largest non-neutral Lyapunov exponent (racsim analyze; the margin is its negative)", true}, on);
      resolution = create_dataset(g, "resolution", H5T_IEEE_F64LE, {n},
                                  {"1/s", "the analysis window's resolution of lambda_star", true}, on);
      rho_max = create_dataset(g, "rho_max", H5T_IEEE_F64LE, {n},
                               {"1", "the run's largest frozen-time spectral radius (racsim analyze)", true}, on);
    }
    values = values_datasets(g, t.paths, numeric, n, dims.rows);
    if (seeds) {
      point = create_dataset(g, "point", H5T_STD_U64LE, {n}, {nullptr, "the grid point of the run (a row of /points)", false}, on);
      member = create_dataset(
          g, "member", H5T_STD_U64LE, {n},
          {nullptr, "the run's member of its point's seed ensemble: its seed is splitmix64(base + member)", false}, on);
    }
  }
  RunsGroup(const RunsGroup&) = delete;
  RunsGroup& operator=(const RunsGroup&) = delete;
  ~RunsGroup() { close(); }

  /// The rows c, after those written.
  void write(const RowColumns& c) {
    const std::size_t k = c.size();
    if (k == 0) return;
    if (written + k > n) throw std::logic_error("sweep summary: more rows than announced");
    const hsize_t at = written;
    write_rows(dims.rows, H5T_NATIVE_UINT64, at, k, c.index.data());
    write_rows(seed, H5T_NATIVE_UINT64, at, k, c.seed.data());
    std::vector<const char*> p(k);
    for (std::size_t i = 0; i < k; ++i) p[i] = run_status_name(c.status[i]);
    write_strings(status, at, p);
    for (std::size_t i = 0; i < k; ++i) p[i] = c.reason[i].c_str();
    write_strings(reason, at, p);
    std::vector<double> dt(k);
    for (std::size_t i = 0; i < k; ++i) dt[i] = c.status[i] == RunStatus::diverged ? c.diverged_time[i] : NAN;
    write_rows(diverged_time, H5T_NATIVE_DOUBLE, at, k, dt.data());
    for (std::size_t m = 0; m < metrics.size(); ++m) write_rows(metrics[m], H5T_NATIVE_DOUBLE, at, k, c.metrics.at(m).data());
    write_rows(wall_time, H5T_NATIVE_DOUBLE, at, k, c.wall_time.data());
    if (lambda_star >= 0) {
      write_rows(lambda_star, H5T_NATIVE_DOUBLE, at, k, c.lambda_star.data());
      write_rows(resolution, H5T_NATIVE_DOUBLE, at, k, c.resolution.data());
      write_rows(rho_max, H5T_NATIVE_DOUBLE, at, k, c.rho_max.data());
    }
    write_values(values, numeric, at, c.values, k);
    if (seeds) {
      std::vector<std::uint64_t> pt(k), mb(k);
      for (std::size_t i = 0; i < k; ++i) pt[i] = c.index[i] / seeds, mb[i] = c.index[i] % seeds;
      write_rows(point, H5T_NATIVE_UINT64, at, k, pt.data());
      write_rows(member, H5T_NATIVE_UINT64, at, k, mb.data());
    }
    written += k;
  }

  void close() {
    if (g < 0) return;
    std::vector<hid_t> ids{seed, status, reason, diverged_time, wall_time, lambda_star, resolution, rho_max, point, member};
    close_all(ids), close_all(metrics), close_all(values);
    H5Dclose(dims.rows), H5Dclose(dims.cols);
    H5Gclose(g);
    g = -1;
  }
};

/// /points: one row per grid point, the statistics of its members, on the dimension `point`
/// (/points/point, the grid point's index); written a block of points at a time.
struct PointsGroup {
  static constexpr std::size_t nq = sim::kQuantileLevels.size();
  hid_t g = -1, quantile = -1;
  Dims dims;
  hid_t completed = -1, diverged = -1, failed = -1, p = -1, lo = -1, hi = -1, diverged_time = -1;
  std::vector<hid_t> metrics, values;
  std::vector<std::size_t> widths;
  std::vector<bool> numeric;
  int joints = 2;
  std::size_t written = 0;
  // The block being filled.
  std::vector<std::uint64_t> b_index, b_done, b_div, b_failed;
  std::vector<double> b_p, b_lo, b_hi, b_dt;
  std::vector<std::vector<double>> b_metrics;  // per metric: point-major, then quantile, then joint
  std::vector<std::vector<std::string>> b_values;

  PointsGroup(hid_t f, const SweepTable& t, std::size_t n, const std::vector<bool>& num) : numeric(num), joints(t.joints) {
    g = check(H5Gcreate2(f, "points", H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT), "group points");
    h5_attr(g, "description",
            std::string("Seed-ensemble statistics, one row per grid point: P(diverged) over the completed and "
                        "diverged members with its Wilson 95 % score interval; quantiles (the dimension quantile: min, q05, "
                        "q50, q95, max; Hyndman-Fan type 7, numpy's default) of each metric over the completed members and of "
                        "the divergence time over all members (+inf: completed). NaN where no member enters."));
    dims.rows = create_dataset(g, "point", H5T_STD_U64LE, {n}, {nullptr, "the grid point (/runs/point)", false}, {});
    io::h5_make_dimension(dims.rows, "point");
    dims.cols = joint_dimension(f, t.joints);
    const std::vector<hid_t> on{dims.rows, dims.cols};
    completed = create_dataset(g, "completed", H5T_STD_U64LE, {n}, {nullptr, "members that completed", false}, on);
    diverged = create_dataset(g, "diverged", H5T_STD_U64LE, {n}, {nullptr, "members that diverged", false}, on);
    failed = create_dataset(g, "failed", H5T_STD_U64LE, {n},
                            {nullptr, "members that failed or timed out (not in the statistics)", false}, on);
    p = create_dataset(g, "p_diverged", H5T_IEEE_F64LE, {n}, {"1", "diverged / (completed + diverged)", true}, on);
    lo = create_dataset(g, "p_diverged_lo", H5T_IEEE_F64LE, {n},
                        {"1", "lower end of the Wilson 95 % score interval of P(diverged)", true}, on);
    hi = create_dataset(g, "p_diverged_hi", H5T_IEEE_F64LE, {n},
                        {"1", "upper end of the Wilson 95 % score interval of P(diverged)", true}, on);
    values = values_datasets(g, t.paths, numeric, n, dims.rows);
    b_values.resize(t.paths.size());
    // The quantiles, a dimension: /points/quantile (the levels) with quantile_name beside it; every
    // metric on (point, quantile[, joint]), the divergence time on (point, quantile).
    quantile = h5_put_open(g, "quantile", H5T_IEEE_F64LE, H5T_NATIVE_DOUBLE, sim::kQuantileLevels.data(), nq, 0,
                           {"1", "quantile level over the members (Hyndman-Fan type 7)", false}, {});
    io::h5_make_dimension(quantile, "quantile");
    const std::vector<std::string> qnames(sim::kQuantileNames.begin(), sim::kQuantileNames.end());
    h5_put_strings(g, "quantile_name", qnames, {nullptr, "the quantile's name", false}, {quantile, -1});
    const sim::Metrics shape(t.shape());
    sim::for_each_metric(shape, [&](const char* name, int width, bool per_joint, const char* arm_units, const double*) {
      const auto w = static_cast<hsize_t>(width);
      const std::string units = sim::metric_unit(arm_units, t.e_unit, t.u_unit);
      std::vector<hsize_t> extent{n, nq};
      if (per_joint) extent.push_back(w);
      metrics.push_back(create_dataset(g, name, H5T_IEEE_F64LE, extent,
                                       {units.c_str(),
                                        "quantiles over the completed members of the run metric " + std::string(name) +
                                            " (docs/output.md; NaN where no member completed)",
                                        true},
                                       {dims.rows, quantile, dims.cols}));
      widths.push_back(static_cast<std::size_t>(width));
    });
    b_metrics.resize(metrics.size());
    diverged_time = create_dataset(g, "diverged_time", H5T_IEEE_F64LE, {n, nq},
                                   {"s", "quantiles of the divergence time over all members (+inf: the member completed)", true},
                                   {dims.rows, quantile});
  }
  PointsGroup(const PointsGroup&) = delete;
  PointsGroup& operator=(const PointsGroup&) = delete;
  ~PointsGroup() { close(); }

  /// Point `point`'s statistics; `values` its (first member's) swept values.
  void add(std::uint64_t point, const sim::EnsembleStats& st, const std::vector<std::string>& vals) {
    b_index.push_back(point), b_done.push_back(st.completed), b_div.push_back(st.diverged), b_failed.push_back(st.failed);
    const bool none = st.members() == 0;
    b_p.push_back(st.p_diverged), b_lo.push_back(none ? NAN : st.p_interval.lo), b_hi.push_back(none ? NAN : st.p_interval.hi);
    for (std::size_t q = 0; q < nq; ++q) {
      std::size_t m = 0;
      sim::for_each_metric(st.quantile[q], [&](const char*, int, bool, const char*, const double* x) {
        if (m < b_metrics.size()) b_metrics[m].insert(b_metrics[m].end(), x, x + widths[m]);
        ++m;
      });
    }
    b_dt.insert(b_dt.end(), st.diverged_time.begin(), st.diverged_time.end());
    for (std::size_t k = 0; k < b_values.size(); ++k) b_values[k].push_back(vals.at(k));
    if (b_index.size() >= 1024) flush();
  }

  void flush() {
    const std::size_t k = b_index.size();
    if (k == 0) return;
    const hsize_t at = written;
    write_rows(dims.rows, H5T_NATIVE_UINT64, at, k, b_index.data());
    write_rows(completed, H5T_NATIVE_UINT64, at, k, b_done.data());
    write_rows(diverged, H5T_NATIVE_UINT64, at, k, b_div.data());
    write_rows(failed, H5T_NATIVE_UINT64, at, k, b_failed.data());
    write_rows(p, H5T_NATIVE_DOUBLE, at, k, b_p.data());
    write_rows(lo, H5T_NATIVE_DOUBLE, at, k, b_lo.data());
    write_rows(hi, H5T_NATIVE_DOUBLE, at, k, b_hi.data());
    write_values(values, numeric, at, b_values, k);
    for (std::size_t m = 0; m < metrics.size(); ++m) write_rows(metrics[m], H5T_NATIVE_DOUBLE, at, k, b_metrics[m].data());
    write_rows(diverged_time, H5T_NATIVE_DOUBLE, at, k, b_dt.data());
    written += k;
    for (auto* v : {&b_index, &b_done, &b_div, &b_failed}) v->clear();
    for (auto* v : {&b_p, &b_lo, &b_hi, &b_dt}) v->clear();
    for (auto& v : b_metrics) v.clear();
    for (auto& v : b_values) v.clear();
  }

  void close() {
    if (g < 0) return;
    std::vector<hid_t> ids{completed, diverged, failed, p, lo, hi, diverged_time, quantile};
    close_all(ids), close_all(metrics), close_all(values);
    H5Dclose(dims.rows), H5Dclose(dims.cols);
    H5Gclose(g);
    g = -1;
  }
};

}  // namespace summary_h5

using summary_h5::PointsGroup;
using summary_h5::RunsGroup;

std::vector<bool> numeric_values(const RowColumns& rows, std::size_t keys) {
  std::vector<bool> out(keys, true);
  for (std::size_t p = 0; p < keys; ++p)
    for (const auto& v : rows.values.at(p))
      if (!numeric(v)) {
        out[p] = false;
        break;
      }
  return out;
}

std::vector<bool> numeric_values(const SweepSpec& spec, const RunList& runs) {
  const auto& axes = spec.grid.axes();
  std::vector<bool> out(axes.size(), true);
  bool all = true;
  for (std::size_t p = 0; p < axes.size(); ++p)
    for (const auto& v : axes[p].values)
      if (!numeric(v)) out[p] = false, all = false;
  if (all) return out;  // every value a number: so are those of any runs
  // A key with a value that is not a number: is one of these runs' values not a number?
  std::vector<bool> unknown(out.size());
  for (std::size_t p = 0; p < out.size(); ++p) unknown[p] = !out[p], out[p] = true;
  std::size_t left = static_cast<std::size_t>(std::count(unknown.begin(), unknown.end(), true));
  for (std::size_t k = 0; k < runs.size() && left > 0; ++k) {
    const std::vector<std::string> v = spec.grid.values(point_of(spec, runs[k]));
    for (std::size_t p = 0; p < out.size(); ++p)
      if (unknown[p] && !numeric(v[p])) out[p] = false, unknown[p] = false, --left;
  }
  return out;
}

struct SummaryWriter::Impl {
  std::string h5_path, csv_path;
  SweepTable head;
  std::size_t n = 0;
  std::unique_ptr<io::AtomicFile> h5_file, csv_file;
  hid_t f = -1;
  std::unique_ptr<RunsGroup> runs;
  std::unique_ptr<PointsGroup> points;
  RowColumns block;
  std::string csv_text;
  Tally y;
  // The grid point being gathered (with seeds): its members and its first row's values.
  std::vector<sim::Member> members;
  std::uint64_t point = 0;
  std::vector<std::string> point_values;
  std::exception_ptr error;
  bool finished = false;

  /// Each row, in order: its CSV line, its count, its point's statistics.
  void observe(const SweepRow& r) {
    if (csv_file) {
      csv_text += csv_line(r, head.shape(), head.margin);
      csv_text += '\n';
      if (csv_text.size() >= (1u << 20)) csv_file->write(csv_text), csv_text.clear();
    }
    ++y.rows;
    ++y.status[static_cast<int>(r.outcome.status)];
    if (!head.seeds) return;
    const std::uint64_t pt = r.index / head.seeds;
    if (!members.empty() && pt != point) close_point();
    if (members.empty()) point = pt, point_values = r.values;
    sim::Member m;
    const auto s = r.outcome.status;
    m.kind = s == RunStatus::completed ? sim::Member::completed
             : s == RunStatus::diverged ? sim::Member::diverged
                                        : sim::Member::failed;
    m.metrics = metrics_of(r.outcome, head.shape());
    m.diverged_time = r.outcome.diverged_time;
    members.push_back(std::move(m));
  }

  void close_point() {
    if (members.empty()) return;
    const sim::EnsembleStats st = sim::ensemble_stats(members, head.shape());
    ++y.points;
    if (!std::isnan(st.p_diverged)) {
      y.p_diverged_min = std::isnan(y.p_diverged_min) ? st.p_diverged : std::min(y.p_diverged_min, st.p_diverged);
      y.p_diverged_max = std::isnan(y.p_diverged_max) ? st.p_diverged : std::max(y.p_diverged_max, st.p_diverged);
    }
    if (points) points->add(point, st, point_values);
    members.clear();
  }

  void flush() {
    runs->write(block);
    block = RowColumns{};
    block.values.resize(head.paths.size());
  }

  void close_h5() {
    points.reset();
    runs.reset();
    if (f >= 0) {
      const hid_t id = f;
      f = -1;
      if (H5Fclose(id) < 0) io::h5_fail("close " + h5_path);  // the metadata is written here
    }
  }

  ~Impl() {
    try {
      close_h5();
    } catch (...) {
    }
  }
};

SummaryWriter::SummaryWriter(std::string h5_path, std::string csv_path) : impl_(std::make_unique<Impl>()) {
  impl_->h5_path = std::move(h5_path);
  impl_->csv_path = std::move(csv_path);
}

SummaryWriter::~SummaryWriter() = default;

void SummaryWriter::begin(const SweepTable& t, std::size_t rows, const std::vector<bool>& numeric) {
  Impl& w = *impl_;
  w.head = t;
  w.head.rows.clear();
  w.n = rows;
  w.block.values.resize(t.paths.size());
  io::h5_init();
  w.h5_file = std::make_unique<io::AtomicFile>(w.h5_path);
  // HDF5's metadata cache at a fixed 1 MiB (its default grows to 32 MiB): the variable-length
  // strings' heap collections of every block written would otherwise stay in memory.
  const hid_t fapl = io::h5_fixed_cache_access(1 << 20);
  try {
    w.f = io::h5_create_private(w.h5_file->temp_path(), fapl);
  } catch (...) {
    H5Pclose(fapl);
    throw;
  }
  H5Pclose(fapl);
  const hid_t f = w.f;
  h5_attr(f, "kind", std::string("racsim sweep"));
  h5_attr(f, "Conventions", std::string(io::kCfConventions));
  h5_attr(f, "racsim_version", t.version);
  h5_attr(f, "sweep_id", t.id);
  h5_attr(f, "scenario", t.scenario_yaml);
  h5_attr(f, "scenario_source", t.source);
  h5_attr(f, "grid", t.grid_text);
  h5_attr(f, "paths", t.paths);
  h5_attr(f, "total_runs", static_cast<std::uint64_t>(t.total));
  if (t.seeds) h5_attr(f, "seeds", static_cast<std::uint64_t>(t.seeds));
  h5_attr(f, "joints", static_cast<std::uint64_t>(t.joints));
  if (t.contact) h5_attr(f, "contact_metrics", std::uint64_t{1});  // only then: other files stay as they were
  h5_attr(f, "shard", t.shard);
  h5_attr(f, "rows", static_cast<std::uint64_t>(rows));
  w.runs = std::make_unique<RunsGroup>(f, "runs", t, rows, numeric);
  // /points only over every member of every point: a shard's file has part of each point's members,
  // whose statistics would read as the point's (the merge of the shards writes them).
  if (t.seeds && rows == t.total) w.points = std::make_unique<PointsGroup>(f, t, t.total / t.seeds, numeric);
  if (!w.csv_path.empty()) {
    w.csv_file = std::make_unique<io::AtomicFile>(w.csv_path);
    w.csv_text = csv_header(t.paths, t.shape(), t.margin) + "\n";
  }
}

void SummaryWriter::add(const SweepRow& r) {
  Impl& w = *impl_;
  if (w.error) return;
  try {
    append_row(w.block, r, w.head.shape());
    w.observe(r);
    if (w.block.size() >= kSummaryBlock) w.flush();
  } catch (...) {
    w.error = std::current_exception();
  }
}

void SummaryWriter::add(const RowColumns& rows) {
  Impl& w = *impl_;
  if (w.error) return;
  try {
    w.flush();
    for (std::size_t k = 0; k < rows.size(); ++k) w.observe(row_of(rows, k, w.head.shape()));
    w.runs->write(rows);
  } catch (...) {
    w.error = std::current_exception();
  }
}

void SummaryWriter::finish() {
  Impl& w = *impl_;
  if (!w.error) {
    try {
      w.flush();
      w.close_point();
      if (w.points) w.points->flush();
      if (w.runs->written != w.n)
        throw std::logic_error("sweep summary: " + std::to_string(w.runs->written) + " rows written of " +
                               std::to_string(w.n));
      w.close_h5();
      w.h5_file->commit();
      if (w.csv_file) {
        w.csv_file->write(w.csv_text);
        w.csv_text.clear();
        w.csv_file->commit();
      }
    } catch (...) {
      w.error = std::current_exception();
    }
  }
  if (w.error) {
    try {
      w.close_h5();
    } catch (...) {
    }
    std::rethrow_exception(w.error);
  }
}

const Tally& SummaryWriter::tally() const { return impl_->y; }

void write_rows_h5(std::int64_t parent_id, const char* name, const SweepTable& t) {
  static_assert(sizeof(hid_t) == sizeof(std::int64_t), "hid_t is 64 bits (HDF5 >= 1.10)");
  const RowColumns c = columns_of(t);
  RunsGroup g(static_cast<hid_t>(parent_id), name, t, c.size(), numeric_values(c, t.paths.size()));
  g.write(c);
}

void write_table_h5(const std::string& path, const SweepTable& t) { write_table_h5(path, t, columns_of(t)); }

void write_table_h5(const std::string& path, const SweepTable& t, const RowColumns& rows) {
  SummaryWriter w(path, "");
  w.begin(t, rows.size(), numeric_values(rows, t.paths.size()));
  w.add(rows);
  w.finish();
}

struct SummaryReader::Impl {
  io::H5Reader h;
  SweepTable t;
  std::size_t n = 0, at = 0;
  std::string index_name;
  std::vector<bool> seen;  // per run of the sweep: a row read (1 bit a run)
  std::uint64_t last = 0;
  bool in_order = true, started = false;
  explicit Impl(const std::string& path) : h(path) {}
};

SummaryReader::SummaryReader(const std::string& path, std::size_t max_runs) : impl_(std::make_unique<Impl>(path)) {
  // Every object checked for class, rank, shape and range before it is read (io::H5Reader):
  // a shard may come from anywhere, and a forged one is bad input, never a crash.
  const io::H5Reader& h = impl_->h;
  if (!h.has_attr("/", "kind"))
    throw InputError(path + ": not a racsim sweep summary" +
                     (h.has_attr("/", "racsim_version") ? std::string(" (it is the file of one racsim run)") : ""));
  SweepTable& t = impl_->t;
  if (h.attr_string("/", "kind", 64) != "racsim sweep") throw InputError(path + ": not a racsim sweep summary (its kind is not \"racsim sweep\")");
  t.version = h.attr_string("/", "racsim_version", 256);
  t.id = h.attr_string("/", "sweep_id", 256);
  t.scenario_yaml = h.attr_string("/", "scenario");
  t.source = h.attr_string("/", "scenario_source", 4096);
  t.grid_text = h.attr_string("/", "grid");
  t.paths = h.attr_strings("/", "paths", kMaxSweptKeys);  // an array, or (older files) one string of lines
  for (std::size_t k = 0; k < t.paths.size(); ++k) {
    const std::string& p = t.paths[k];
    if (p.empty() || p.find('/') != std::string::npos || p.front() == '.' || p.size() > 256)
      h.refuse("attribute paths of /", "entry " + std::to_string(k) + " \"" + p + "\" is not a scenario key path");
    for (std::size_t j = 0; j < k; ++j)
      if (t.paths[j] == p) h.refuse("attribute paths of /", "the key " + p + " is listed twice");
  }
  t.total = h.attr_u64("/", "total_runs", 0, max_runs);
  t.seeds = h.has_attr("/", "seeds") ? h.attr_u64("/", "seeds", 1, std::max<std::size_t>(t.total, 1)) : 0;
  if (t.seeds && t.total % t.seeds != 0)
    h.refuse("attribute seeds of /", std::to_string(t.seeds) + " members per point do not divide total_runs " +
                                      std::to_string(t.total));
  // files before n joints: 2
  t.joints = h.has_attr("/", "joints") ? static_cast<int>(h.attr_u64("/", "joints", 1, kMaxJoints)) : 2;
  t.contact = h.has_attr("/", "contact_metrics") && h.attr_u64("/", "contact_metrics", 0, 1) == 1;
  t.shard = h.attr_string("/", "shard", 64);
  impl_->n = h.attr_u64("/", "rows", 0, t.total);
  if (!h.has("/", "runs")) h.refuse("/runs", "missing (the group of the runs' rows)");
  for (auto [name, unit] : {std::pair{"max_abs_e", &t.e_unit}, std::pair{"max_abs_u", &t.u_unit}})
    if (h.has_attr(std::string("/runs/") + name, "units")) *unit = h.attr_string(std::string("/runs/") + name, "units", 64);
  impl_->index_name = h.has("/runs", "run") ? "run" : "index";  // "index" before the run dimension
  t.margin = h.has("/runs", "lambda_star");
}

SummaryReader::~SummaryReader() = default;

const SweepTable& SummaryReader::head() const { return impl_->t; }
std::size_t SummaryReader::rows() const { return impl_->n; }
bool SummaryReader::in_order() const { return impl_->in_order; }

bool SummaryReader::next(RowColumns* rows, std::size_t count) {
  Impl& r = *impl_;
  const io::H5Reader& h = r.h;
  const SweepTable& t = r.t;
  const std::size_t n = r.n, first = r.at, k = std::min(count, n - r.at);
  RowColumns& c = *rows;
  c = RowColumns{};
  if (k == 0 && r.started) return false;  // (a file of no rows gives one empty block: its columns)
  r.started = true;
  const std::vector<std::uint64_t> index = h.u64s("/runs", r.index_name, n, first, k);
  const std::vector<std::uint64_t> seed = h.u64s("/runs", "seed", n, first, k);
  const auto status = h.strings("/runs", "status", n, first, k), reason = h.strings("/runs", "reason", n, first, k);
  const auto dt = h.doubles("/runs", "diverged_time", n, 0, first, k), wall = h.doubles("/runs", "wall_time", n, 0, first, k);
  std::vector<double> ls, res, rho;
  if (t.margin)
    ls = h.doubles("/runs", "lambda_star", n, 0, first, k), res = h.doubles("/runs", "resolution", n, 0, first, k),
    rho = h.doubles("/runs", "rho_max", n, 0, first, k);
  const sim::Metrics shape(t.shape());
  sim::for_each_metric(shape, [&](const char* name, int width, bool per_joint, const char*, const double*) {
    const auto w = static_cast<std::size_t>(width);
    if (h.has("/runs", name)) c.metrics.push_back(h.doubles("/runs", name, n, per_joint ? w : 0, first, k));
    else c.metrics.emplace_back(k * w, NAN);  // a summary written before this metric existed (rms_u, int_e2, int_u2, hf_u)
  });
  for (const auto& p : t.paths) {
    if (h.dataset_class("/runs/values", p) == H5T_STRING) {
      c.values.push_back(h.strings("/runs/values", p, n, first, k));
    } else {
      std::vector<std::string> sv;
      sv.reserve(k);
      for (double x : h.doubles("/runs/values", p, n, 0, first, k)) sv.push_back(format_number(x));
      c.values.push_back(std::move(sv));
    }
  }
  if (r.seen.size() != t.total) r.seen.assign(t.total, false);
  for (std::size_t j = 0; j < k; ++j) {
    const std::size_t i = first + j;
    if (index[j] >= t.total)
      h.refuse("/runs/run", "row " + std::to_string(i) + " is run " + std::to_string(index[j]) + ", beyond total_runs " +
                                std::to_string(t.total));
    if (r.seen[index[j]]) h.refuse("/runs/run", "run " + std::to_string(index[j]) + " appears twice");
    r.seen[index[j]] = true;
    if (i > 0 && index[j] < r.last) r.in_order = false;
    r.last = index[j];
    try {
      c.status.push_back(run_status_from_name(status[j]));
    } catch (const std::invalid_argument&) {
      h.refuse("/runs/status", "row " + std::to_string(i) + ": expected completed, diverged, failed or timed_out, found \"" +
                                   status[j].substr(0, 40) + "\"");
    }
    c.diverged_time.push_back(std::isnan(dt[j]) ? 0 : dt[j]);
  }
  c.index = index;
  c.seed = seed;
  c.reason = reason;
  c.wall_time = wall;
  if (t.margin) c.lambda_star = ls, c.resolution = res, c.rho_max = rho;
  else c.lambda_star.assign(k, NAN), c.resolution.assign(k, NAN), c.rho_max.assign(k, NAN);
  r.at += k;
  return true;
}

SweepTable read_table_h5(const std::string& path, std::size_t max_runs, RowColumns* rows) {
  SummaryReader reader(path, max_runs);
  reader.next(rows, reader.rows());  // every row in one block
  RowColumns& c = *rows;
  // Sorted by index (racsim writes them so; a file of another order is sorted here).
  if (!reader.in_order()) {
    std::vector<std::size_t> order(c.size());
    for (std::size_t i = 0; i < order.size(); ++i) order[i] = i;
    std::sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) { return c.index[a] < c.index[b]; });
    select_rows(c, order);
  }
  return reader.head();
}

SweepTable read_table_h5(const std::string& path, std::size_t max_runs) {
  RowColumns c;
  SweepTable t = read_table_h5(path, max_runs, &c);
  t.rows.reserve(c.size());
  for (std::size_t k = 0; k < c.size(); ++k) t.rows.push_back(row_of(c, k, t.shape()));
  return t;
}

}  // namespace racsim::sweep
