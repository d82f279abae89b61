#pragma once
// HDF5 output of one run (SPEC 6; layout in docs/output.md).
//
// Every channel becomes a chunked, row-extensible dataset (rows x width, or
// rows for width 1) with "units" (or per-column "column_units") and
// "description" attributes, on netCDF-4 dimensions (time, joint, its named
// columns: HDF5 dimension scales, attached in begin()), uncompressed
// by default, shuffled and deflate-compressed with logging.compression:
// deflate (docs/performance.md: the cost per row of each). Rows are buffered
// and appended in blocks. Root attributes hold
// the resolved scenario (YAML), version, seed, integrator, status; /metrics
// holds the run metrics as attributes. `path` is the file to write (resolved by
// io::resolve_output); it is written under a temporary name in its folder,
// created by the constructor, and renamed when complete (io/output_file.h); if
// the writer is destroyed before end(), the temporary file is removed. A
// failure the system reports (disk full) is an OutputError.
//
// Threading: with deflate, row() fills one of two preallocated blocks; a full
// block is handed to an I/O thread that extends, compresses and writes it while
// the simulation fills the other. HDF5 is only ever called by one thread at a
// time: the caller's in begin() and end(), the I/O thread in between.
// Uncompressed, one block is written by the caller as it fills.

#include <condition_variable>
#include <cstdint>
#include <exception>
#include <memory>
#include <mutex>
#include <optional>
#include <string>
#include <thread>
#include <vector>

#include "racsim/sim/simulation.h"

namespace racsim::io {

class AtomicFile;

struct RunMetadata {
  std::string version;
  std::string scenario_yaml;  ///< the resolved scenario
  std::string scenario_name;
  std::string source;         ///< scenario file as given
  std::string integrator;
  double step = 0;
  std::uint64_t seed = 0;
  std::string plant_urdf;     ///< the URDF file's text, when the plant came from one (the file stands alone)
  bool deflate = false;       ///< logging.compression: deflate (shuffle + deflate level 1), else none
  /// The scenario's expect: section: end() checks it and stores the outcome (expect_passed,
  /// expect_failed) beside the status; none: no such attributes.
  std::optional<sim::ExpectConfig> expect;
  /// What the command line changed (--set PATH=VALUE, --seed N), in order; stored as the
  /// root attribute "overrides", one per line.
  std::vector<std::string> overrides;
};

/// The metadata of a run of the resolved scenario s read from `source`.
RunMetadata run_metadata(const sim::Scenario& s, const std::string& source);

class Hdf5Writer final : public sim::LogSink {
 public:
  Hdf5Writer(std::string path, RunMetadata meta, std::size_t block_rows = 512);
  ~Hdf5Writer() override;
  Hdf5Writer(const Hdf5Writer&) = delete;
  Hdf5Writer& operator=(const Hdf5Writer&) = delete;

  void begin(const ChannelList& channels) override;
  void row() override;
  void end(const sim::RunResult& result) override;

  /// The temporary file being written (its AtomicFile's).
  const std::string& temp_path() const;


 private:
  struct Column {
    const Channel* ch;
    long long dset = -1;
  };
  struct Block {
    std::vector<std::vector<double>> data;  // per column: block_rows x width
    std::size_t rows = 0;
  };
  void hand_off();            // caller: give the filled block to the I/O thread
  void wait_idle();           // caller: until the I/O thread has written its block
  void io_loop();             // I/O thread
  void write_block(Block& b); // I/O thread (or caller when no thread runs)
  void set_extent(std::size_t rows);  // every dataset's row count
  void attach_dimensions();           // begin(): the netCDF-4 dimensions of every dataset
  void write_metrics(const sim::Metrics& m);  // end(): /metrics, a variable per metric
  void stop_io() noexcept;
  void close_all() noexcept;

  std::string path_;
  std::unique_ptr<AtomicFile> out_;
  RunMetadata meta_;
  std::size_t block_rows_;
  ChannelList channels_;
  std::vector<Column> cols_;
  Block blocks_[2];
  int filling_ = 0;           // block the caller fills
  long long file_ = -1;
  std::size_t written_ = 0;   // rows in the file
  std::size_t extent_ = 0;    // rows the datasets have room for (>= written_ until end())
  bool direct_ = false;       // full blocks are written as raw chunks (no filter)
  bool threaded_ = false;     // an I/O thread writes (deflate); else the caller writes its one block

  std::thread io_;
  std::mutex mu_;
  std::condition_variable cv_;
  bool pending_ = false;      // the other block waits for the I/O thread
  bool stop_ = false;
  std::exception_ptr io_error_;
};

}  // namespace racsim::io
