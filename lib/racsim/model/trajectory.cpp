#include "racsim/model/trajectory.h"

#include <cmath>
#include <stdexcept>

namespace racsim::model {

Trajectory::Trajectory(const std::vector<JointTrajectoryConfig>& joints) : joints_(joints) {
  if (joints_.size() != static_cast<std::size_t>(kJoints))
    throw std::invalid_argument("trajectory: expected one entry per joint");
}

Reference Trajectory::at(double t) const {
  Reference ref;
  for (int i = 0; i < kJoints; ++i) {
    const auto& j = joints_[i];
    double r = 0, rd = 0, rdd = 0;
    for (const auto& c : j.cos) {
      const double th = c.omega * t + c.phi;
      const double cs = std::cos(th), sn = std::sin(th);
      r += c.a + c.b * cs;
      rd -= c.b * c.omega * sn;
      rdd -= c.b * c.omega * c.omega * cs;
    }
    if (j.quintic) {
      const auto& m = *j.quintic;
      const double T = m.t1 - m.t0, dq = m.q1 - m.q0;
      if (t <= m.t0) {
        r += m.q0;
      } else if (t >= m.t1) {
        r += m.q1;
      } else {
        const double s = (t - m.t0) / T;
        const double s2 = s * s, s3 = s2 * s;
        r += m.q0 + dq * s3 * (10 - 15 * s + 6 * s2);
        rd += dq * 30 * s2 * (1 - 2 * s + s2) / T;
        rdd += dq * 60 * s * (1 - 3 * s + 2 * s2) / (T * T);
      }
    }
    ref.r(i) = r;
    ref.rd(i) = rd;
    ref.rdd(i) = rdd;
  }
  return ref;
}

}  // namespace racsim::model
