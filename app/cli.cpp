#include "cli.h"

#include <iostream>

#include "commands/commands.h"
#include "common.h"
#include "racsim/core/error.h"
#include "racsim/core/strings.h"
#include "racsim/core/version.h"
#include "racsim/io/output_file.h"

namespace racsim::app {

namespace {

const char* kTopHelp = R"(racsim — robust adaptive trajectory control of robot manipulators, simulated

usage: racsim <command> [options]

commands:
  run [SCENARIO]   simulate a scenario (default: the embedded thesis case; - reads standard input)
  check SCENARIO   validate a scenario and print what it derives, run nothing
  sweep SCENARIO   run a grid of variations in parallel; summary table (HDF5 + CSV)
  bound SCENARIO   find the critical value of one key (bounded -> diverged) by bisection
  merge SHARDS...  join the shards of a sweep
  tune SCENARIO    minimize a performance index over chosen gains (CMA-ES, parallel runs)
  ablate SCENARIO  remove each compensator block in turn, then eliminate greedily
  analyze [SCENARIO]  the loop's stability along its run: Lyapunov exponents, frozen-time
                   spectral radius, neutral directions, Floquet multipliers (docs/analysis.md)

  racsim <command> --help    options and examples of a command
  racsim <command> --json    its result as one line of JSON (docs/output.md)
  racsim --version           version

exit status: 0 ok, 1 failure (a bug: please report it), 2 bad input (file:line:column
or the flag), 3 an expectation of the scenario failed, 4 an output could not be written
(disk full, permission, read-only file system: the system's reason is printed),
5 some runs of a sweep or bound failed or timed out (the summary lists them);
nothing partial is left behind (docs/reliability.md)
)";

}  // namespace

int main_cli(int argc, char** argv) {
  std::vector<std::string> args(argv + 1, argv + argc);
  io::remove_temp_files_on_signals();  // Ctrl-C and SIGTERM leave no temporary file (run, sweep workers)
  try {
    if (args.empty()) {  // bad input: the usage goes to standard error
      std::cerr << "racsim: error: expected a command\n\n" << kTopHelp;
      return kBadInput;
    }
    const bool help = args[0] == "--help" || args[0] == "-h" || args[0] == "help";
    if ((help || args[0] == "--version" || args[0] == "-V") && args.size() > 1)
      throw InputError(args[0] + " " + args[1] + ": " + args[0] + " takes no argument (racsim <command> --help: a command's help)");
    if (help) {
      std::cout << kTopHelp;
      return kOk;
    }
    if (args[0] == "--version" || args[0] == "-V") {
      std::cout << "racsim " << version() << "\n";
      return kOk;
    }
    const std::string cmd = args[0];
    args.erase(args.begin());
    if (cmd == "run") return cmd_run(args);
    if (cmd == "check") return cmd_check(args);
    if (cmd == "sweep") return cmd_sweep(args);
    if (cmd == "bound") return cmd_bound(args);
    if (cmd == "merge") return cmd_merge(args);
    if (cmd == "tune") return cmd_tune(args);
    if (cmd == "ablate") return cmd_ablate(args);
    if (cmd == "analyze") return cmd_analyze(args);
    std::string msg = "unknown command \"" + cmd + "\"";
    const std::string close = closest_match(cmd, {"run", "check", "sweep", "bound", "merge", "tune", "ablate", "analyze"});
    if (!close.empty()) msg += "; did you mean \"" + close + "\"?";
    throw InputError(msg + " (see racsim --help)");
  } catch (const InputError& e) {
    std::cerr << "racsim: error: " << e.what() << "\n";
    return kBadInput;
  } catch (const OutputError& e) {
    std::cerr << "racsim: error: " << e.what() << "\n";
    return kOutputFailed;
  } catch (const std::exception& e) {
    std::cerr << "racsim: failure: " << e.what() << "\n";
    return kFailure;
  }
}

}  // namespace racsim::app
