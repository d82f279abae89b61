#include "racsim/io/hdf5_writer.h"

#include "racsim/io/hdf5_util.h"
#include "racsim/io/output_file.h"

#include <hdf5.h>
#include <unistd.h>

#include <algorithm>
#include <cstdio>

#include "racsim/core/strings.h"
#include "racsim/core/version.h"
#include "racsim/io/input_file.h"
#include "racsim/io/scenario_yaml.h"
#include "racsim/sim/expect.h"
#include <stdexcept>

namespace racsim::io {

namespace {

void must(herr_t status, const char* what) {
  if (status < 0) h5_fail(what);
}
hid_t must_id(hid_t id, const char* what) { return h5_check(id, what); }

// The file's access properties: a metadata cache of a fixed 128 KB. By default HDF5 grows it
// (from 2 MB up to 32 MB) as the chunk indexes' B-tree nodes (2.6 KB on disk, some 20 KB in
// memory each, one per 64 chunks of a dataset) pile up in it: a run's memory grew by some 13
// bytes per row. Appending touches only the newest nodes and the datasets' headers (about 50
// entries, 60 KB for the default scenario's 20 datasets), so a small cache evicts (writes out)
// the old nodes at no cost in speed, and the memory they take stops growing at about 1 MB
// (docs/performance.md).
hid_t file_access() { return h5_fixed_cache_access(128 << 10); }

// A column label "x1 [kg*m^2]" or "link5.mcz [kg*m] (+ 1 regrouped)": its name (the label
// without " [unit]") and unit ("re1": no unit).
struct Label {
  std::string name, unit;
};
Label split_label(const std::string& l) {
  const auto open = l.find(" [");
  const auto close = open == std::string::npos ? open : l.find(']', open);
  if (close == std::string::npos) return {l, ""};
  return {l.substr(0, open) + l.substr(close + 1), l.substr(open + 2, close - open - 2)};
}
std::vector<std::string> column_names(const Channel& ch) {
  std::vector<std::string> names;
  for (const auto& l : ch.columns) names.push_back(split_label(l).name);
  return names;
}

// A channel's attributes: `units` (one parsable unit string) or, for columns in different
// units, `column_units` (one per column); `description` (prose); `columns` (their names).
void describe(hid_t ds, const Channel& ch) {
  if (!ch.unit.empty()) h5_attr(ds, "units", ch.unit);
  h5_attr(ds, "description", ch.description);
  h5_attr(ds, "long_name", ch.description);
  if (ch.columns.empty()) {
    if (ch.unit.empty()) throw std::logic_error("channel " + ch.path + " has no unit");
    return;
  }
  h5_attr(ds, "columns", column_names(ch));
  if (!ch.unit.empty()) return;
  std::vector<std::string> units;
  for (const auto& l : ch.columns) {
    units.push_back(split_label(l).unit);
    if (units.back().empty()) throw std::logic_error("channel " + ch.path + ": column " + l + " has no unit");
  }
  h5_attr(ds, "column_units", units);
}

}  // namespace

RunMetadata run_metadata(const sim::Scenario& s, const std::string& source) {
  RunMetadata m{version(), to_yaml(s), s.name, source, s.integrator.method, s.integrator.step, s.noise.seed, {},
                s.logging.compression == "deflate", s.expect, {}};
  if (!s.plant.urdf.empty()) m.plant_urdf = read_text_file(s.plant.urdf, kMaxUrdfBytes, "URDF file");
  return m;
}

Hdf5Writer::Hdf5Writer(std::string path, RunMetadata meta, std::size_t block_rows)
    : path_(std::move(path)), meta_(std::move(meta)), block_rows_(block_rows) {
  h5_init();  // errors are reported by exceptions
  out_ = std::make_unique<AtomicFile>(path_);  // fails now, before the run, if the folder refuses
}

const std::string& Hdf5Writer::temp_path() const { return out_->temp_path(); }

Hdf5Writer::~Hdf5Writer() {
  stop_io();
  close_all();
}  // out_ removes the temporary file unless end() committed it: no half-written output

void Hdf5Writer::stop_io() noexcept {
  if (!io_.joinable()) return;
  {
    std::lock_guard<std::mutex> lock(mu_);
    stop_ = true;
  }
  cv_.notify_all();
  io_.join();
}

void Hdf5Writer::close_all() noexcept {
  for (auto& c : cols_)
    if (c.dset >= 0) {
      H5Dclose(c.dset);
      c.dset = -1;
    }
  if (file_ >= 0) {
    H5Fclose(file_);
    file_ = -1;
  }
}

void Hdf5Writer::begin(const ChannelList& channels) {
  channels_ = channels;
  const hid_t fapl = file_access();
  file_ = h5_create_private(out_->temp_path(), fapl);
  H5Pclose(fapl);
  const hid_t lcpl = H5Pcreate(H5P_LINK_CREATE);
  H5Pset_create_intermediate_group(lcpl, 1);
  cols_.clear();
  cols_.reserve(channels_.size());
  // Only deflate's work is worth a second thread: an uncompressed block goes to the file as it
  // is in a few µs, while the thread, its arena and a second block are ~110 fresh pages, each
  // first touch of which costs 10-20 µs on the project's virtual machine (docs/performance.md).
  threaded_ = meta_.deflate;
  for (auto& b : blocks_) {
    b.data.clear();
    b.rows = 0;
  }
  for (const auto& ch : channels_) {
    Column col{&ch, -1};
    for (int k = 0; k < (threaded_ ? 2 : 1); ++k)
      blocks_[k].data.emplace_back(block_rows_ * static_cast<std::size_t>(ch.width));
    const int rank = ch.width == 1 ? 1 : 2;
    const hsize_t dims[2] = {0, static_cast<hsize_t>(ch.width)};
    const hsize_t maxd[2] = {H5S_UNLIMITED, static_cast<hsize_t>(ch.width)};
    const hsize_t chunk[2] = {static_cast<hsize_t>(block_rows_), static_cast<hsize_t>(ch.width)};
    const hid_t space = H5Screate_simple(rank, dims, maxd);
    const hid_t dcpl = H5Pcreate(H5P_DATASET_CREATE);
    H5Pset_chunk(dcpl, rank, chunk);
    if (meta_.deflate) {
      H5Pset_shuffle(dcpl);
      H5Pset_deflate(dcpl, 1);  // level 1: most of the size gain at the least time (docs/performance.md)
    }
    // No chunk cache: a block is one chunk, compressed and written by the I/O
    // thread as it arrives (a cache would defer the compression to close).
    const hid_t dapl = H5Pcreate(H5P_DATASET_ACCESS);
    H5Pset_chunk_cache(dapl, 0, 0, H5D_CHUNK_CACHE_W0_DEFAULT);
    col.dset = must_id(H5Dcreate2(file_, ch.path.c_str(), H5T_IEEE_F64LE, space, lcpl, dcpl, dapl), ch.path.c_str());
    H5Pclose(dapl);
    H5Pclose(dcpl);
    H5Sclose(space);
    describe(col.dset, ch);
    cols_.push_back(std::move(col));
  }
  H5Pclose(lcpl);
  attach_dimensions();
  // A full block is one whole chunk: uncompressed, its bytes are the chunk's and go to the file
  // as they are (H5Dwrite_chunk), past HDF5's selection and conversion machinery.
  direct_ = !meta_.deflate && H5Tequal(H5T_NATIVE_DOUBLE, H5T_IEEE_F64LE) > 0;
  written_ = extent_ = 0;
  filling_ = 0;
  pending_ = stop_ = false;
  if (threaded_) io_ = std::thread(&Hdf5Writer::io_loop, this);
}

// The netCDF-4 dimensions (docs/output.md, "Dimensions"): `time` (the dataset /time itself) on
// every series' rows; the columns of an unlabelled multi-column series (one per joint) on the
// root's `joint` (1..n); labelled columns on a string coordinate of their names in the series'
// group, `<name>_column`, which the later series of that group with the same labels share
// (x_bar, x_bar_2, x_true on x_bar_column).
void Hdf5Writer::attach_dimensions() {
  const auto time = std::find_if(cols_.begin(), cols_.end(), [](const Column& c) { return c.ch->path == "time"; });
  if (time == cols_.end()) throw std::logic_error("run without a time channel");
  h5_make_dimension(time->dset, "time");
  h5_attr(time->dset, "axis", std::string("T"));  // CF: the time axis (units s, from the run's start)
  h5_attr(time->dset, "standard_name", std::string("time"));
  struct Dim {
    std::string path;
    std::vector<std::string> names;
    hid_t ds;
  };
  std::vector<Dim> dims;
  DimensionLinks links;  // written at once below
  hid_t joint = -1;
  // The joint count: error/e's width (every plant logs one error per joint). Only an unlabelled
  // series of that width goes on `joint`; another unlabelled one gets numbered columns of its own.
  int joints = 0;
  for (const Column& c : cols_)
    if (c.ch->path == "error/e") joints = c.ch->width;
  auto dimension = [&](const std::string& path, std::vector<std::string> names, const std::string& long_name) {
    const std::string group = path.substr(0, path.rfind('/') + 1);
    for (const Dim& d : dims)
      if (d.names == names && d.path.compare(0, d.path.rfind('/') + 1, group) == 0) return d.ds;  // same group, labels
    dims.push_back({path, names, h5_string_dimension(file_, path, names, long_name)});
    return dims.back().ds;
  };
  try {
    for (const Column& c : cols_) {
      const Channel& ch = *c.ch;
      const int rank = ch.width == 1 ? 1 : 2;
      if (c.dset != time->dset) links.attach(c.dset, rank, time->dset, 0);
      if (ch.width == 1) continue;
      const auto slash = ch.path.rfind('/');
      const std::string group = slash == std::string::npos ? "" : ch.path.substr(0, slash + 1);
      const std::string leaf = ch.path.substr(group.size());
      if (ch.columns.empty() && ch.width == joints) {
        if (joint < 0) joint = h5_number_dimension(file_, "joint", static_cast<std::size_t>(joints), "joint number");
        links.attach(c.dset, rank, joint, 1);
      } else if (ch.columns.empty()) {  // not one per joint: numbered columns of its own
        std::vector<std::string> numbers;
        for (int j = 1; j <= ch.width; ++j) numbers.push_back(std::to_string(j));
        links.attach(c.dset, rank, dimension(group + leaf + "_column", numbers, "column of " + ch.path), 1);
      } else {
        links.attach(c.dset, rank, dimension(group + leaf + "_column", column_names(ch), "columns of " + ch.path), 1);
      }
    }
    links.write();
  } catch (...) {
    for (const Dim& d : dims) H5Dclose(d.ds);
    if (joint >= 0) H5Dclose(joint);
    throw;
  }
  for (const Dim& d : dims) H5Dclose(d.ds);
  if (joint >= 0) H5Dclose(joint);
}

void Hdf5Writer::row() {
  Block& b = blocks_[filling_];
  for (std::size_t i = 0; i < cols_.size(); ++i) {
    const std::size_t w = static_cast<std::size_t>(cols_[i].ch->width);
    double* dst = b.data[i].data() + b.rows * w;
    for (std::size_t j = 0; j < w; ++j) dst[j] = cols_[i].ch->data[j];
  }
  if (++b.rows == block_rows_) hand_off();
}

void Hdf5Writer::wait_idle() {
  std::unique_lock<std::mutex> lock(mu_);
  cv_.wait(lock, [this] { return !pending_; });
  if (io_error_) std::rethrow_exception(io_error_);
}

void Hdf5Writer::hand_off() {
  if (!threaded_) {
    write_block(blocks_[filling_]);
    return;
  }
  wait_idle();  // the other block is free again
  {
    std::lock_guard<std::mutex> lock(mu_);
    pending_ = true;
    filling_ = 1 - filling_;
  }
  cv_.notify_all();
}

void Hdf5Writer::io_loop() {
  H5Eset_auto2(H5E_DEFAULT, nullptr, nullptr);  // per thread in a thread-safe HDF5 build
  for (;;) {
    std::unique_lock<std::mutex> lock(mu_);
    cv_.wait(lock, [this] { return pending_ || stop_; });
    if (!pending_) return;  // stop with nothing left to write
    Block& b = blocks_[1 - filling_];
    lock.unlock();
    std::exception_ptr err;
    try {
      write_block(b);
    } catch (...) {
      err = std::current_exception();
    }
    lock.lock();
    if (err && !io_error_) io_error_ = err;
    pending_ = false;
    lock.unlock();
    cv_.notify_all();
  }
}

void Hdf5Writer::set_extent(std::size_t rows) {
  for (const Column& c : cols_) {
    const hsize_t dims[2] = {rows, static_cast<hsize_t>(c.ch->width)};
    must(H5Dset_extent(c.dset, dims), "extend dataset");
  }
  extent_ = rows;
}

void Hdf5Writer::write_block(Block& b) {
  if (b.rows == 0) return;
  // The datasets grow ahead of the rows, doubling (end() trims them to the rows written):
  // extending every dataset for every block was a third of the logging's cost.
  if (written_ + b.rows > extent_) set_extent(std::max(written_ + b.rows, 2 * extent_));
  for (std::size_t i = 0; i < cols_.size(); ++i) {
    const Column& c = cols_[i];
    const int rank = c.ch->width == 1 ? 1 : 2;
    const hsize_t w = static_cast<hsize_t>(c.ch->width);
    if (direct_ && b.rows == block_rows_) {
      const hsize_t offset[2] = {written_, 0};
      must(H5Dwrite_chunk(c.dset, H5P_DEFAULT, 0, offset, b.rows * w * sizeof(double), b.data[i].data()),
           "write rows");
      continue;
    }
    const hid_t fspace = H5Dget_space(c.dset);
    const hsize_t start[2] = {written_, 0};
    const hsize_t count[2] = {b.rows, w};
    must(H5Sselect_hyperslab(fspace, H5S_SELECT_SET, start, nullptr, count, nullptr), "select rows");
    const hid_t mspace = H5Screate_simple(rank, count, nullptr);
    const herr_t ok = H5Dwrite(c.dset, H5T_NATIVE_DOUBLE, mspace, fspace, H5P_DEFAULT, b.data[i].data());
    const std::string why = ok < 0 ? h5_system_error() : std::string();  // before the closes clear it
    H5Sclose(mspace);
    H5Sclose(fspace);
    if (ok < 0) h5_fail("write rows", why);
  }
  written_ += b.rows;
  b.rows = 0;
}

// /metrics: one variable per metric (CF), a per-joint one on the root's `joint` (made here for a
// plant of one joint, whose series have no joint axis), a whole-run one a scalar; its units those
// of error/e and input/u where it is in theirs.
void Hdf5Writer::write_metrics(const sim::Metrics& m) {
  const hid_t lcpl = H5Pcreate(H5P_LINK_CREATE);
  const hid_t g = must_id(H5Gcreate2(file_, "metrics", lcpl, H5P_DEFAULT, H5P_DEFAULT), "metrics group");
  H5Pclose(lcpl);
  std::string e_unit = "rad", u_unit = "N*m";
  for (const auto& c : channels_) {
    if (c.path == "error/e") e_unit = c.unit;
    if (c.path == "input/u") u_unit = c.unit;
  }
  hid_t joint = -1;
  const auto n = static_cast<hsize_t>(m.dof);
  if (H5Lexists(file_, "joint", H5P_DEFAULT) > 0) {
    joint = must_id(H5Dopen2(file_, "joint", H5P_DEFAULT), "open joint");
    const hid_t sp = H5Dget_space(joint);
    hsize_t len = 0;
    H5Sget_simple_extent_dims(sp, &len, nullptr);
    H5Sclose(sp);
    if (len != n) {  // not the metrics' joints (no plant logs so): a dimension of their own in /metrics
      H5Dclose(joint);
      joint = h5_number_dimension(g, "joint", n, "joint number");
    }
  } else {
    joint = h5_number_dimension(file_, "joint", n, "joint number");
  }
  try {
    sim::for_each_metric(m, [&](const char* name, int width, bool per_joint, const char* units, const double* v) {
      const std::string unit = sim::metric_unit(units, e_unit, u_unit);
      h5_put_array(g, name, per_joint ? std::vector<hsize_t>{static_cast<hsize_t>(width)} : std::vector<hsize_t>{}, v,
                   {unit.c_str(), sim::metric_long_name(name), false}, {joint});
    });
  } catch (...) {
    H5Dclose(joint), H5Gclose(g);
    throw;
  }
  H5Dclose(joint), H5Gclose(g);
}

void Hdf5Writer::end(const sim::RunResult& r) {
  // The last, partial block, then the I/O thread ends: HDF5 is ours again.
  if (blocks_[filling_].rows > 0) hand_off();
  wait_idle();
  stop_io();
  if (extent_ != written_) set_extent(written_);
  // Root: what produced the file and how it ended.
  h5_attr(file_, "Conventions", std::string(kCfConventions));
  h5_attr(file_, "racsim_version", meta_.version);
  h5_attr(file_, "scenario_name", meta_.scenario_name);
  h5_attr(file_, "scenario_source", meta_.source);
  h5_attr(file_, "scenario", meta_.scenario_yaml);
  h5_attr(file_, "overrides", join(meta_.overrides, "\n"));
  if (!meta_.plant_urdf.empty()) h5_attr(file_, "plant_urdf", meta_.plant_urdf);
  h5_attr(file_, "seed", meta_.seed);
  h5_attr(file_, "integrator", meta_.integrator);
  h5_attr(file_, "step", &meta_.step, 1);
  h5_attr(file_, "status", sim::status_name(r.status));
  if (meta_.expect) {  // the scenario's expect: outcome, as `racsim run` reports it (exit 3, --json)
    const auto fails = sim::check_expectations(*meta_.expect, r);
    h5_attr(file_, "expect_passed", static_cast<std::uint64_t>(fails.empty() ? 1 : 0));
    h5_attr(file_, "expect_failed", join(fails, "\n"));
  }
  h5_attr(file_, "end_time", &r.end_time, 1);
  if (r.status == sim::Status::diverged) {
    h5_attr(file_, "diverged_time", &r.diverged_time, 1);
    h5_attr(file_, "diverged_reason", r.reason);
  }
  h5_attr(file_, "rows", written_);
  h5_attr(file_, "steps", static_cast<std::uint64_t>(r.steps));
  h5_attr(file_, "samples", static_cast<std::uint64_t>(r.samples));
  write_metrics(r.metrics);
  for (auto& c : cols_) {
    const herr_t ok = H5Dclose(c.dset);
    c.dset = -1;
    must(ok, "close dataset");
  }
  const herr_t ok = H5Fclose(file_);  // writes the metadata: a full disk shows here
  file_ = -1;
  must(ok, "close file");
  out_->commit();
}

}  // namespace racsim::io
