#pragma once
// A sweep: one scenario, a grid of overrides, every run a full racsim run
// (summary only, or each run's HDF5 kept), with its own derived seed.

#include <cstdint>
#include <string>
#include <vector>

#include <functional>
#include <memory>

#include "racsim/sim/ensemble.h"
#include "racsim/sim/run_size.h"
#include "racsim/sim/scenario.h"
#include "racsim/sweep/grid.h"
#include "racsim/sweep/pool.h"

namespace racsim::sweep {

struct SweepSpec {
  std::string scenario_text;       ///< the scenario as read (file or embedded)
  std::string source;              ///< where it came from, for messages
  std::vector<std::string> sets;   ///< fixed --set overrides, before the grid's
  Grid grid{{}};
  std::uint64_t base_seed = 1;     ///< runs get derived_seed(base_seed, i) unless the grid sweeps noise.seed
  /// A seed ensemble at every grid point (0: none). Run i is member i mod seeds of point
  /// i / seeds, and member k gets derived_seed(base_seed, k) at every point (the same N noise
  /// realizations everywhere: points differ only in their values), as `racsim run --seeds`.
  std::size_t seeds = 0;
  std::string keep_runs_dir;       ///< write run_<i>.h5 there ("" = summary only)
  sim::RunLimits limits;           ///< every run's (the logged bytes count only with keep_runs_dir)
  /// Every run also analysed (racsim analyze with its defaults, along the run's noise-free
  /// nominal): its λ*, resolution and frozen ρ max become columns (RunOutcome), at about 26 times
  /// a run's cost.
  bool margin = false;
};

/// Runs of the sweep: the grid's points times the seeds (1 without an ensemble).
std::size_t run_count(const SweepSpec& spec);
/// The grid point of run i.
std::size_t point_of(const SweepSpec& spec, std::size_t i);
/// Run i's noise seed when the sweep sets it (not when the grid sweeps noise.seed: 0 then).
std::uint64_t seed_of(const SweepSpec& spec, std::size_t i);

/// Run i's scenario, loaded and resolved (throws InputError).
sim::Scenario scenario_of(const SweepSpec& spec, std::size_t i);
/// Every run of `indices` loads: an InputError names the run and its values.
/// Returns, for the runs whose integrator step is too coarse for their plant
/// (sim::stiffness_warning), one line naming how many and the first; else empty.
/// `threads` threads load the points (the result is the same for any number).
std::string validate(const SweepSpec& spec, const RunList& indices, int threads = 1);
/// Runs point i in this process (the pool calls it in a child).
RunOutcome run_point(const SweepSpec& spec, std::size_t i);
/// Runs a resolved scenario in this process, summary only.
RunOutcome run_scenario(const sim::Scenario& s);
/// Identifies the sweep: a hash of the scenario text, the --set overrides,
/// the grid and the seed. Shards of one sweep share it.
std::string sweep_id(const SweepSpec& spec);

/// One row of the summary.
struct SweepRow {
  std::size_t index = 0;
  std::vector<std::string> values;  ///< per axis
  RunOutcome outcome;
};

/// The summary of a sweep (or of one shard of it).
struct SweepTable {
  std::string id, version, scenario_yaml, source, grid_text, shard = "1/1";
  std::vector<std::string> paths;  ///< the swept keys
  int joints = 2;                  ///< of the plant: the per-joint metrics' width
  bool contact = false;            ///< the contact metrics are columns too (a plant with an environment)
  std::string e_unit = "rad", u_unit = "N*m";  ///< the plant's errors' and inputs' (metric units)
  std::size_t total = 0;           ///< runs in the whole sweep
  std::size_t seeds = 0;           ///< members per grid point (0: no ensemble); run i is of point i / seeds
  bool margin = false;             ///< the rows carry their analysis (lambda_star, resolution, rho_max)
  std::vector<SweepRow> rows;      ///< sorted by index
  /// Its metrics' shape (sim/metrics.h).
  sim::MetricShape shape() const { return {joints, contact}; }
};

/// A table's rows as columns, the form of the summary's datasets: about 250 bytes a row for two
/// joints and three swept keys, where a SweepRow takes some 800 (its metrics have room for
/// kMaxJoints), so that a merge of 10^6 rows fits in well under 1 GiB (docs/scale.md).
struct RowColumns {
  std::vector<std::uint64_t> index, seed;
  std::vector<RunStatus> status;
  std::vector<std::string> reason;
  std::vector<double> diverged_time;                  ///< as the row's outcome has it
  std::vector<double> wall_time, lambda_star, resolution, rho_max;
  std::vector<std::vector<double>> metrics;           ///< per metric in table order, rows x width (NaN: failed)
  std::vector<std::vector<std::string>> values;       ///< per swept key
  std::size_t size() const { return index.size(); }
};
/// The rows of t as columns (t.joints wide), and back.
RowColumns columns_of(const SweepTable& t);
/// Appends one row (its metrics `joints` wide), or all the rows of `from` (which is left empty).
void append_row(RowColumns& c, const SweepRow& r, sim::MetricShape shape);
void append_rows(RowColumns& c, RowColumns&& from);
SweepRow row_of(const RowColumns& c, std::size_t k, sim::MetricShape shape);
/// Keeps the rows at the positions `order`, in that order (one column copied at a time).
void select_rows(RowColumns& c, const std::vector<std::size_t>& order);

/// The rows of t as the column datasets of a new group `name` under the HDF5 object `parent`
/// (an hid_t): the layout of a sweep summary's /runs (docs/sweeps.md).
void write_rows_h5(std::int64_t parent, const char* name, const SweepTable& t);

/// Row r's grid point.
inline std::size_t point_of(const SweepTable& t, const SweepRow& r) { return t.seeds ? r.index / t.seeds : r.index; }

/// The ensemble statistics of every grid point with rows in t (in index order); first_rows
/// gets each point's first row (its values).
std::vector<sim::EnsembleStats> point_stats(const SweepTable& t, std::vector<const SweepRow*>* first_rows = nullptr);

/// What a table's summary line states: its rows, by status (completed, diverged, failed,
/// timed_out), and with seeds each point's statistics.
struct Tally {
  std::size_t rows = 0;
  std::size_t status[4] = {0, 0, 0, 0};
  std::size_t points = 0;                             ///< with seeds: the grid points with rows
  double p_diverged_min = NAN, p_diverged_max = NAN;  ///< over those points (NaN: none has members)
};
Tally tally(const SweepTable& t);
Tally tally(const SweepTable& head, const RowColumns& rows);

/// HDF5 summary (layout in docs/sweeps.md), written to a temporary name and renamed.
/// With seeds, /points holds one row of ensemble statistics per grid point in the table.
void write_table_h5(const std::string& path, const SweepTable& t);
/// The same of the table `head` (its rows unused) with the rows `rows`, sorted by index.
void write_table_h5(const std::string& path, const SweepTable& head, const RowColumns& rows);
/// Reads a summary (or a shard) written by write_table_h5, as hostile data: every object checked
/// before it is read (io::H5Reader); total_runs at most max_runs. InputError names the file and
/// the object.
SweepTable read_table_h5(const std::string& path, std::size_t max_runs = kDefaultMaxRuns);
/// CSV summary: one header line, one line per row; numbers in shortest exact form.
void write_table_csv(const std::string& path, const SweepTable& t);
/// A column of the CSV summary: its header, its unit (a UDUNITS string; empty: none, e.g. a
/// count or a text), its CSVW datatype (number, integer, string; empty: a swept value, whose
/// type is the scenario's) and its meaning; the CSV's units travel in a CSVW sidecar
/// (<csv>-metadata.json, docs/sweeps.md) written from these.
struct CsvColumn {
  std::string name, units, datatype, description;
};
/// The CSV summary's columns in order, the metrics' units those of a plant whose errors are in
/// e_unit and inputs in u_unit.
std::vector<CsvColumn> csv_columns(const std::vector<std::string>& paths, sim::MetricShape shape, bool margin = false,
                                   const std::string& e_unit = "rad", const std::string& u_unit = "N*m");
void write_table_csv(const std::string& path, const SweepTable& head, const RowColumns& rows);

/// Where a sweep's rows go, in index order, as they become ready (execute).
class RowSink {
 public:
  virtual ~RowSink() = default;
  /// Before the first row: the table (its rows unused), how many rows will come, and per swept
  /// key whether every value of it in those rows is a number (the summary's values datasets).
  virtual void begin(const SweepTable& head, std::size_t rows, const std::vector<bool>& numeric) = 0;
  virtual void add(const SweepRow& r) = 0;
};

/// The HDF5 summary (write_table_h5's file) and, unless csv_path is empty, the CSV summary
/// (write_table_csv's), written from the rows as they come, a block of rows at a time, so that
/// a sweep of any size holds one block (docs/scale.md): the datasets are created whole at
/// begin() and filled block by block; /points (with seeds, every run present) one point at a
/// time as its last member comes. Both files are written to temporary names and renamed by
/// finish(). A failed write (disk full) stops the writing, not the sweep: finish() throws it.
/// Rows a SummaryWriter holds before it writes them, and a resume reads of the old summary at a time.
constexpr std::size_t kSummaryBlock = 4096;
class SummaryWriter final : public RowSink {
 public:
  SummaryWriter(std::string h5_path, std::string csv_path);
  ~SummaryWriter() override;
  SummaryWriter(const SummaryWriter&) = delete;
  SummaryWriter& operator=(const SummaryWriter&) = delete;
  void begin(const SweepTable& head, std::size_t rows, const std::vector<bool>& numeric) override;
  void add(const SweepRow& r) override;
  /// Rows in index order, after any added before.
  void add(const RowColumns& rows);
  /// Every row given: writes what is left and renames both files (throws OutputError).
  void finish();
  /// The rows written, by status, and with seeds the points' P(diverged) range.
  const Tally& tally() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};
/// Per swept key (of `keys`), whether every value of it in `rows` is a number.
std::vector<bool> numeric_values(const RowColumns& rows, std::size_t keys);
/// The same for the rows of the runs `runs` of the sweep `spec` (before they are run).
std::vector<bool> numeric_values(const SweepSpec& spec, const RunList& runs);
/// Journal: the CSV lines of finished runs, appended and flushed one by one,
/// so an interrupted sweep can be resumed.
/// With `margin`, three more columns at the end: lambda_star, resolution, rho_max.
std::string csv_header(const std::vector<std::string>& paths, sim::MetricShape shape, bool margin = false);
/// A row's line; its per-joint metrics take `joints` columns (a failed or timed-out run's are empty).
std::string csv_line(const SweepRow& r, sim::MetricShape shape, bool margin = false);
/// Rows of a CSV summary or journal (lines that do not parse are skipped: an interrupted write).
std::vector<SweepRow> read_csv_rows(const std::string& path, std::size_t n_paths, sim::MetricShape shape,
                                    bool margin = false);
/// One line of a CSV summary or journal (false: it does not parse, `row` untouched).
bool parse_csv_row(const std::string& line, std::size_t n_paths, sim::MetricShape shape, bool margin, SweepRow* row);
/// The same, each row handed to `each` as it is read (a journal of 10^6 rows).
void for_each_csv_row(const std::string& path, std::size_t n_paths, sim::MetricShape shape, bool margin,
                      const std::function<void(SweepRow&&)>& each);
/// `head`, then line(0) .. line(n - 1) each with a newline, written to a temporary file in pieces
/// of about 1 MiB and renamed onto `path` (io::AtomicFile).
void write_lines_atomically(const std::string& path, const std::string& head, std::size_t n,
                            const std::function<std::string(std::size_t)>& line);

}  // namespace racsim::sweep

namespace racsim::sweep {

struct ExecuteOptions {
  std::string out;                 ///< SWEEP.h5; the journal is <out>.journal.csv
  int shard_i = 1, shard_n = 1;
  bool resume = false;             ///< keep finished rows of <out> or the journal; rerun the rest
  PoolOptions pool;
  JobFn job;                       ///< the work of run i; empty = run_point (tests inject failures here)
  std::function<void(const std::string&)> on_warning;  ///< validate()'s warning, if any
};

/// Runs the sweep (or the shard): validates every point first (InputError),
/// appends each finished run to the journal, and returns the table sorted by
/// index. The caller writes it (write_table_h5, write_table_csv) and then
/// removes the journal.
SweepTable execute(const SweepSpec& spec, const ExecuteOptions& opt);
/// The same, the rows as columns in `rows` (the table's rows left empty): a sweep of 10^6 runs
/// holds about 250 bytes a run (docs/scale.md).
SweepTable execute(const SweepSpec& spec, const ExecuteOptions& opt, RowColumns* rows);
/// The same, each row handed to `sink` in index order as soon as it and every row before it are
/// done (a reordering window of the rows finished while the oldest still ran), nothing kept: a
/// sweep's memory flat in its runs, with a SummaryWriter as the sink (docs/scale.md).
SweepTable execute(const SweepSpec& spec, const ExecuteOptions& opt, RowSink& sink);

/// The journal file of a sweep written to `out`.
std::string journal_path(const std::string& out);

/// A journal being written: replaced whole by `head` first (a failure keeps the old file),
/// then each line appended and flushed with one write as it comes. A failed append (disk
/// full) is not fatal: on_warning hears of it once and the later lines are not written (the
/// caller keeps its rows in memory).
class JournalAppender {
 public:
  JournalAppender(std::string path, const std::string& head, std::function<void(const std::string&)> on_warning);
  /// The same with head followed by the lines line(0) .. line(n - 1), written in pieces.
  JournalAppender(std::string path, const std::string& head, std::size_t n,
                  const std::function<std::string(std::size_t)>& line, std::function<void(const std::string&)> on_warning);
  ~JournalAppender();
  JournalAppender(const JournalAppender&) = delete;
  JournalAppender& operator=(const JournalAppender&) = delete;
  /// Appends `line` and a newline.
  void append(const std::string& line);

 private:
  std::string path_;
  std::function<void(const std::string&)> on_warning_;
  int fd_ = -1;
  int errno_ = 0;
};

/// Joins shards of one sweep: refuses different sweep ids and runs that appear
/// twice with different results; `missing` gets the indices no shard has.
SweepTable merge_tables(const std::vector<SweepTable>& shards, std::vector<std::size_t>* missing);

/// The same, one shard at a time, as columns (racsim merge of 1000 shards of 1000 runs: the rows
/// of one shard as SweepRows at once, the merged ones as columns).
class Merger {
 public:
  /// Adds a shard: `head` its table (rows unused), `rows` its rows. Throws InputError for a shard
  /// of another sweep.
  void add(const SweepTable& head, RowColumns rows);
  /// The merged table (rows empty) and its rows sorted by index; throws InputError for a run
  /// that two shards hold with different results; `missing` as merge_tables'.
  SweepTable finish(RowColumns* rows, std::vector<std::size_t>* missing);

 private:
  SweepTable head_;
  bool any_ = false;
  RowColumns rows_;
};

/// Reads a summary (or a shard) as read_table_h5 does, its rows as columns in `rows`.
SweepTable read_table_h5(const std::string& path, std::size_t max_runs, RowColumns* rows);

/// A summary (or a shard) read a block of rows at a time, every object and row checked as
/// read_table_h5 checks them: a --resume of a 10^6-row summary holds one block (docs/scale.md).
class SummaryReader {
 public:
  /// Opens the file and reads its attributes (InputError as read_table_h5's).
  explicit SummaryReader(const std::string& path, std::size_t max_runs = kDefaultMaxRuns);
  ~SummaryReader();
  SummaryReader(const SummaryReader&) = delete;
  SummaryReader& operator=(const SummaryReader&) = delete;
  /// The table (its rows empty).
  const SweepTable& head() const;
  /// The rows the file holds.
  std::size_t rows() const;
  /// The next `count` rows (fewer at the end) in the file's order into `c`; false when every row
  /// was read (a file of no rows gives one empty block first, with its columns).
  bool next(RowColumns* c, std::size_t count);
  /// Whether the rows read so far are in increasing index order (racsim writes them so).
  bool in_order() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace racsim::sweep
