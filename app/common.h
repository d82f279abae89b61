#pragma once
// What racsim's commands share (app/commands/*.cpp): the exit statuses, the options every command
// takes (--set, --seed, the run limits, the worker pool's), parsing a command's options, loading its
// scenario, checking and resolving its outputs, the progress line, and the sweep summaries that
// run --seeds, sweep and merge write.

#include <boost/program_options.hpp>
#include <cstdint>
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "racsim/design/objective.h"
#include "racsim/sim/run_size.h"
#include "racsim/sim/scenario.h"
#include "racsim/sweep/pool.h"
#include "racsim/sweep/sweep.h"

namespace racsim::app {

namespace po = boost::program_options;

/// Exit statuses (racsim --help, docs/reliability.md).
constexpr int kOk = 0, kFailure = 1, kBadInput = 2, kExpectation = 3, kOutputFailed = 4, kRunsFailed = 5;

// ---- values of flags --------------------------------------------------------------------------

std::uint64_t parse_seed(const std::string& s, const std::string& flag = "--seed");
/// A count or size: digits with an optional exponent or K/M/G/T suffix (powers of 1024 when
/// `bytes`), e.g. 1e9, 500M, 4G.
double parse_amount(const std::string& flag, const std::string& s, bool bytes);
/// --seeds N: a whole count of at least 1.
std::size_t parse_seeds(const std::string& s);
/// A number of a flag as the user spells it: nan, inf and -inf as themselves.
std::string flag_number(double x);
/// A key given twice to a flag that takes each key once (bound's --param, tune's --param PATH=...).
void refuse_twice(const char* flag, const std::vector<std::string>& args);
/// --max-runs (its text), or its default.
double max_runs_of(const std::string& text);

// ---- options every command takes --------------------------------------------------------------

/// --max-steps and --max-log-bytes, given or not.
struct LimitArgs {
  std::string steps, log_bytes;
  sim::RunLimits limits(bool logs) const;
};
/// `logs`: "run" (always logs), "sweep" (logs with --keep-runs), or nullptr (never logs).
void add_limit_options(po::options_description& d, LimitArgs& l, const char* logs);

struct Common {
  std::string scenario;
  bool scenario_given = false;  ///< a SCENARIO argument was given (perhaps "")
  std::vector<std::string> sets;
  std::string seed;
};
void add_common(po::options_description& d, Common& c);

/// Every value given on the command line, checked once for all commands: an empty value is an
/// error (never "not given": `-o ''` must not write the default file), and so is a number that
/// is not finite where the option takes a number (NaN and infinities in every spelling).
void check_given_values(const po::variables_map& vm, const po::options_description& options);
/// Parses a subcommand's options; returns false (after printing help) on --help.
bool parse(const std::vector<std::string>& args, po::options_description& desc, const char* usage,
           const char* examples, bool scenario_positional, Common& c);

/// The scenario's text: the file named, standard input for "-", or the embedded default.
std::string scenario_text(const Common& c, std::string* source);
/// The scenario with the --sets and --seed; `source` gets where it came from.
sim::Scenario load(const Common& c, std::string* source, std::optional<sim::RunLimits> limits = {});

// ---- outputs ----------------------------------------------------------------------------------

/// "-" means standard output for every output flag: the text outputs (bound's and ablate's CSV,
/// tune's --write-scenario YAML) go there; HDF5 is written with seeks, so it cannot go to a pipe.
void refuse_stdout(const std::string& out, const char* what);
/// --json with `flag` - (a text output on standard output): both cannot have standard output.
void refuse_json_with_stdout(bool json, const char* flag, const std::string& out);
/// The files a run reads: no output may replace them.
std::vector<std::string> inputs_of(const sim::Scenario& s, const std::string& source);
/// The files a sweep reads: its scenario file and the URDF the scenario names.
std::vector<std::string> inputs_of(const sweep::SweepSpec& spec);
/// <scenario>.h5 in the current folder, whatever the scenario's name holds.
std::string default_output(const sim::Scenario& s, const std::string& source);
/// The resolved -o file of a long job, checked writable now (it is written at the end).
std::string output_for(const std::string& flag, const std::string& out, const std::vector<std::string>& inputs);
/// SWEEP.csv beside SWEEP.h5.
std::string csv_path_of(const std::string& h5);

// ---- the worker pool: sweep, run --seeds, bound, tune, ablate ---------------------------------

struct SweepArgs {
  Common c;
  std::vector<std::string> grids, zips;
  int jobs = 0;
  double timeout = 0;
  bool quiet = false;
  LimitArgs limits;
  std::string max_runs;
  std::string seeds;  ///< --seeds N: an ensemble at every point ("" = none)
};
/// -j, --timeout, -q, --set, --seed: the options of every command that runs on the pool.
void add_pool_options(po::options_description& d, SweepArgs& a);
/// The limits, --max-runs, --grid, --zip, --seeds and the pool's options.
void add_sweep_options(po::options_description& d, SweepArgs& a, bool logs);
sweep::SweepSpec make_spec(const SweepArgs& a);
/// The worker count of -j (0: one per core), and the checks of the pool's options.
int jobs_or_cores(const SweepArgs& a);
/// A live progress line on a terminal: done / running / diverged / failed, elapsed, and the ETA
/// once a run has finished.
std::function<void(const sweep::Progress&)> progress_printer(bool quiet, const char* what);

/// --objective with --Q and --R (tune, ablate).
design::Objective objective_of(const std::string& text, const std::string& q, const std::string& r);

// ---- sweep summaries: run --seeds, sweep, merge -----------------------------------------------

/// --keep-runs must be a folder (or nothing yet), and its run_<i>.h5 files none of the outputs.
void check_keep_runs(const std::string& keep, const std::string& target, const std::string& csv);
/// The --keep-runs folder made, checked writable before the first run (exit 4 now, not a failed
/// run per point), and cleared of the temporary files of runs killed in an earlier sweep.
void prepare_keep_runs(const std::string& keep);
/// kRunsFailed (with a line on stderr) when a run failed or timed out, else kOk.
int runs_failed(const sweep::SweepTable& t, const std::string& out);
int runs_failed(const sweep::Tally& y, const std::string& out);
/// Writes a sweep's (or an ensemble's) summary, then removes its journal; a failed write
/// keeps the journal and says how to finish.
/// The CSVW sidecar of a CSV summary: <csv>-metadata.json (the name CSVW readers look for).
std::string csv_metadata_path_of(const std::string& csv);
/// The CSV summary and its CSVW sidecar (the columns' units), each written atomically.
void write_csv(const std::string& csv, const sweep::SweepTable& head, const sweep::RowColumns& rows);
void write_summary(const std::string& target, const std::string& csv, const sweep::SweepTable& t);
void write_summary(const std::string& target, const std::string& csv, const sweep::SweepTable& head,
                   const sweep::RowColumns& rows);
/// The same for a summary written as the sweep ran: finishes `summary` (both files), writes the
/// sidecar, removes the journal.
void finish_summary(sweep::SummaryWriter& summary, const std::string& target, const std::string& csv,
                    const sweep::SweepTable& t);
/// "N runs: ... completed, ... diverged, ... -> wrote" (and the points' P(diverged) over seeds).
void print_counts(const sweep::SweepTable& t, const sweep::Tally& y, const std::string& out);

}  // namespace racsim::app
