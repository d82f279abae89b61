// racsim merge SHARD.h5... -o SWEEP.h5: join the shards of a sweep (sweep --shard i/N).
#include <algorithm>
#include <iostream>

#include "commands.h"
#include "common.h"
#include "json.h"
#include "racsim/core/error.h"
#include "racsim/io/output_file.h"
#include "racsim/sweep/sweep.h"

namespace racsim::app {

int cmd_merge(const std::vector<std::string>& args) {
  std::vector<std::string> shards;
  std::string out, max_runs;
  bool help = false, json = false;
  po::options_description desc("merge options");
  desc.add_options()("output,o", po::value(&out), "merged summary HDF5 (and .csv)")("help,h", po::bool_switch(&help),
                                                                                     "this help")(
      "max-runs", po::value(&max_runs), "refuse a shard of a sweep of more runs (default 1000000)")(
      "json", po::bool_switch(&json), "print the counts and the outputs as one line of JSON");
  po::options_description all;
  all.add(desc);
  all.add_options()("shards", po::value(&shards)->composing());
  po::positional_options_description pos;
  pos.add("shards", -1);
  po::variables_map vm;
  try {
    po::store(po::command_line_parser(args).options(all).positional(pos).run(), vm);
    po::notify(vm);
  } catch (const po::error& e) {
    throw InputError(std::string(e.what()) + " (see racsim merge --help)");
  }
  check_given_values(vm, all);
  if (help) {
    std::cout << "usage: racsim merge SHARD.h5... -o SWEEP.h5\n\n" << desc
              << "\nJoins the shards of one sweep (racsim sweep --shard i/N) into one summary;\n"
                 "refuses shards of different sweeps and reports runs that no shard has.\n";
    return kOk;
  }
  if (shards.empty() || out.empty()) throw InputError("merge: expected SHARD.h5... -o SWEEP.h5");
  refuse_stdout(out, "the merged summary (HDF5 and CSV)");
  const std::string target = output_for("-o", out, shards), csv = output_for("-o", csv_path_of(out), shards);
  io::check_distinct({{"-o " + out, target}, {"its CSV " + csv_path_of(out), csv}});
  // One shard read at a time, the rows kept as columns (docs/scale.md: 10^6 rows in 1000 shards).
  sweep::Merger merger;
  const auto cap = static_cast<std::size_t>(std::min(max_runs_of(max_runs), 1e15));
  for (const auto& s : shards) {
    sweep::RowColumns rows;
    const sweep::SweepTable head = sweep::read_table_h5(s, cap, &rows);
    merger.add(head, std::move(rows));
  }
  std::vector<std::size_t> missing;
  sweep::RowColumns rows;
  auto m = merger.finish(&rows, &missing);
  if (!missing.empty())
    throw InputError("merge: " + std::to_string(missing.size()) + " of " + std::to_string(m.total) +
                     " runs are in no shard (first: " + std::to_string(missing.front()) + ")");
  sweep::write_table_h5(target, m, rows);
  write_csv(csv, m, rows);
  const sweep::Tally y = sweep::tally(m, rows);
  if (json) std::cout << json::sweep(m, y, out, csv_path_of(out)) << "\n";
  else print_counts(m, y, out);
  return runs_failed(y, out);
}

}  // namespace racsim::app
