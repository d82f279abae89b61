// racsim check SCENARIO: validate a scenario and print what it derives; run nothing.
#include <iostream>

#include "commands.h"
#include "common.h"
#include "json.h"
#include "racsim/core/error.h"
#include "racsim/io/scenario_yaml.h"
#include "racsim/sim/check_report.h"

namespace racsim::app {

namespace {

const char* kCheckExamples = R"(
examples:
  racsim check scenarios/thesis/ch3_slotine_dual_true.yaml
  racsim check S.yaml --set integrator.step=0.001 --resolved
)";

}  // namespace

int cmd_check(const std::vector<std::string>& args) {
  Common c;
  bool resolved = false, json = false;
  po::options_description desc("check options");
  desc.add_options()("resolved", po::bool_switch(&resolved), "also print the resolved scenario as YAML")(
      "json", po::bool_switch(&json), "print the report as one line of JSON (with --resolved: the YAML in it)");
  add_common(desc, c);
  if (!parse(args, desc, "check SCENARIO [options]", kCheckExamples, true, c)) return kOk;
  if (c.scenario.empty()) throw InputError("check: expected a SCENARIO file (see racsim check --help)");
  std::string source;
  const sim::Scenario s = load(c, &source);
  const std::vector<std::string> report = sim::check_report(s, source);
  if (json) {
    std::cout << json::check(s, source, report, resolved) << "\n";
    return kOk;
  }
  for (const auto& line : report) std::cout << line << "\n";
  if (resolved) std::cout << "\n# resolved scenario\n" << io::to_yaml(s);
  return kOk;
}

}  // namespace racsim::app
