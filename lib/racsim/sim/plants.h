#pragma once
// The plant types racsim simulates, registered by name in plants.cpp: what the
// scenario layer, the run and `racsim check` need of each, so that nothing
// outside that registry branches on plant.type. model/plant_config.h lists each
// type's keys. docs/extending.md walks through adding one.

#include <memory>
#include <string>
#include <utility>
#include <vector>

#include "racsim/model/regressor.h"
#include "racsim/sim/flex_report.h"
#include "racsim/sim/loop.h"
#include "racsim/sim/simulation.h"

namespace racsim::sim {

/// Something wrong with a plant's data: an error (reported at `key`, the file's location) or
/// a warning (usable but physically odd data; printed by run and check).
struct PlantProblem {
  std::string key;      ///< key path, e.g. "plant.links.2.I"
  std::string message;
  bool error = false;
};

struct PlantKind {
  std::string type;     ///< plant.type
  std::string summary;  ///< one line for people
  bool siso = false;      ///< takes chapter 2's single-input schemes (str, mrac), and blocks schemes without a feedforward
  bool flexible = false;  ///< needs the flexibility compensator (controller.flexibility)
  /// integrator.method `auto` resolves to this.
  std::string default_method = "rk45";
  /// The number of joints of the scenario's plant.
  int (*joints)(const Scenario&) = nullptr;
  /// The parameters an event may change.
  std::vector<std::string> (*event_parameters)(const Scenario&) = nullptr;
  /// The event parameters that must stay positive (masses, lengths), with their values at
  /// t = 0: an event that would leave one at zero or below is an input error.
  std::vector<std::pair<std::string, double>> (*positive_parameters)(const Scenario&) = nullptr;
  /// The regressors its link model offers; null for a plant without any.
  std::unique_ptr<model::RegressorFamily> (*regressors)(const Scenario&) = nullptr;
  /// What the regressors' true vectors are made of, at t = 0 (for "x0: true" and check).
  model::PlantParameters (*parameters)(const Scenario&) = nullptr;
  /// Runs a resolved scenario.
  RunResult (*simulate)(const Scenario&, LogSink*) = nullptr;
  /// The same run as a loop to step, read and set (sim/loop.h, for analysis/).
  std::unique_ptr<Loop> (*loop)(const Scenario&) = nullptr;
  /// racsim check's lines on the plant, and its design report where it has one.
  std::vector<std::string> (*report)(const Scenario&) = nullptr;
  /// The flexible-joint design report (flex_report.h) of the scenario's plant; null when rigid.
  FlexReport (*design_report)(const Scenario&) = nullptr;
  /// A warning when the explicit fixed step is too coarse for the plant; empty if none.
  std::string (*stiffness_warning)(const Scenario&) = nullptr;
  /// Its data's errors and warnings (null: none to check).
  std::vector<PlantProblem> (*problems)(const Scenario&) = nullptr;
};

/// The registered type `type` (throws std::invalid_argument for another name).
const PlantKind& plant_kind(const std::string& type);
/// Every registered type, in registration order.
const std::vector<PlantKind>& plant_kinds();

}  // namespace racsim::sim
