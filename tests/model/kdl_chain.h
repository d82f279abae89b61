#pragma once
// The KDL chain of a DH-described serial arm (standard or Craig's modified convention), with the
// links' inertial data: the independent reference of tests/model/serial_kdl_test.cpp and the
// anchor of bench/bench_kdl.cpp. KDL's segment is its joint followed by its tip frame.

#include <kdl/chain.hpp>

#include "racsim/model/plant_config.h"

namespace racsim::testing_support {

inline KDL::Chain kdl_chain(const model::PlantConfig& c) {
  KDL::Chain chain;
  if (c.convention == "modified") {
    // Craig: Rx(α_{i-1}) Tx(a_{i-1}) Rz(θ_i) Tz(d_i). KDL's segment is its joint, then a fixed tip:
    // a fixed segment for Rx Tx, then the joint with Tz(d_i) as its tip, which is frame i.
    for (std::size_t i = 0; i < c.dh.size(); ++i) {
      const auto& row = c.dh[i];
      const auto& l = c.links[i];
      chain.addSegment(KDL::Segment(KDL::Joint(KDL::Joint::None),
                                    KDL::Frame(KDL::Rotation::RotX(row[2]), KDL::Vector(0, 0, 0)) *
                                        KDL::Frame(KDL::Vector(row[1], 0, 0))));
      const KDL::RigidBodyInertia I(l.m, KDL::Vector(l.r[0], l.r[1], l.r[2]),
                                    KDL::RotationalInertia(l.I[0], l.I[1], l.I[2], l.I[3], l.I[5], l.I[4]));
      chain.addSegment(KDL::Segment(KDL::Joint(KDL::Joint::RotZ), KDL::Frame(KDL::Vector(0, 0, row[0])), I));
    }
    return chain;
  }
  for (std::size_t i = 0; i < c.dh.size(); ++i) {
    const auto& row = c.dh[i];
    const auto& l = c.links[i];
    // Standard DH: the joint turns about z of frame i-1; the segment's tip is frame i,
    // in which its inertia (about the centre of mass) is expressed.
    const KDL::RigidBodyInertia I(l.m, KDL::Vector(l.r[0], l.r[1], l.r[2]),
                                  KDL::RotationalInertia(l.I[0], l.I[1], l.I[2], l.I[3], l.I[5], l.I[4]));
    chain.addSegment(KDL::Segment(KDL::Joint(KDL::Joint::RotZ), KDL::Frame::DH(row[1], row[2], row[0], 0), I));
  }
  return chain;
}

}  // namespace racsim::testing_support
