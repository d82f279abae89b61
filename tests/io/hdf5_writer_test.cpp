// HDF5 round trip through the HDF5 API: datasets, shapes, units, attributes;
// a diverged run is a complete file; a failed run leaves no file.
#include <gtest/gtest.h>
#include <hdf5.h>
#include <hdf5_hl.h>
#include <unistd.h>

#include <cstring>
#include <filesystem>
#include <map>

#include "racsim/io/hdf5_writer.h"
#include "racsim/io/scenario_yaml.h"
#include "racsim/sim/run_size.h"

namespace racsim::io {
namespace {

namespace fs = std::filesystem;

struct TempDir {
  fs::path p = fs::temp_directory_path() / ("racsim_h5_" + std::to_string(::getpid()));
  TempDir() { fs::create_directories(p); }
  ~TempDir() { fs::remove_all(p); }
};

std::string read_string_attr(hid_t obj, const char* name) {
  const hid_t a = H5Aopen(obj, name, H5P_DEFAULT);
  EXPECT_GE(a, 0) << name;
  const hid_t t = H5Aget_type(a);
  char* s = nullptr;
  H5Aread(a, t, &s);
  std::string out = s ? s : "";
  H5free_memory(s);
  H5Tclose(t);
  H5Aclose(a);
  return out;
}

std::uint64_t read_u64_attr(hid_t obj, const char* name) {
  std::uint64_t v = 0;
  const hid_t a = H5Aopen(obj, name, H5P_DEFAULT);
  EXPECT_GE(a, 0) << name;
  H5Aread(a, H5T_NATIVE_UINT64, &v);
  H5Aclose(a);
  return v;
}

std::vector<double> read_double_attr(hid_t obj, const char* name) {
  const hid_t a = H5Aopen(obj, name, H5P_DEFAULT);
  const hid_t sp = H5Aget_space(a);
  const hssize_t n = H5Sget_simple_extent_npoints(sp);
  std::vector<double> v(static_cast<std::size_t>(n));
  H5Aread(a, H5T_NATIVE_DOUBLE, v.data());
  H5Sclose(sp);
  H5Aclose(a);
  return v;
}

std::vector<double> read_doubles(hid_t loc, const char* path) {
  const hid_t d = H5Dopen2(loc, path, H5P_DEFAULT);
  EXPECT_GE(d, 0) << path;
  const hid_t sp = H5Dget_space(d);
  std::vector<double> v(static_cast<std::size_t>(H5Sget_simple_extent_npoints(sp)));
  H5Dread(d, H5T_NATIVE_DOUBLE, H5S_ALL, H5S_ALL, H5P_DEFAULT, v.data());
  H5Sclose(sp);
  H5Dclose(d);
  return v;
}

std::vector<hsize_t> dims(hid_t f, const char* path) {
  const hid_t d = H5Dopen2(f, path, H5P_DEFAULT);
  EXPECT_GE(d, 0) << path;
  const hid_t sp = H5Dget_space(d);
  std::vector<hsize_t> out(static_cast<std::size_t>(H5Sget_simple_extent_ndims(sp)));
  H5Sget_simple_extent_dims(sp, out.data(), nullptr);
  H5Sclose(sp);
  H5Dclose(d);
  return out;
}

sim::RunResult run_to(const std::string& yaml, const std::string& out, std::size_t block = 64) {
  const auto s = load_scenario_text(yaml, "test.yaml");
  RunMetadata meta{"test-version", to_yaml(s), s.name, "test.yaml", s.integrator.method, s.integrator.step, s.noise.seed, {},
                   s.logging.compression == "deflate", s.expect, {"--set duration=1"}};
  Hdf5Writer w(out, meta, block);
  return sim::simulate(s, &w);
}

TEST(Hdf5Writer, RoundTripThroughTheHdf5Api) {
  TempDir tmp;
  const std::string out = (tmp.p / "run.h5").string();
  // 1.001 s at 2 ms logging: 501 rows, written in blocks of 64 (not a multiple).
  const auto r = run_to("name: rt\nduration: 1\nnoise: {q: 1e-4, seed: 9}\n", out);
  ASSERT_TRUE(fs::exists(out));
  EXPECT_EQ(std::distance(fs::directory_iterator(tmp.p), fs::directory_iterator()), 1);  // no temporary file left
  H5Eset_auto2(H5E_DEFAULT, nullptr, nullptr);
  const hid_t f = H5Fopen(out.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT);
  ASSERT_GE(f, 0);
  EXPECT_EQ(dims(f, "time"), std::vector<hsize_t>{501});
  for (const char* p : {"plant/q", "plant/qd", "reference/r", "error/e", "input/u", "input/feedforward", "input/feedback"})
    EXPECT_EQ(dims(f, p), (std::vector<hsize_t>{501, 2})) << p;
  EXPECT_EQ(dims(f, "controller/feedforward/x_bar"), (std::vector<hsize_t>{501, 7}));
  EXPECT_EQ(dims(f, "plant/x"), (std::vector<hsize_t>{501, 7}));
  // Units and descriptions.
  const hid_t q = H5Dopen2(f, "plant/q", H5P_DEFAULT);
  EXPECT_EQ(read_string_attr(q, "units"), "rad");
  EXPECT_FALSE(read_string_attr(q, "description").empty());
  // netCDF-4 dimensions: time on the rows, the joints on the columns (tests/python check every dataset).
  const hid_t time = H5Dopen2(f, "time", H5P_DEFAULT), joint = H5Dopen2(f, "joint", H5P_DEFAULT);
  EXPECT_GT(H5DSis_scale(time), 0);
  EXPECT_GT(H5DSis_attached(q, time, 0), 0);
  EXPECT_GT(H5DSis_attached(q, joint, 1), 0);
  EXPECT_EQ(H5DSis_attached(q, time, 1), 0);
  H5Dclose(time), H5Dclose(joint);
  H5Dclose(q);
  // Time values: exactly k · 2 ms.
  const hid_t td = H5Dopen2(f, "time", H5P_DEFAULT);
  std::vector<double> t(501);
  H5Dread(td, H5T_NATIVE_DOUBLE, H5S_ALL, H5S_ALL, H5P_DEFAULT, t.data());
  H5Dclose(td);
  for (int k = 0; k <= 500; ++k) EXPECT_DOUBLE_EQ(t[k], k * 0.0005 * 4);
  // Root attributes.
  EXPECT_EQ(read_string_attr(f, "status"), "completed");
  EXPECT_EQ(read_string_attr(f, "racsim_version"), "test-version");
  EXPECT_EQ(read_string_attr(f, "integrator"), "rk45");
  EXPECT_EQ(read_string_attr(f, "overrides"), "--set duration=1");
  EXPECT_NE(read_string_attr(f, "scenario").find("seed: 9"), std::string::npos);
  EXPECT_EQ(read_double_attr(f, "step"), std::vector<double>{0.0005});
  EXPECT_EQ(read_u64_attr(f, "steps"), 2000u);  // 1 s at 0.5 ms
  // Metrics equal the run's: variables (CF), a per-joint one on the joint dimension, a whole-run
  // one a scalar, each with its units.
  const hid_t g = H5Gopen2(f, "metrics", H5P_DEFAULT);
  EXPECT_EQ(read_doubles(g, "max_abs_e"), (std::vector<double>{r.metrics.max_abs_e(0), r.metrics.max_abs_e(1)}));
  EXPECT_EQ(read_doubles(g, "peak_xbar_norm"), std::vector<double>{r.metrics.peak_xbar_norm});
  EXPECT_EQ(dims(g, "max_abs_e"), std::vector<hsize_t>{2});
  EXPECT_EQ(dims(g, "peak_xbar_norm"), std::vector<hsize_t>{});
  const hid_t e = H5Dopen2(g, "max_abs_e", H5P_DEFAULT), d = H5Dopen2(g, "drift", H5P_DEFAULT);
  const hid_t jd = H5Dopen2(f, "joint", H5P_DEFAULT);
  EXPECT_GT(H5DSis_attached(e, jd, 0), 0);
  EXPECT_EQ(read_string_attr(e, "units"), "rad");
  EXPECT_EQ(read_string_attr(d, "units"), "1/s");
  EXPECT_FALSE(read_string_attr(e, "long_name").empty());
  EXPECT_EQ(H5Aexists(g, "max_abs_e"), 0);  // no longer an attribute of the group
  H5Dclose(jd), H5Dclose(e), H5Dclose(d);
  H5Gclose(g);
  H5Fclose(f);
}

// Every dataset of a file: its path, its filters (by id), its values.
struct Contents {
  std::map<std::string, std::vector<int>> filters;
  std::map<std::string, std::vector<double>> values;
};

Contents contents(const std::string& path) {
  Contents c;
  const hid_t f = H5Fopen(path.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT);
  EXPECT_GE(f, 0) << path;
  H5Ovisit(
      f, H5_INDEX_NAME, H5_ITER_NATIVE,
      [](hid_t root, const char* name, const H5O_info_t* info, void* data) -> herr_t {
        if (info->type != H5O_TYPE_DATASET) return 0;
        auto& c = *static_cast<Contents*>(data);
        const hid_t d = H5Dopen2(root, name, H5P_DEFAULT);
        if (H5DSis_scale(d) > 0 && std::string(name) != "time") {  // a coordinate (joint, x_bar_column), not a series
          H5Dclose(d);
          return 0;
        }
        const hid_t dcpl = H5Dget_create_plist(d);
        for (int k = 0; k < H5Pget_nfilters(dcpl); ++k) {
          unsigned flags = 0;
          std::size_t n = 0;
          c.filters[name].push_back(static_cast<int>(H5Pget_filter2(dcpl, static_cast<unsigned>(k), &flags, &n, nullptr, 0, nullptr, nullptr)));
        }
        c.filters[name];  // listed with no filter too
        const hid_t sp = H5Dget_space(d);
        std::vector<double> v(static_cast<std::size_t>(H5Sget_simple_extent_npoints(sp)));
        H5Dread(d, H5T_NATIVE_DOUBLE, H5S_ALL, H5S_ALL, H5P_DEFAULT, v.data());
        c.values[name] = std::move(v);
        H5Sclose(sp);
        H5Pclose(dcpl);
        H5Dclose(d);
        return 0;
      },
      &c);
  H5Fclose(f);
  return c;
}

TEST(Hdf5Writer, CompressedAndUncompressedFilesHoldTheSameValues) {
  TempDir tmp;
  const std::string plain = (tmp.p / "plain.h5").string(), packed = (tmp.p / "packed.h5").string();
  // 501 rows in blocks of 64: seven whole blocks (raw chunks when uncompressed) and a partial one.
  const std::string yaml = "name: c\nduration: 1\nnoise: {q: 1e-4, seed: 4}\n";
  run_to(yaml, plain);
  run_to(yaml + "logging: {compression: deflate}\n", packed);
  H5Eset_auto2(H5E_DEFAULT, nullptr, nullptr);
  const Contents a = contents(plain), b = contents(packed);
  ASSERT_GT(a.values.size(), 10u);
  ASSERT_EQ(a.values.size(), b.values.size());
  for (const auto& [name, v] : a.values) {
    ASSERT_EQ(b.values.count(name), 1u) << name;
    EXPECT_EQ(v.size(), b.values.at(name).size()) << name;
    EXPECT_EQ(0, std::memcmp(v.data(), b.values.at(name).data(), v.size() * sizeof(double))) << name;  // bit for bit
    EXPECT_TRUE(a.filters.at(name).empty()) << name;
    if (name.rfind("metrics/", 0) == 0)  // a run's few numbers, not a series: never compressed
      EXPECT_TRUE(b.filters.at(name).empty()) << name;
    else
      EXPECT_EQ(b.filters.at(name), (std::vector<int>{H5Z_FILTER_SHUFFLE, H5Z_FILTER_DEFLATE})) << name;
  }
  EXPECT_EQ(a.values.at("time").size(), 501u);
  EXPECT_LT(fs::file_size(packed), fs::file_size(plain));
}

// A file longer than the datasets' first extents (they grow by doubling) ends at the rows written,
// each row in its place.
TEST(Hdf5Writer, DatasetsEndAtTheRowsWrittenInOrder) {
  TempDir tmp;
  const std::string out = (tmp.p / "long.h5").string();
  run_to("name: l\nduration: 3\n", out, 128);  // 1501 rows: 11 whole blocks of 128, then 93
  H5Eset_auto2(H5E_DEFAULT, nullptr, nullptr);
  const Contents c = contents(out);
  const auto& t = c.values.at("time");
  ASSERT_EQ(t.size(), 1501u);
  for (std::size_t k = 0; k < t.size(); ++k) ASSERT_DOUBLE_EQ(t[k], static_cast<double>(k) * 0.002) << k;
  EXPECT_EQ(c.values.at("plant/q").size(), 2 * 1501u);
}

TEST(Hdf5Writer, DivergedRunIsACompleteFile) {
  TempDir tmp;
  const std::string out = (tmp.p / "div.h5").string();
  const auto r = run_to("name: d\ntrajectory:\n  - cos: [{b: 1, omega: 5}]\n  - cos: [{b: 1, omega: 3}]\n"
                        "controller: {adaptation: {P: 1e6}}\n",
                        out);
  ASSERT_EQ(r.status, sim::Status::diverged);
  H5Eset_auto2(H5E_DEFAULT, nullptr, nullptr);
  const hid_t f = H5Fopen(out.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT);
  ASSERT_GE(f, 0);
  EXPECT_EQ(read_string_attr(f, "status"), "diverged");
  EXPECT_FALSE(read_string_attr(f, "diverged_reason").empty());
  EXPECT_EQ(read_double_attr(f, "diverged_time"), std::vector<double>{r.diverged_time});
  const auto n = dims(f, "time")[0];
  EXPECT_EQ(dims(f, "input/u"), (std::vector<hsize_t>{n, 2}));
  H5Fclose(f);
}

TEST(Hdf5Writer, AbandonedWriterLeavesNoFile) {
  TempDir tmp;
  const std::string out = (tmp.p / "gone.h5").string();
  {
    RunMetadata meta{"v", "", "x", "x", "rk45", 0.0005, 1, {}, false, {}, {}};
    Hdf5Writer w(out, meta);
    ChannelList c;
    double v = 1;
    c.push_back({"time", "s", "", 1, &v, {}});
    w.begin(c);
    w.row();
    EXPECT_TRUE(fs::exists(w.temp_path()));
  }  // destroyed before end(): e.g. an exception during the run
  EXPECT_TRUE(fs::is_empty(tmp.p));
}

// racsim check's size estimate against the file a run writes: the same rows, and as many
// values per row as the file's time series hold.
TEST(Hdf5Writer, TheSizeEstimateIsWhatTheRunWrites) {
  TempDir tmp;
  for (const char* yaml : {"name: a\nduration: 1.5\nlogging: {period: 0.004}\n",
                           "name: b\nduration: 0.7\ncontroller: {scheme: pd}\n"}) {
    const std::string out = (tmp.p / "size.h5").string();
    const auto s = load_scenario_text(yaml, "test.yaml");
    const sim::RunSize z = sim::estimate_run_size(s);
    run_to(yaml, out);
    const hid_t f = H5Fopen(out.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT);
    ASSERT_GE(f, 0);
    const std::uint64_t rows = read_u64_attr(f, "rows");
    struct Count {
      std::uint64_t rows;
      hsize_t columns = 0;
    } count{rows};
    H5Ovisit(f, H5_INDEX_NAME, H5_ITER_NATIVE,
             [](hid_t obj, const char* name, const H5O_info_t* info, void* data) -> herr_t {
               auto* c = static_cast<Count*>(data);
               if (info->type != H5O_TYPE_DATASET) return 0;
               const hid_t d = H5Dopen2(obj, name, H5P_DEFAULT);
               const hid_t sp = H5Dget_space(d);
               hsize_t dd[2] = {0, 1};
               const int rank = H5Sget_simple_extent_dims(sp, dd, nullptr);
               if (dd[0] == c->rows) c->columns += rank == 2 ? dd[1] : 1;
               H5Sclose(sp);
               H5Dclose(d);
               return 0;
             },
             &count);
    H5Fclose(f);
    EXPECT_EQ(z.rows, static_cast<double>(rows)) << yaml;
    EXPECT_EQ(z.columns, static_cast<int>(count.columns)) << yaml;
    EXPECT_EQ(z.steps, std::round(s.duration / s.integrator.step)) << yaml;
  }
}

// The scenario's expect: outcome is in the file, as racsim run reports it; none without one.
TEST(Hdf5Writer, TheExpectationsOutcomeIsInTheFile) {
  TempDir tmp;
  struct Case {
    const char* yaml;
    std::uint64_t passed;
    const char* failed;  // a fragment, or "" for none
  };
  for (const Case& c : {Case{"duration: 0.2\nexpect: {status: completed, max_abs_e: {below: 1e-12}}\n", 0,
                             "expect.max_abs_e.below: joint 1 measured"},
                        Case{"duration: 0.2\nexpect: {status: completed}\n", 1, ""}}) {
    const std::string out = (tmp.p / "e.h5").string();
    run_to(c.yaml, out);
    const hid_t f = H5Fopen(out.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT);
    ASSERT_GE(f, 0);
    EXPECT_EQ(read_u64_attr(f, "expect_passed"), c.passed) << c.yaml;
    const std::string failed = read_string_attr(f, "expect_failed");
    if (*c.failed) EXPECT_NE(failed.find(c.failed), std::string::npos) << failed;
    else EXPECT_EQ(failed, "");
    H5Fclose(f);
  }
  const std::string out = (tmp.p / "none.h5").string();
  run_to("duration: 0.2\n", out);
  const hid_t f = H5Fopen(out.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT);
  EXPECT_EQ(H5Aexists(f, "expect_passed"), 0);
  H5Fclose(f);
}

}  // namespace
}  // namespace racsim::io
