#pragma once
// HDF5 output of one run (SPEC 6; layout in docs/output.md).
//
// Every channel becomes a chunked, deflate-compressed, row-extensible dataset
// (rows x width, or rows for width 1) with "units" and "description"
// attributes. Rows are buffered and appended in blocks. Root attributes hold
// the resolved scenario (YAML), version, seed, integrator, status; /metrics
// holds the run metrics as attributes. The file is written under a temporary
// name in the target folder and renamed when complete; if the writer is
// destroyed before end(), the temporary file is removed.

#include <cstdint>
#include <string>
#include <vector>

#include "racsim/sim/simulation.h"

namespace racsim::io {

struct RunMetadata {
  std::string version;
  std::string scenario_yaml;  ///< the resolved scenario
  std::string scenario_name;
  std::string source;         ///< scenario file as given
  std::string integrator;
  double step = 0;
  std::uint64_t seed = 0;
};

class Hdf5Writer final : public sim::LogSink {
 public:
  Hdf5Writer(std::string path, RunMetadata meta, std::size_t block_rows = 2048);
  ~Hdf5Writer() override;
  Hdf5Writer(const Hdf5Writer&) = delete;
  Hdf5Writer& operator=(const Hdf5Writer&) = delete;

  void begin(const ChannelList& channels) override;
  void row() override;
  void end(const sim::RunResult& result) override;

  const std::string& temp_path() const { return tmp_; }

 private:
  struct Column {
    const Channel* ch;
    long long dset = -1;
    std::vector<double> buf;  // block_rows x width
  };
  void flush();
  void close_all() noexcept;

  std::string path_, tmp_;
  RunMetadata meta_;
  std::size_t block_rows_;
  ChannelList channels_;
  std::vector<Column> cols_;
  long long file_ = -1;
  std::size_t buffered_ = 0, written_ = 0;
  bool committed_ = false;
};

}  // namespace racsim::io
