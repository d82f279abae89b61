#pragma once
// Loading a scenario: YAML text → strict read (yaml_archive.h) → --set
// overrides → seed override → resolve(). And writing the resolved scenario
// back as YAML (stored in every output file).

#include <cstdint>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "racsim/io/yaml_archive.h"
#include "racsim/sim/run_size.h"
#include "racsim/sim/scenario.h"

namespace racsim::io {

struct LoadOptions {
  std::vector<std::string> sets;     ///< "key.path=YAML value", applied in order
  std::optional<std::uint64_t> seed; ///< replaces noise.seed
  /// The run's size limits (sim/run_size.h), checked at the key that sets the size; none: only
  /// that the steps can be counted (`racsim check` reports the size instead).
  std::optional<sim::RunLimits> limits;
};

/// Reads, validates and resolves a scenario file. Throws InputError.
sim::Scenario load_scenario_file(const std::string& path, const LoadOptions& opts = {});
/// The same from text; `source` names it in messages.
sim::Scenario load_scenario_text(const std::string& text, const std::string& source, const LoadOptions& opts = {});

/// A scenario text parsed once (guarded, YAML, no duplicate keys) for many loads with different
/// options, each from a copy of the tree: load(opts) is load_scenario_text(text, source, opts),
/// the same scenario, without parsing the text again (a tenth of a sweep's time,
/// docs/performance.md). The copy keeps no line and column, so an error found by load() has
/// none: use it for loads already checked with load_scenario_text (a sweep's runs after
/// sweep::validate), and the text's own errors are found, located, by the constructor.
class ParsedScenario {
 public:
  ParsedScenario(std::string text, std::string source);  ///< throws InputError
  const std::string& text() const { return text_; }
  const std::string& source() const { return source_; }
  sim::Scenario load(const LoadOptions& opts) const;

 private:
  std::string text_, source_;
  std::shared_ptr<const YAML::Node> root_;
};

/// The scenario as YAML (every key explicit once resolved).
std::string to_yaml(const sim::Scenario& s);

/// Every key path of the schema with its unit (docs, tests).
std::vector<KeyInfo> scenario_keys();

/// The unit of a key path as written on the command line ("trajectory.0.cos.0.omega" ->
/// "rad/s", "controller.tasks.feedback.period" -> "s"); empty when it has none or is unknown.
std::string key_unit(const std::string& path);

}  // namespace racsim::io
