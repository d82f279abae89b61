// The contact task's shipped scenarios (docs/contact.md, "Scenarios of the contact task"):
// - the PUMA's variants are the 1e5 file with the stated changes and nothing else (racsim has no
//   way to share a base between scenario files, so the copies are held to it here);
// - the two-link arm's press: at rest on the table the static balance J(q)ᵀ F = g(q) − u, solved
//   with the arm's closed-form Jacobian and gravity (point masses at the link ends, not the plant's
//   code), gives the logged contact force and the 20 N asked, at the pose the geometry predicts.
#include <gtest/gtest.h>

#include <cmath>
#include <string>
#include <vector>

#include <Eigen/Dense>

#include "../support/capture_sink.h"
#include "racsim/io/scenario_yaml.h"
#include "racsim/sim/simulation.h"

namespace racsim::sim {
namespace {

const std::string kContact = RACSIM_SOURCE_DIR "/scenarios/contact/";

Scenario load(const std::string& file, std::vector<std::string> sets = {}) {
  io::LoadOptions o;
  o.sets = std::move(sets);
  return io::load_scenario_file(kContact + file, o);
}

TEST(ContactScenarios, ThePumaVariantsAreThe1e5FileWithTheirStatedChangesOnly) {
  struct Variant {
    const char* file;
    std::vector<std::string> sets;  // besides name and description
  };
  const Variant variants[] = {
      {"puma560_hybrid_press_circle_ke1e4.yaml", {"environment.plane.K_e=1e4"}},
      {"puma560_hybrid_press_circle_ke1e4_estimate.yaml",
       {"environment.plane.K_e=1e4", "controller.force.stiffness={K_ref: 1e5}"}},
      {"puma560_hybrid_press_circle_ke1e6.yaml", {"environment.plane.K_e=1e6"}},
      {"puma560_hybrid_press_circle_ke1e6_estimate.yaml",
       {"environment.plane.K_e=1e6", "controller.force.stiffness={K_ref: 1e5}"}},
      {"puma560_hybrid_press_circle_payload.yaml", {"events=[{t: 3.5, param: link6.m, add: 2}]"}},
  };
  // What may differ: the name, the description and the claim (expect).
  const std::vector<std::string> unnamed = {"name=x", "description=x", "expect={}"};
  const std::string base = io::to_yaml(load("puma560_hybrid_press_circle.yaml", unnamed));
  for (const auto& v : variants) {
    const std::string file = io::to_yaml(load(v.file, unnamed));
    std::vector<std::string> sets = v.sets;
    sets.insert(sets.end(), unnamed.begin(), unnamed.end());
    EXPECT_EQ(file, io::to_yaml(load("puma560_hybrid_press_circle.yaml", sets))) << v.file;
    EXPECT_NE(file, base) << v.file;  // and the change is there
  }
}

TEST(ContactScenarios, TheTwoLinkPressIsTheStaticBalanceOfItsClosedFormArm) {
  const Scenario s = load("two_link_press_line.yaml");
  ASSERT_TRUE(s.environment && s.environment->plane && s.controller.force);
  const double l1 = s.plant.dh.at(0).at(1), l2 = s.plant.dh.at(1).at(1);
  const double m1 = s.plant.links.at(0).m, m2 = s.plant.links.at(1).m, g = s.plant.g0;
  const auto& plane = *s.environment->plane;
  const double z_s = plane.point.at(2), K_e = plane.K_e;
  const double F_d = -s.controller.force->F_d.at(2);  // the force the tool applies down: 20 N
  ASSERT_EQ(plane.normal, (std::vector<double>{0, 0, 1}));
  ASSERT_GT(F_d, 0);

  testing::CaptureSink sink;
  const RunResult r = simulate(s, &sink);
  ASSERT_EQ(r.status, Status::completed) << r.reason;
  const auto& t = sink["time"];
  const auto& q = sink["plant/q"];
  const auto& qd = sink["plant/qd"];
  const auto& u = sink["input/u"];
  const auto& w = sink["plant/contact_force"];
  const auto& p_ref = sink["reference/tool_p"];
  // The last row before the slide starts (2.5 s): pressed and settled for a second.
  std::size_t k = 0;
  for (std::size_t i = 0; i < t.size(); ++i)
    if (t[i][0] < 2.499) k = i;
  ASSERT_GT(t[k][0], 2.4);
  const double q1 = q[k][0], q2 = q[k][1];
  // Nearly at rest: the regularized friction lets x creep towards the reference (its viscous
  // mu F_n / v_s = 4000 N*s/m against Kp = 1e4 N/m: 0.4 s), at some 1e-4 rad/s.
  ASSERT_LT(std::abs(qd[k][0]) + std::abs(qd[k][1]), 2e-4) << "not at rest";
  // The arm in its x-z plane (base turned about x): p = (l1 c1 + l2 c12, l1 s1 + l2 s12), gravity along −z.
  Eigen::Matrix2d J;  // rows x, z
  J << -l1 * std::sin(q1) - l2 * std::sin(q1 + q2), -l2 * std::sin(q1 + q2), l1 * std::cos(q1) + l2 * std::cos(q1 + q2),
      l2 * std::cos(q1 + q2);
  const Eigen::Vector2d grav((m1 + m2) * g * l1 * std::cos(q1) + m2 * g * l2 * std::cos(q1 + q2),
                             m2 * g * l2 * std::cos(q1 + q2));
  const std::vector<double>& B = s.plant.drives.B.values;  // the drives' viscous friction at the joints
  ASSERT_EQ(B.size(), 2u);
  ASSERT_EQ(s.plant.drives.G.values, std::vector<double>{1.0});  // B acts at the joint as it is
  const Eigen::Vector2d friction(B[0] * qd[k][0], B[1] * qd[k][1]);
  // Quasi-static: J^T F = g(q) + B q' - u (the creep's M q'' left out: some 1e-3 N at the tool).
  const Eigen::Vector2d F = J.transpose().lu().solve(grav + friction - Eigen::Vector2d(u[k][0], u[k][1]));
  // The balance gives the contact force the plant logged, and the one asked (the integral's doing).
  EXPECT_NEAR(F(0), w[k][0], 2e-3) << "t = " << t[k][0];
  EXPECT_NEAR(F(1), w[k][2], 2e-3) << "t = " << t[k][0];
  EXPECT_NEAR(F(1), F_d, 0.01);
  // The pose: z is under the surface by F/K_e (B_e's share is 0 at rest); x is off the reference by
  // what the motion loop's Kp needs to hold the friction that is left (w_x = -Kp e_x).
  const double x = l1 * std::cos(q1) + l2 * std::cos(q1 + q2), z = l1 * std::sin(q1) + l2 * std::sin(q1 + q2);
  EXPECT_NEAR(z, z_s - F(1) / K_e, 1e-7);
  const double Kp_x = s.controller.task_motion->Kp.values.at(0);
  EXPECT_NEAR(p_ref[k][0] - x, -w[k][0] / Kp_x, 3e-6);
  EXPECT_LT(std::abs(w[k][0]), 0.2);  // little friction left after a second at rest
}

}  // namespace
}  // namespace racsim::sim
