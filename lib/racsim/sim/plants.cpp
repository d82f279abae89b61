// The plant registry (plants.h): one entry per plant type, in the order the
// docs list them. Each entry binds a type name to its model (model/), its loop
// (rigid_run.h, flexible_run.h, siso_run.h) and its report.
#include "racsim/sim/plants.h"

#include <stdexcept>

#include "racsim/core/strings.h"
#include "racsim/control/config.h"
#include "racsim/model/flexible_arm.h"
#include "racsim/model/msd.h"
#include "racsim/model/flexible_serial_arm.h"
#include "racsim/model/kinematics.h"
#include "racsim/model/rigid_arm.h"
#include "racsim/model/serial_description.h"
#include "racsim/model/serial_regressors.h"
#include "racsim/sim/check_report.h"
#include "racsim/sim/flex_report.h"
#include "racsim/sim/flexible_run.h"
#include "racsim/sim/rigid_run.h"
#include "racsim/sim/siso_run.h"

namespace racsim::sim {

namespace {

// ---- rigid2: the closed-form two-link arm -----------------------------------------------

std::unique_ptr<model::RegressorFamily> two_link_regressors(const Scenario&) {
  return std::make_unique<model::TwoLinkRegressors>();
}
std::vector<std::string> two_link_events(const Scenario& s) { return model::rigid2_event_parameters(s.plant); }
std::vector<std::pair<std::string, double>> two_link_positive(const Scenario& s) {
  if (s.plant.x) return {};  // x1..x7 given directly: combinations, some of any sign
  return {{"m1", s.plant.m1}, {"m2", s.plant.m2}, {"l1", s.plant.l1}, {"l2", s.plant.l2}};
}
int two_joints(const Scenario&) { return 2; }

PlantKind rigid2() {
  PlantKind k;
  k.type = "rigid2";
  k.summary = "links 2 and 3 of a PUMA 560 in closed form (SPEC 1.1)";
  k.joints = two_joints;
  k.event_parameters = two_link_events;
  k.positive_parameters = two_link_positive;
  k.regressors = two_link_regressors;
  k.parameters = [](const Scenario& s) {
    return model::PlantParameters{model::RigidArm(s.plant, s.disturbance).parameters(), {}, {}};
  };
  k.simulate = [](const Scenario& s, LogSink* sink) {
    const model::TwoLinkRegressors family;
    return simulate_rigid(s, model::RigidArm(s.plant, s.disturbance), &family, sink);
  };
  k.loop = [](const Scenario& s) {
    auto family = std::make_shared<const model::TwoLinkRegressors>();
    return make_run_loop<RigidRun<model::RigidArm>>(s, 2, [family](const Scenario& sc) {
      return std::make_unique<RigidRun<model::RigidArm>>(sc, model::RigidArm(sc.plant, sc.disturbance), family.get());
    });
  };
  k.report = [](const Scenario& s) {
    const model::RigidArm arm(s.plant, s.disturbance);
    return std::vector<std::string>{"plant       rigid two-link, x1..x7 = " + format_vector(arm.x().data(), 7)};
  };
  return k;
}

// ---- flexible2: the two-link arm with flexible joints -------------------------------------

// The true parameters on a flexible arm: the link side's, with the actuator terms reflected
// through the compensator's K_cp when there is one.
template <class Arm>
model::PlantParameters flexible_parameters(const Scenario& s, const Arm& arm) {
  const auto link = arm.link().parameters();
  if (!s.controller.flexibility) return {link, {}, {}};
  return model::flexible_plant_parameters(link, arm.N(), arm.Kc(), arm.Ja(), arm.Ba(),
                                          s.controller.flexibility->Kcp.expand<JVec>(arm.dof()));
}

// Fixed explicit steps are stable on a real pole -a while h a < ~3 (Dormand-Prince 3.3, RK4 2.8):
// above that the actuator friction's corner is not resolved.
std::string friction_step_warning(const Scenario& s, double rate) {
  if (s.integrator.method == "rk45_adaptive" || s.integrator.step * rate <= 3.0) return {};
  return "the actuator friction's rate Fc kf/Ja = " + format_short(rate, 3) + " 1/s needs an explicit step below ~" +
         format_short(3.0 / rate, 2) + " s; integrator.step is " + format_number(s.integrator.step) + " s with " +
         s.integrator.method + ": use integrator.method rk45_adaptive (the default for this plant)";
}

PlantKind flexible2() {
  PlantKind k;
  k.type = "flexible2";
  k.summary = "the two-link arm with flexible joints and actuators of chapter 6 (SPEC 1.2)";
  k.flexible = true;
  k.default_method = "rk45_adaptive";
  k.joints = two_joints;
  k.event_parameters = two_link_events;
  k.positive_parameters = two_link_positive;
  k.regressors = two_link_regressors;
  k.parameters = [](const Scenario& s) {
    return flexible_parameters(s, model::FlexibleArm(s.plant, s.disturbance));
  };
  k.simulate = [](const Scenario& s, LogSink* sink) {
    const model::TwoLinkRegressors family;
    return simulate_flexible(s, model::FlexibleArm(s.plant, s.disturbance), &family, sink);
  };
  k.loop = [](const Scenario& s) {
    auto family = std::make_shared<const model::TwoLinkRegressors>();
    return make_run_loop<FlexRun<model::FlexibleArm>>(s, 2, [family](const Scenario& sc) {
      return std::make_unique<FlexRun<model::FlexibleArm>>(sc, model::FlexibleArm(sc.plant, sc.disturbance), family.get());
    });
  };
  k.design_report = [](const Scenario& s) { return flex_report(s, model::FlexibleArm(s.plant, s.disturbance)); };
  k.report = [](const Scenario& s) {
    const model::FlexibleArm arm(s.plant, s.disturbance);
    auto lines = flex_report_lines(s, flex_report(s, arm), arm.N(), arm.Kc(), arm.Ja(), arm.Ba());
    lines.push_back("link side   two-link, x1..x7 = " + format_vector(arm.link().x().data(), 7));
    return lines;
  };
  k.stiffness_warning = [](const Scenario& s) {
    return friction_step_warning(s, model::FlexibleArm(s.plant, s.disturbance).stiffest_rate());
  };
  return k;
}

// ---- msd: chapter 2's mass-spring-damper ---------------------------------------------------

PlantKind msd() {
  PlantKind k;
  k.type = "msd";
  k.summary = "the mass-spring-damper of chapter 2 (SPEC 1.3)";
  k.siso = true;
  k.joints = [](const Scenario&) { return 1; };
  k.event_parameters = [](const Scenario&) { return std::vector<std::string>{"m", "d", "k"}; };
  k.positive_parameters = [](const Scenario& s) {
    return std::vector<std::pair<std::string, double>>{{"m", s.plant.m}};
  };
  k.parameters = [](const Scenario&) { return model::PlantParameters{}; };
  // Chapter 2's schemes on their own loop; the blocks schemes without a feedforward (pd, pid,
  // decentralized) on the arm's loop with the mass-spring-damper as its one joint.
  k.simulate = [](const Scenario& s, LogSink* sink) {
    if (control::is_siso_scheme(s.controller.scheme)) return simulate_siso(s, sink);
    return simulate_rigid(s, model::MsdJoint(s.plant.m, s.plant.d, s.plant.k), nullptr, sink);
  };
  k.loop = [](const Scenario& s) {
    if (control::is_siso_scheme(s.controller.scheme)) return siso_loop(s);
    return make_run_loop<RigidRun<model::MsdJoint>>(s, 1, [](const Scenario& sc) {
      return std::make_unique<RigidRun<model::MsdJoint>>(sc, model::MsdJoint(sc.plant.m, sc.plant.d, sc.plant.k), nullptr);
    });
  };
  k.report = siso_report_lines;
  return k;
}

// ---- serial, flexible_serial: an arm of n joints from a URDF file or a DH table ------------

std::shared_ptr<const model::SerialDescription> arm_of(const Scenario& s) { return model::serial_description(s.plant); }
int serial_joints(const Scenario& s) { return arm_of(s)->dof(); }
std::vector<std::string> serial_events(const Scenario& s) {
  return model::SerialArm(arm_of(s)).event_parameters();
}
std::vector<std::pair<std::string, double>> serial_positive(const Scenario& s) {
  std::vector<std::pair<std::string, double>> out;
  for (const auto& l : arm_of(s)->links) out.emplace_back(l.name + ".m", l.m);
  return out;
}

// The parts of the model the feedforward compensates (controller.feedforward.compensate).
model::ModelTerms compensated(const Scenario& s) {
  const auto& ff = s.controller.feedforward;
  if (!ff || ff->compensate.empty()) return {};
  model::ModelTerms t{false, false, false, false};
  for (const auto& c : ff->compensate) {
    if (c == "inertia") t.inertia = true;
    if (c == "coriolis") t.coriolis = true;
    if (c == "gravity") t.gravity = true;
    if (c == "friction") t.friction = true;
  }
  return t;
}

// A DH table's links are checked here (a URDF's when it is read, io/urdf_reader.h).
std::vector<PlantProblem> serial_problems(const Scenario& s) {
  std::vector<PlantProblem> out;
  const auto arm = arm_of(s);
  const bool dh = s.plant.urdf.empty();
  std::vector<std::string> warnings;
  for (std::size_t i = 0; i < arm->links.size(); ++i) {
    std::string error;
    check_link_physics(arm->links[i], &error, &warnings);
    if (!error.empty()) {
      const std::string key = "plant.links." + std::to_string(i) + (error.rfind("a negative mass", 0) == 0 ? ".m" : ".I");
      out.push_back({dh ? key : "plant.urdf", "link " + arm->links[i].name + ": " + error, true});
    }
  }
  for (const auto& w : warnings) out.push_back({"plant", w, false});
  return out;
}

std::string serial_summary(const Scenario& s, const model::SerialArm& link) {
  const auto& d = link.description();
  std::string names;
  for (const auto& l : d.links) names += (names.empty() ? "" : ", ") + l.name + (l.prismatic ? " (prismatic)" : "");
  std::vector<double> masses;
  for (int i = 0; i < link.dof(); ++i) masses.push_back(link.parameters()(10 * i));
  return std::to_string(link.dof()) + " joints from " +
         (s.plant.urdf.empty() ? "a " + s.plant.convention + " DH table" : s.plant.urdf) + ", links " + names +
         "; masses " + format_vector(masses.data(), link.dof()) + " kg, g0 = " + format_number(d.g0) + " m/s^2";
}

// The rigid serial plant of a run: the arm under the scenario's disturbance, with its tool frame
// (plant.tool: its pose and sigma_min logged) when one is given.
model::SerialArm serial_plant(const Scenario& s, std::shared_ptr<const model::SerialDescription> arm) {
  model::SerialArm plant(arm, s.disturbance);
  if (const auto& t = s.plant.tool)
    plant.set_tool(model::tool_frame(*arm, t->link, Eigen::Vector3d(t->xyz.at(0), t->xyz.at(1), t->xyz.at(2)),
                                     Eigen::Vector3d(t->rpy.at(0), t->rpy.at(1), t->rpy.at(2))));
  if (s.environment && s.environment->plane) plant.set_environment(model::PlaneEnvironment(*s.environment->plane));
  return plant;
}

PlantKind serial() {
  PlantKind k;
  k.type = "serial";
  k.summary = "a rigid serial arm of n joints from a URDF file or a DH table (SPEC 9)";
  k.joints = serial_joints;
  k.event_parameters = serial_events;
  k.positive_parameters = serial_positive;
  k.problems = serial_problems;
  k.regressors = [](const Scenario& s) -> std::unique_ptr<model::RegressorFamily> {
    const auto arm = arm_of(s);
    return std::make_unique<model::SerialRegressors>(arm, arm->drive_terms(), compensated(s));
  };
  k.parameters = [](const Scenario& s) {
    return model::PlantParameters{model::SerialArm(arm_of(s), s.disturbance).parameters(), {}, {}};
  };
  k.simulate = [](const Scenario& s, LogSink* sink) {
    const auto arm = arm_of(s);
    const model::SerialRegressors family(arm, arm->drive_terms(), compensated(s));
    return simulate_rigid(s, serial_plant(s, arm), s.controller.feedforward ? &family : nullptr, sink);
  };
  k.loop = [](const Scenario& s) {
    const auto arm = arm_of(s);
    auto family = std::make_shared<const model::SerialRegressors>(arm, arm->drive_terms(), compensated(s));
    return make_run_loop<RigidRun<model::SerialArm>>(s, arm->dof(), [arm, family](const Scenario& sc) {
      return std::make_unique<RigidRun<model::SerialArm>>(sc, serial_plant(sc, arm),
                                                          sc.controller.feedforward ? family.get() : nullptr);
    });
  };
  k.report = [](const Scenario& s) {
    const model::SerialArm arm(arm_of(s), s.disturbance);
    return std::vector<std::string>{"plant       serial, " + serial_summary(s, arm),
                                    "  standard parameters " + std::to_string(arm.parameter_count()) + " (10 per link" +
                                        (arm.drive_terms().armature ? ", armature" : "") +
                                        (arm.drive_terms().viscous ? ", viscous" : "") +
                                        (arm.drive_terms().coulomb ? ", Coulomb" : "") + ")"};
  };
  return k;
}

PlantKind flexible_serial() {
  PlantKind k;
  k.type = "flexible_serial";
  k.summary = "a serial arm of n joints with flexible joints and actuators (Spong's model, chapter 6 for any n)";
  k.flexible = true;
  k.default_method = "rk45_adaptive";
  k.joints = serial_joints;
  k.event_parameters = serial_events;
  k.positive_parameters = serial_positive;
  k.problems = serial_problems;
  k.regressors = [](const Scenario& s) -> std::unique_ptr<model::RegressorFamily> {
    const auto arm = arm_of(s);
    return std::make_unique<model::SerialRegressors>(arm, model::FlexibleSerialArm::link_terms(*arm), compensated(s));
  };
  k.parameters = [](const Scenario& s) {
    return flexible_parameters(s, model::FlexibleSerialArm(s.plant, arm_of(s), s.disturbance));
  };
  k.simulate = [](const Scenario& s, LogSink* sink) {
    const auto arm = arm_of(s);
    const model::SerialRegressors family(arm, model::FlexibleSerialArm::link_terms(*arm), compensated(s));
    return simulate_flexible(s, model::FlexibleSerialArm(s.plant, arm, s.disturbance),
                             s.controller.feedforward ? &family : nullptr, sink);
  };
  k.loop = [](const Scenario& s) {
    const auto arm = arm_of(s);
    auto family = std::make_shared<const model::SerialRegressors>(arm, model::FlexibleSerialArm::link_terms(*arm),
                                                                  compensated(s));
    return make_run_loop<FlexRun<model::FlexibleSerialArm>>(s, arm->dof(), [arm, family](const Scenario& sc) {
      return std::make_unique<FlexRun<model::FlexibleSerialArm>>(sc, model::FlexibleSerialArm(sc.plant, arm, sc.disturbance),
                                                                 sc.controller.feedforward ? family.get() : nullptr);
    });
  };
  k.design_report = [](const Scenario& s) {
    return flex_report(s, model::FlexibleSerialArm(s.plant, arm_of(s), s.disturbance));
  };
  k.report = [](const Scenario& s) {
    const model::FlexibleSerialArm arm(s.plant, arm_of(s), s.disturbance);
    auto lines = flex_report_lines(s, flex_report(s, arm), arm.N(), arm.Kc(), arm.Ja(), arm.Ba());
    lines.push_back("link side   serial, " + serial_summary(s, arm.link()));
    return lines;
  };
  k.stiffness_warning = [](const Scenario& s) {
    return friction_step_warning(s, model::FlexibleSerialArm(s.plant, arm_of(s), s.disturbance).stiffest_rate());
  };
  return k;
}

}  // namespace

const std::vector<PlantKind>& plant_kinds() {
  static const std::vector<PlantKind> kinds = {rigid2(), flexible2(), msd(), serial(), flexible_serial()};
  return kinds;
}

const PlantKind& plant_kind(const std::string& type) {
  for (const auto& k : plant_kinds())
    if (k.type == type) return k;
  throw std::invalid_argument("unknown plant type: " + type);
}

FlexReport flex_report(const Scenario& s) {
  const PlantKind& kind = plant_kind(s.plant.type);
  if (!kind.design_report) throw std::invalid_argument("plant type " + s.plant.type + " has no flexible joints");
  return kind.design_report(s);
}

std::unique_ptr<Loop> make_loop(const Scenario& s) { return plant_kind(s.plant.type).loop(s); }

RunResult simulate(const Scenario& scenario, LogSink* sink) {
  return plant_kind(scenario.plant.type).simulate(scenario, sink);
}

}  // namespace racsim::sim
