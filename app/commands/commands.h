#pragma once
// racsim's commands, one file each (app/commands/<command>.cpp): each parses its own options
// (app/common.h), calls the library and prints; it returns the exit status (app/common.h) or
// throws InputError (2) or OutputError (4), which app/cli.cpp reports.

#include <string>
#include <vector>

namespace racsim::app {

int cmd_run(const std::vector<std::string>& args);      ///< run.cpp: one run, or --seeds N
int cmd_check(const std::vector<std::string>& args);    ///< check.cpp
int cmd_analyze(const std::vector<std::string>& args);  ///< analyze.cpp
int cmd_sweep(const std::vector<std::string>& args);    ///< sweep.cpp
int cmd_merge(const std::vector<std::string>& args);    ///< merge.cpp
int cmd_bound(const std::vector<std::string>& args);    ///< bound.cpp
int cmd_tune(const std::vector<std::string>& args);     ///< tune.cpp
int cmd_ablate(const std::vector<std::string>& args);   ///< ablate.cpp

}  // namespace racsim::app
