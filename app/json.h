#pragma once
// The --json documents of every command, written by one serializer (nlohmann/json, in json.cpp
// alone: its header is heavy, and the commands only hand over their results). Each function
// returns one JSON object on one line, without the newline: the keys in the order given, numbers
// in their shortest round-trip form, NaN and infinities as null, "racsim_version" last.
// docs/output.md#json describes every document.

#include <cstddef>
#include <string>
#include <vector>

namespace racsim::sim {
struct Scenario;
struct RunResult;
struct EnsembleStats;
}  // namespace racsim::sim
namespace racsim::analysis {
struct Analysis;
}
namespace racsim::sweep {
struct SweepSpec;
struct SweepTable;
struct Tally;
struct BoundSpec;
struct BoundRow;
struct PredictRow;
}  // namespace racsim::sweep
namespace racsim::design {
struct TuneSpec;
struct TuneResult;
struct AblateSpec;
struct AblateResult;
}  // namespace racsim::design

namespace racsim::app::json {

/// The CSVW metadata of a CSV summary (the sidecar <csv>-metadata.json, W3C "CSV on the Web"):
/// each column's title, description, datatype and unit (schema:unitText, a UDUNITS-2 string as the
/// HDF5 summary's `units`); csv_name is the CSV's file name, relative to the sidecar. Indented,
/// for people, with its newline.
std::string csv_metadata(const sweep::SweepTable& t, const std::string& csv_name);
/// racsim run: status, divergence, every metric, steps, seed, scenario, output, expect (null
/// without an expect: section, else passed and the failed statements), source.
std::string run(const sim::Scenario& s, const sim::RunResult& r, const std::vector<std::string>& fails,
                const std::string& source, const std::string& output);
/// racsim run --seeds N: the members' counts, P(diverged) and its interval, every metric's
/// quantiles, the first diverged seeds, the outputs, expect.
std::string ensemble(const sim::Scenario& s, const sweep::SweepSpec& spec, const sweep::SweepTable& t,
                     const sim::EnsembleStats& st, const std::vector<std::string>& fails, const std::string& output,
                     const std::string& csv);
/// racsim check: valid, the report's lines and its warnings, the resolved scenario (with --resolved).
std::string check(const sim::Scenario& s, const std::string& source, const std::vector<std::string>& report,
                  bool resolved);
/// racsim analyze: the verdict, λ*, the margin, ρ max, the exponents, ... (output: "" gives null).
std::string analysis(const analysis::Analysis& a, const std::string& output);
/// racsim sweep and merge: the runs' counts by status, the points over seeds, the outputs.
std::string sweep(const sweep::SweepTable& t, const sweep::Tally& y, const std::string& output, const std::string& csv);
/// racsim sweep --dry-run: the runs checked of the shard and of the sweep.
std::string dry_run(std::size_t checked, std::size_t total, const std::string& shard, const std::string& output);
/// racsim bound: the searched keys and grid, one object per grid point (measured, and
/// predicted with `criterion` non-null), the output (""; null) and the failed runs.
std::string bound(const sweep::BoundSpec& b, const std::vector<sweep::BoundRow>& rows,
                  const std::vector<sweep::PredictRow>& predicted, const char* criterion, bool measured,
                  const std::string& output);
/// racsim tune: the search's counts and stop, the best point, the outputs.
std::string tune(const design::TuneSpec& t, const design::TuneResult& res, std::size_t failed_runs,
                 const std::string& output, const std::string& scenario_output);
/// racsim ablate: the full law, each block removed alone, the elimination, the output.
std::string ablate(const design::AblateSpec& spec, const design::AblateResult& res, const std::string& output);

}  // namespace racsim::app::json
