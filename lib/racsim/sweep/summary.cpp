// The sweep summary on disk: HDF5 (column datasets under /runs) and CSV.
#include <hdf5.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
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

std::vector<std::string> csv_split(const std::string& line) {
  std::vector<std::string> out;
  std::string cur;
  bool quoted = false;
  for (std::size_t i = 0; i < line.size(); ++i) {
    const char c = line[i];
    if (quoted) {
      if (c == '"' && i + 1 < line.size() && line[i + 1] == '"') cur += '"', ++i;
      else if (c == '"') quoted = false;
      else cur += c;
    } else if (c == '"') {
      quoted = true;
    } else if (c == ',') {
      out.push_back(cur);
      cur.clear();
    } else {
      cur += c;
    }
  }
  out.push_back(cur);
  return out;
}

std::string num(double x) { return std::isnan(x) ? "" : format_number(x); }

}  // namespace

std::vector<CsvColumn> csv_columns(const std::vector<std::string>& paths, int joints, bool margin,
                                   const std::string& e_unit, const std::string& u_unit) {
  std::vector<CsvColumn> c;
  c.push_back({"index", "", "integer", "index of the run in the grid (the last axis varies fastest)"});
  for (const auto& p : paths) c.push_back({p, swept_unit(p), "", "the value of " + p});
  c.push_back({"status", "", "string", "completed, diverged, failed or timed_out"});
  c.push_back({"diverged_time", "s", "number", "when the run diverged (empty unless diverged)"});
  c.push_back({"reason", "", "string", "why the run diverged or failed (empty otherwise)"});
  const sim::Metrics m(joints);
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

std::string csv_header(const std::vector<std::string>& paths, int joints, bool margin) {
  std::string h;
  for (const auto& c : csv_columns(paths, joints, margin)) h += (h.empty() ? "" : ",") + csv_field(c.name);
  return h;
}

namespace {
// The row's metrics with `joints` per-joint entries. A run that failed or timed out has none:
// NaN (the HDF5 datasets' _FillValue, an empty CSV field). The sweep's tables hold the arm's
// metrics; a contact run's own (sim/metrics.h) are in its run file, not yet in a sweep's columns.
sim::Metrics metrics_of(const RunOutcome& o, int joints) {
  if (o.metrics.dof == joints && o.status != RunStatus::failed && o.status != RunStatus::timed_out) {
    sim::Metrics m = o.metrics;
    m.contact = false;
    return m;
  }
  sim::Metrics m(joints);
  sim::for_each_metric(m, [](const char*, int width, bool, const char*, double* v) {
    for (int j = 0; j < width; ++j) v[j] = std::nan("");
  });
  return m;
}
}  // namespace

std::string csv_line(const SweepRow& r, int joints, bool margin) {
  const auto& o = r.outcome;
  const sim::Metrics m = metrics_of(o, joints);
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

std::vector<SweepRow> read_csv_rows(const std::string& path, std::size_t n_paths, int joints, bool margin) {
  std::vector<SweepRow> rows;
  for_each_csv_row(path, n_paths, joints, margin, [&](SweepRow&& r) { rows.push_back(std::move(r)); });
  return rows;
}

void for_each_csv_row(const std::string& path, std::size_t n_paths, int joints, bool margin,
                      const std::function<void(SweepRow&&)>& each) {
  std::ifstream in(path);
  std::string line;
  std::getline(in, line);  // header
  const std::size_t metric_columns = static_cast<std::size_t>(sim::metric_values(joints));
  const std::size_t want = 1 + n_paths + 3 + metric_columns + 2 + (margin ? 3 : 0);
  while (std::getline(in, line)) {
    const auto f = csv_split(line);
    if (f.size() != want) continue;  // a line cut short by an interruption
    SweepRow r;
    try {
      std::size_t k = 0;
      r.index = std::stoul(f[k++]);
      for (std::size_t p = 0; p < n_paths; ++p) r.values.push_back(f[k++]);
      auto& o = r.outcome;
      o.status = run_status_from_name(f[k++]);
      const std::string dt = f[k++];
      o.diverged_time = dt.empty() ? 0 : std::stod(dt);
      o.reason = f[k++];
      o.metrics = sim::Metrics(joints);
      sim::for_each_metric(o.metrics, [&](const char*, int width, bool, const char*, double* v) {
        for (int j = 0; j < width; ++j) {
          const std::string s = f[k++];
          v[j] = s.empty() ? NAN : std::stod(s);
        }
      });
      o.seed = std::stoull(f[k++]);
      o.wall_time = f[k].empty() ? 0 : std::stod(f[k]);
      ++k;
      for (double* v : {&o.lambda_star, &o.resolution, &o.rho_max})
        if (margin) *v = f[k].empty() ? NAN : std::stod(f[k]), ++k;
    } catch (const std::exception&) {
      continue;
    }
    each(std::move(r));
  }
}

void append_row(RowColumns& c, const SweepRow& r, int joints) {
  const auto& o = r.outcome;
  c.index.push_back(r.index);
  c.seed.push_back(o.seed);
  c.status.push_back(o.status);
  c.reason.push_back(o.reason);
  c.diverged_time.push_back(o.diverged_time);
  c.wall_time.push_back(o.wall_time);
  c.lambda_star.push_back(o.lambda_star), c.resolution.push_back(o.resolution), c.rho_max.push_back(o.rho_max);
  const sim::Metrics m = metrics_of(o, joints);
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
  for (const auto& r : t.rows) append_row(c, r, t.joints);
  if (c.metrics.empty()) {  // no rows: the columns still one per metric
    const sim::Metrics m(t.joints);
    sim::for_each_metric(m, [&](const char*, int, bool, const char*, const double*) { c.metrics.emplace_back(); });
  }
  return c;
}

SweepRow row_of(const RowColumns& c, std::size_t k, int joints) {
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
  o.metrics = sim::Metrics(joints);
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
std::vector<sim::EnsembleStats> point_stats_of(const RowColumns& c, std::size_t seeds, int joints,
                                               std::vector<std::size_t>* firsts) {
  std::vector<sim::EnsembleStats> st;
  std::vector<sim::Member> members;
  auto point = [&](std::size_t k) { return seeds ? c.index[k] / seeds : c.index[k]; };
  firsts->clear();
  for (std::size_t k = 0; k <= c.size(); ++k) {  // a point's members are together
    if (k == c.size() || (!firsts->empty() && point(firsts->back()) != point(k))) {
      if (!members.empty()) st.push_back(sim::ensemble_stats(members, joints));
      members.clear();
      if (k == c.size()) break;
    }
    if (members.empty()) firsts->push_back(k);
    const SweepRow r = row_of(c, k, joints);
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
  auto st = point_stats_of(columns_of(t), t.seeds, t.joints, &firsts);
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
  if (head.seeds) y.points = point_stats_of(rows, head.seeds, head.joints, &firsts);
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
  write_lines_atomically(path, csv_header(t.paths, t.joints, t.margin) + "\n", t.rows.size(),
                         [&](std::size_t k) { return csv_line(t.rows[k], t.joints, t.margin); });
}

void write_table_csv(const std::string& path, const SweepTable& head, const RowColumns& rows) {
  write_lines_atomically(path, csv_header(head.paths, head.joints, head.margin) + "\n", rows.size(),
                         [&](std::size_t k) { return csv_line(row_of(rows, k, head.joints), head.joints, head.margin); });
}

namespace {

/// The swept values of the rows `rows` (positions in c) under g/values, on the dimensions `dims`:
/// numbers as doubles, anything else as strings.
void put_values(hid_t g, const std::vector<std::string>& paths, const RowColumns& c, const std::vector<std::size_t>& rows,
                const Dims& dims) {
  const std::size_t n = rows.size();
  const hid_t vg = check(H5Gcreate2(g, "values", H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT), "group values");
  for (std::size_t p = 0; p < paths.size(); ++p) {
    const auto& col = c.values.at(p);
    bool all_num = true;
    for (std::size_t i = 0; i < n && all_num; ++i) all_num = numeric(col[rows[i]]);
    const std::string what = "the value of " + paths[p];
    if (all_num) {
      std::vector<double> dv(n);
      for (std::size_t i = 0; i < n; ++i) dv[i] = std::strtod(col[rows[i]].c_str(), nullptr);
      const std::string unit = swept_unit(paths[p]);  // the swept key's unit, from the schema
      const std::string prose = io::key_unit(paths[p]);
      h5_put_doubles(vg, paths[p], dv, 0,
                  {unit.empty() ? nullptr : unit.c_str(), unit.empty() && !prose.empty() ? what + " (" + prose + ")" : what,
                   false},
                  dims);
    } else {
      std::vector<std::string> sv(n);
      for (std::size_t i = 0; i < n; ++i) sv[i] = col[rows[i]];
      h5_put_strings(vg, paths[p], sv, {nullptr, what, false}, dims);
    }
  }
  H5Gclose(vg);
}

/// The `joint` dimension (1..joints) under `parent`: made by the first table written there.
hid_t joint_dimension(hid_t parent, int joints) {
  if (H5Lexists(parent, "joint", H5P_DEFAULT) > 0) return check(H5Dopen2(parent, "joint", H5P_DEFAULT), "dataset joint");
  return io::h5_number_dimension(parent, "joint", static_cast<std::size_t>(joints), "joint number");
}

/// One dataset per metric, rows x joints for a per-joint one (on `dims`' row dimension and
/// joint), a scalar one rows, in the metrics' table order: cols[c] is metric c's (rows x width).
void put_metrics(hid_t g, const std::vector<std::vector<double>>& cols, const SweepTable& t, const Dims& dims,
                 const std::string& what, const std::string& nan_note) {
  std::size_t c = 0;
  const sim::Metrics shape(t.joints);
  sim::for_each_metric(shape, [&](const char* name, int width, bool per_joint, const char* arm_units, const double*) {
    const std::string units = sim::metric_unit(arm_units, t.e_unit, t.u_unit);
    h5_put_doubles(g, name, c < cols.size() ? cols[c] : std::vector<double>{}, per_joint ? static_cast<hsize_t>(width) : 0,
                {units.c_str(), what + name + " (docs/output.md; NaN " + nan_note + ")", true}, dims);
    ++c;
  });
}

/// /points: one row per grid point present in the rows, the statistics of its members, on the
/// dimension `point` (/points/point, the grid point's index).
void write_points(hid_t f, const SweepTable& t, const RowColumns& rows) {
  std::vector<std::size_t> firsts;
  const std::vector<sim::EnsembleStats> st = point_stats_of(rows, t.seeds, t.joints, &firsts);
  const std::size_t n = st.size();
  const hid_t g = check(H5Gcreate2(f, "points", H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT), "group points");
  h5_attr(g, "description",
          std::string("Seed-ensemble statistics, one row per grid point: P(diverged) over the completed and "
                      "diverged members with its Wilson 95 % score interval; quantiles (the dimension quantile: min, q05, "
                      "q50, q95, max; Hyndman-Fan type 7, numpy's default) of each metric over the completed members and of "
                      "the divergence time over all members (+inf: completed). NaN where no member enters."));
  std::vector<std::uint64_t> index(n), done(n), div(n), failed(n);
  std::vector<double> p(n), lo(n), hi(n);
  for (std::size_t i = 0; i < n; ++i) {
    index[i] = rows.index[firsts[i]] / t.seeds, done[i] = st[i].completed, div[i] = st[i].diverged, failed[i] = st[i].failed;
    p[i] = st[i].p_diverged, lo[i] = st[i].p_interval.lo, hi[i] = st[i].p_interval.hi;
    if (st[i].members() == 0) lo[i] = hi[i] = NAN;
  }
  Dims dims;
  dims.rows = h5_put_open(g, "point", H5T_STD_U64LE, H5T_NATIVE_UINT64, index.data(), n, 0,
                      {nullptr, "the grid point (/runs/point)", false}, {});
  io::h5_make_dimension(dims.rows, "point");
  dims.cols = joint_dimension(f, t.joints);
  const auto u64 = [&](const char* name, const std::vector<std::uint64_t>& v, const char* what) {
    h5_put(g, name, H5T_STD_U64LE, H5T_NATIVE_UINT64, v.data(), n, 0, {nullptr, what, false}, dims);
  };
  u64("completed", done, "members that completed");
  u64("diverged", div, "members that diverged");
  u64("failed", failed, "members that failed or timed out (not in the statistics)");
  h5_put_doubles(g, "p_diverged", p, 0, {"1", "diverged / (completed + diverged)", true}, dims);
  h5_put_doubles(g, "p_diverged_lo", lo, 0, {"1", "lower end of the Wilson 95 % score interval of P(diverged)", true}, dims);
  h5_put_doubles(g, "p_diverged_hi", hi, 0, {"1", "upper end of the Wilson 95 % score interval of P(diverged)", true}, dims);
  put_values(g, t.paths, rows, firsts, dims);
  // The quantiles, a dimension: /points/quantile (the levels) with quantile_name beside it; every
  // metric on (point, quantile[, joint]), the divergence time on (point, quantile).
  constexpr std::size_t nq = sim::kQuantileLevels.size();
  const hid_t quantile = h5_put_open(g, "quantile", H5T_IEEE_F64LE, H5T_NATIVE_DOUBLE, sim::kQuantileLevels.data(), nq, 0,
                                     {"1", "quantile level over the members (Hyndman-Fan type 7)", false}, {});
  io::h5_make_dimension(quantile, "quantile");
  const std::vector<std::string> qnames(sim::kQuantileNames.begin(), sim::kQuantileNames.end());
  h5_put_strings(g, "quantile_name", qnames, {nullptr, "the quantile's name", false}, {quantile, -1});
  const sim::Metrics shape(t.joints);
  sim::for_each_metric(shape, [&](const char* name, int width, bool per_joint, const char* arm_units, const double*) {
    const auto w = static_cast<std::size_t>(width);
    std::vector<double> v;  // point-major, then quantile, then joint
    v.reserve(n * nq * w);
    for (const auto& stat : st)
      for (std::size_t q = 0; q < nq; ++q)
        sim::for_each_metric(stat.quantile[q], [&](const char* other, int, bool, const char*, const double* x) {
          if (std::strcmp(other, name) == 0) v.insert(v.end(), x, x + w);
        });
    const std::string units = sim::metric_unit(arm_units, t.e_unit, t.u_unit);
    std::vector<hsize_t> extent{n, nq};
    if (per_joint) extent.push_back(w);
    io::h5_put_array(g, name, extent, v.data(),
                     {units.c_str(),
                      "quantiles over the completed members of the run metric " + std::string(name) +
                          " (docs/output.md; NaN where no member completed)",
                      true},
                     {dims.rows, quantile, dims.cols});
  });
  std::vector<double> td;
  td.reserve(n * nq);
  for (const auto& stat : st) td.insert(td.end(), stat.diverged_time.begin(), stat.diverged_time.end());
  io::h5_put_array(g, "diverged_time", {n, nq}, td.data(),
                   {"s", "quantiles of the divergence time over all members (+inf: the member completed)", true},
                   {dims.rows, quantile});
  H5Dclose(quantile);
  H5Dclose(dims.rows), H5Dclose(dims.cols);
  H5Gclose(g);
}

/// write_rows_h5 of the rows c.
void write_columns_h5(hid_t parent, const char* name, const SweepTable& t, const RowColumns& c) {
  const hid_t g = check(H5Gcreate2(parent, name, H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT), std::string("group ") + name);
  const std::size_t n = c.size();
  // The run dimension: <name>/run, each row's index in the grid (rows of a shard or of a merge
  // need not be 0..n-1); every dataset below the group (its own and values') is on it.
  Dims dims;
  dims.rows = h5_put_open(g, "run", H5T_STD_U64LE, H5T_NATIVE_UINT64, c.index.data(), n, 0,
                      {nullptr, "index of the run in the grid (the last axis varies fastest, docs/sweeps.md)", false}, {});
  io::h5_make_dimension(dims.rows, "run");
  dims.cols = joint_dimension(parent, t.joints);
  h5_put(g, "seed", H5T_STD_U64LE, H5T_NATIVE_UINT64, c.seed.data(), n, 0, {nullptr, "the run's noise seed", false}, dims);
  {
    std::vector<std::string> status(n);
    for (std::size_t i = 0; i < n; ++i) status[i] = run_status_name(c.status[i]);
    h5_put_strings(g, "status", status, {nullptr, "completed, diverged, failed or timed_out", false}, dims);
  }
  h5_put_strings(g, "reason", c.reason, {nullptr, "why the run diverged or failed (empty otherwise)", false}, dims);
  {
    std::vector<double> dt(n);
    for (std::size_t i = 0; i < n; ++i) dt[i] = c.status[i] == RunStatus::diverged ? c.diverged_time[i] : NAN;
    h5_put_doubles(g, "diverged_time", dt, 0, {"s", "when the run diverged (NaN unless diverged)", true}, dims);
  }
  put_metrics(g, c.metrics, t, dims, "run metric ", "for a run that failed or timed out");
  h5_put_doubles(g, "wall_time", c.wall_time, 0, {"s", "the run's wall-clock time", false}, dims);
  if (t.margin) {
    h5_put_doubles(g, "lambda_star", c.lambda_star, 0,
                   {"1/s", "the run's largest non-neutral Lyapunov exponent (racsim analyze; the margin is its negative)", true},
                   dims);
    h5_put_doubles(g, "resolution", c.resolution, 0, {"1/s", "the analysis window's resolution of lambda_star", true}, dims);
    h5_put_doubles(g, "rho_max", c.rho_max, 0, {"1", "the run's largest frozen-time spectral radius (racsim analyze)", true}, dims);
  }
  std::vector<std::size_t> all(n);
  for (std::size_t i = 0; i < n; ++i) all[i] = i;
  put_values(g, t.paths, c, all, dims);
  if (t.seeds) {
    std::vector<std::uint64_t> point(n), member(n);
    for (std::size_t i = 0; i < n; ++i) point[i] = c.index[i] / t.seeds, member[i] = c.index[i] % t.seeds;
    h5_put(g, "point", H5T_STD_U64LE, H5T_NATIVE_UINT64, point.data(), n, 0,
        {nullptr, "the grid point of the run (a row of /points)", false}, dims);
    h5_put(g, "member", H5T_STD_U64LE, H5T_NATIVE_UINT64, member.data(), n, 0,
        {nullptr, "the run's member of its point's seed ensemble: its seed is splitmix64(base + member)", false}, dims);
  }
  H5Dclose(dims.rows), H5Dclose(dims.cols);
  H5Gclose(g);
}

}  // namespace

void write_rows_h5(std::int64_t parent_id, const char* name, const SweepTable& t) {
  static_assert(sizeof(hid_t) == sizeof(std::int64_t), "hid_t is 64 bits (HDF5 >= 1.10)");
  write_columns_h5(static_cast<hid_t>(parent_id), name, t, columns_of(t));
}

void write_table_h5(const std::string& path, const SweepTable& t) { write_table_h5(path, t, columns_of(t)); }

void write_table_h5(const std::string& path, const SweepTable& t, const RowColumns& rows) {
  io::h5_init();
  io::AtomicFile out(path);
  const std::string& tmp = out.temp_path();
  const hid_t f = io::h5_create_private(tmp);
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
  h5_attr(f, "shard", t.shard);
  h5_attr(f, "rows", static_cast<std::uint64_t>(rows.size()));
  write_columns_h5(f, "runs", t, rows);
  // /points only over every member of every point: a shard's file has part of each point's members,
  // whose statistics would read as the point's (the merge of the shards writes them).
  if (t.seeds && rows.size() == t.total) write_points(f, t, rows);
  if (H5Fclose(f) < 0) io::h5_fail("close " + path);  // the metadata is written here
  out.commit();
}

SweepTable read_table_h5(const std::string& path, std::size_t max_runs, RowColumns* rows) {
  // Every object checked for class, rank, shape and range before it is read (io::H5Reader):
  // a shard may come from anywhere, and a forged one is bad input, never a crash.
  const io::H5Reader h(path);
  if (!h.has_attr("/", "kind"))
    throw InputError(path + ": not a racsim sweep summary" +
                     (h.has_attr("/", "racsim_version") ? std::string(" (it is the file of one racsim run)") : ""));
  SweepTable t;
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
  t.shard = h.attr_string("/", "shard", 64);
  const std::size_t n = h.attr_u64("/", "rows", 0, t.total);
  if (!h.has("/", "runs")) h.refuse("/runs", "missing (the group of the runs' rows)");
  for (auto [name, unit] : {std::pair{"max_abs_e", &t.e_unit}, std::pair{"max_abs_u", &t.u_unit}})
    if (h.has_attr(std::string("/runs/") + name, "units")) *unit = h.attr_string(std::string("/runs/") + name, "units", 64);
  const std::vector<std::uint64_t> index = h.u64s("/runs", h.has("/runs", "run") ? "run" : "index", n);  // "index" before the run dimension
  const std::vector<std::uint64_t> seed = h.u64s("/runs", "seed", n);
  const auto status = h.strings("/runs", "status", n), reason = h.strings("/runs", "reason", n);
  const auto dt = h.doubles("/runs", "diverged_time", n), wall = h.doubles("/runs", "wall_time", n);
  t.margin = h.has("/runs", "lambda_star");
  std::vector<double> ls, res, rho;
  if (t.margin) ls = h.doubles("/runs", "lambda_star", n), res = h.doubles("/runs", "resolution", n), rho = h.doubles("/runs", "rho_max", n);
  RowColumns& c = *rows;
  c = RowColumns{};
  const sim::Metrics shape(t.joints);
  sim::for_each_metric(shape, [&](const char* name, int width, bool per_joint, const char*, const double*) {
    const auto w = static_cast<std::size_t>(width);
    if (h.has("/runs", name)) c.metrics.push_back(h.doubles("/runs", name, n, per_joint ? w : 0));
    else c.metrics.emplace_back(n * w, NAN);  // a summary written before this metric existed (rms_u, int_e2, int_u2, hf_u)
  });
  for (const auto& p : t.paths) {
    if (h.dataset_class("/runs/values", p) == H5T_STRING) {
      c.values.push_back(h.strings("/runs/values", p, n));
    } else {
      std::vector<std::string> sv;
      sv.reserve(n);
      for (double x : h.doubles("/runs/values", p, n)) sv.push_back(format_number(x));
      c.values.push_back(std::move(sv));
    }
  }
  std::vector<bool> seen(t.total, false);
  for (std::size_t i = 0; i < n; ++i) {
    if (index[i] >= t.total)
      h.refuse("/runs/run", "row " + std::to_string(i) + " is run " + std::to_string(index[i]) + ", beyond total_runs " +
                                std::to_string(t.total));
    if (seen[index[i]]) h.refuse("/runs/run", "run " + std::to_string(index[i]) + " appears twice");
    seen[index[i]] = true;
    try {
      c.status.push_back(run_status_from_name(status[i]));
    } catch (const std::invalid_argument&) {
      h.refuse("/runs/status", "row " + std::to_string(i) + ": expected completed, diverged, failed or timed_out, found \"" +
                                   status[i].substr(0, 40) + "\"");
    }
    c.diverged_time.push_back(std::isnan(dt[i]) ? 0 : dt[i]);
  }
  c.index = index;
  c.seed = seed;
  c.reason = reason;
  c.wall_time = wall;
  if (t.margin) c.lambda_star = ls, c.resolution = res, c.rho_max = rho;
  else c.lambda_star.assign(n, NAN), c.resolution.assign(n, NAN), c.rho_max.assign(n, NAN);
  // Sorted by index (racsim writes them so; a file of another order is sorted here).
  if (!std::is_sorted(c.index.begin(), c.index.end())) {
    std::vector<std::size_t> order(n);
    for (std::size_t i = 0; i < n; ++i) order[i] = i;
    std::sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) { return c.index[a] < c.index[b]; });
    select_rows(c, order);
  }
  return t;
}

SweepTable read_table_h5(const std::string& path, std::size_t max_runs) {
  RowColumns c;
  SweepTable t = read_table_h5(path, max_runs, &c);
  t.rows.reserve(c.size());
  for (std::size_t k = 0; k < c.size(); ++k) t.rows.push_back(row_of(c, k, t.joints));
  return t;
}

}  // namespace racsim::sweep
