// libFuzzer target for the reader of sweep summaries and shards (`racsim merge`, `sweep --resume`;
// docs/reliability.md). A real shard is written once; each input is a program of edits to a copy
// of it, made with HDF5's C API: an attribute or a dataset of the layout replaced by one of any
// class (integers signed or not, floats, variable or fixed strings), rank (0 to 2) and extent
// (0 to 255 per axis), with values from the input, or deleted. That is the space the reader must
// check (class, rank, shape, range) before it reads. The copy is then read as `merge` reads it
// and merged with the other shard: an InputError is the only outcome allowed besides a table;
// anything else (another exception, a crash, a sanitizer report, a leak, a hang) is a finding.
// (Random bytes as an HDF5 image would fuzz libhdf5's own parser of the file format instead.)
#include <hdf5.h>
#include <unistd.h>

#include <cstddef>
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <string>
#include <vector>

#include "racsim/core/error.h"
#include "racsim/io/hdf5_util.h"
#include "racsim/sweep/sweep.h"

namespace {

using racsim::sweep::SweepRow;
using racsim::sweep::SweepTable;

// A shard of a 4-run sweep of a 2-joint arm: rows 0 and 2 (1/2), and its other half (2/2).
SweepTable shard(int i) {
  SweepTable t;
  t.id = "fuzz", t.version = "0", t.scenario_yaml = "{}", t.source = "s.yaml", t.grid_text = "grid P=1,2,3,4\n";
  t.shard = std::to_string(i) + "/2";
  t.paths = {"controller.adaptation.P"};
  t.total = 4;
  for (std::size_t k = static_cast<std::size_t>(i - 1); k < 4; k += 2) {
    SweepRow r;
    r.index = k;
    r.values = {std::to_string(k + 1)};
    r.outcome.status = racsim::sweep::RunStatus::completed;
    r.outcome.metrics = racsim::sim::Metrics(2);
    r.outcome.seed = k;
    t.rows.push_back(r);
  }
  return t;
}

struct Files {
  std::string dir, first, second;
  Files() {
    dir = (std::filesystem::temp_directory_path() / ("racsim_shard_fuzz_" + std::to_string(::getpid()))).string();
    std::filesystem::create_directories(dir);
    first = dir + "/a.h5", second = dir + "/b.h5";
    racsim::sweep::write_table_h5(first, shard(1));
    racsim::sweep::write_table_h5(second, shard(2));
  }
};

// The objects an edit can target: (object path, attribute name) or (dataset path, "").
const std::pair<const char*, const char*> kTargets[] = {
    {"/", "kind"},           {"/", "racsim_version"},  {"/", "sweep_id"},     {"/", "scenario"},
    {"/", "scenario_source"}, {"/", "grid"},           {"/", "paths"},        {"/", "total_runs"},
    {"/", "seeds"},          {"/", "joints"},          {"/", "shard"},        {"/", "rows"},
    {"/runs/max_abs_e", "units"}, {"/runs/max_abs_u", "units"},
    {"/runs/run", ""},       {"/runs/seed", ""},       {"/runs/status", ""},  {"/runs/reason", ""},
    {"/runs/diverged_time", ""}, {"/runs/wall_time", ""}, {"/runs/max_abs_e", ""}, {"/runs/rms_e", ""},
    {"/runs/saturated", ""}, {"/runs/values/controller.adaptation.P", ""}, {"/runs/values", ""}, {"/runs", ""},
};

struct Input {
  const std::uint8_t* p;
  std::size_t n;
  std::uint8_t byte() { return n ? (--n, *p++) : 0; }
};

// One edit from the input: what, of which type, rank and extent, with which values.
void edit(hid_t f, Input& in) {
  const auto& [obj, attr] = kTargets[in.byte() % (sizeof kTargets / sizeof kTargets[0])];
  const int op = in.byte() % 4;  // 0: delete, else replace
  const bool is_attr = attr[0] != '\0';
  if (is_attr) {
    if (H5Aexists_by_name(f, obj, attr, H5P_DEFAULT) > 0) H5Adelete_by_name(f, obj, attr, H5P_DEFAULT);
  } else if (H5Lexists(f, obj, H5P_DEFAULT) > 0) {
    H5Ldelete(f, obj, H5P_DEFAULT);
  }
  if (op == 0) return;
  hid_t type = -1;
  bool strings = false;
  switch (in.byte() % 8) {
    case 0: type = H5Tcopy(H5T_NATIVE_UINT64); break;
    case 1: type = H5Tcopy(H5T_NATIVE_INT64); break;
    case 2: type = H5Tcopy(H5T_NATIVE_DOUBLE); break;
    case 3: type = H5Tcopy(H5T_NATIVE_UINT8); break;
    case 4: type = H5Tcopy(H5T_NATIVE_INT32); break;
    case 5: type = racsim::io::h5_vlen_string(), strings = true; break;
    case 6: type = H5Tcopy(H5T_C_S1), H5Tset_size(type, 1 + in.byte() % 16), strings = true; break;
    default: type = H5Tcopy(H5T_NATIVE_FLOAT); break;
  }
  const int rank = in.byte() % 3;
  hsize_t dims[2] = {in.byte(), in.byte()};
  for (int k = 0; k < rank; ++k) dims[k] %= 70;  // enough for 64 strings, 9 or 64 joints
  hsize_t count = 1;
  for (int k = 0; k < rank; ++k) count *= dims[k];
  const std::size_t size = H5Tget_size(type);
  const bool vlen = strings && H5Tis_variable_str(type) > 0;
  std::vector<std::uint8_t> raw(vlen ? 0 : count * size);
  std::vector<const char*> ptrs(count);
  if (vlen) {
    static const char* const kWords[] = {"racsim sweep", "fuzz", "completed", "diverged", "controller.adaptation.P",
                                         "/runs/seed", "..", "", "rad", "1/2", "timed_out", "x/y"};
    for (std::size_t k = 0; k < count; ++k) ptrs[k] = kWords[in.byte() % (sizeof kWords / sizeof kWords[0])];
  } else {
    for (auto& b : raw) b = in.byte();
  }
  const void* data = vlen ? static_cast<const void*>(ptrs.data()) : raw.data();
  const hid_t sp = rank == 0 ? H5Screate(H5S_SCALAR) : H5Screate_simple(rank, dims, nullptr);
  if (is_attr) {
    const hid_t a = H5Acreate_by_name(f, obj, attr, type, sp, H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT);
    if (a >= 0) H5Awrite(a, type, data), H5Aclose(a);
  } else if (op == 3) {  // a group where a dataset was (or the reverse)
    const hid_t g = H5Gcreate2(f, obj, H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT);
    if (g >= 0) H5Gclose(g);
  } else {
    const hid_t d = H5Dcreate2(f, obj, type, sp, H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT);
    if (d >= 0) H5Dwrite(d, type, H5S_ALL, H5S_ALL, H5P_DEFAULT, data), H5Dclose(d);
  }
  H5Sclose(sp), H5Tclose(type);
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  static const Files files;
  racsim::io::h5_init();
  const std::string forged = files.dir + "/forged.h5";
  std::filesystem::copy_file(files.first, forged, std::filesystem::copy_options::overwrite_existing);
  {
    const hid_t f = H5Fopen(forged.c_str(), H5F_ACC_RDWR, H5P_DEFAULT);
    if (f < 0) return 0;
    Input in{data, size};
    for (int k = 0; k < 8 && in.n > 0; ++k) edit(f, in);
    H5Fclose(f);
  }
  try {
    std::vector<SweepTable> tables{racsim::sweep::read_table_h5(forged), racsim::sweep::read_table_h5(files.second)};
    std::vector<std::size_t> missing;
    (void)racsim::sweep::merge_tables(tables, &missing);
  } catch (const racsim::InputError&) {
  }
  return 0;
}
