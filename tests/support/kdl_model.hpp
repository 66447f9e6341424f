// tests/support/kdl_model.hpp — a KDL chain built from a Chain's joint placements and
// inertials, for the tests that use KDL as an oracle of what a chain does (forward
// kinematics of IK answers, inverse dynamics at rest). Room: ik's test support (test_ik,
// test_tool); header-only, KDL and ftforce's chain only.
// (test_kdl.cpp builds its KDL chains from the published DH tables instead: it checks the
// placements themselves.)
#pragma once

#include "ftforce/chain.hpp"

#include <Eigen/Geometry>
#include <kdl/chain.hpp>
#include <kdl/frames.hpp>
#include <kdl/rigidbodyinertia.hpp>

namespace ftforce::test {

inline KDL::Frame to_kdl(const Transform& t) {
  const Eigen::Matrix3d& r = t.linear();
  return KDL::Frame(KDL::Rotation(r(0, 0), r(0, 1), r(0, 2), r(1, 0), r(1, 1), r(1, 2), r(2, 0), r(2, 1), r(2, 2)),
                    KDL::Vector(t.translation().x(), t.translation().y(), t.translation().z()));
}

inline KDL::Vector to_kdl(const Eigen::Vector3d& v) { return KDL::Vector(v.x(), v.y(), v.z()); }

inline Transform from_kdl(const KDL::Frame& f) {
  Transform t = Transform::Identity();
  for (int r = 0; r < 3; ++r) {
    t.translation()[r] = f.p(r);
    for (int c = 0; c < 3; ++c) t.linear()(r, c) = f.M(r, c);
  }
  return t;
}

/// The chain as KDL segments: the base (fixed), per joint a fixed segment `before` and a
/// moving one (RotZ or TransZ) whose tip is the link frame (the joint offset folded into the
/// tip: a KDL joint offset only relabels q), with the link's inertial there when it has one
/// (KDL keeps a segment's inertia in its tip frame); then the tool transform (fixed).
inline KDL::Chain kdl_chain(const Chain& chain) {
  KDL::Chain k;
  k.addSegment(KDL::Segment(KDL::Joint(KDL::Joint::Fixed), to_kdl(chain.base())));
  for (const Joint& joint : chain.joints()) {
    k.addSegment(KDL::Segment(KDL::Joint(KDL::Joint::Fixed), to_kdl(joint.before)));
    const bool revolute = joint.type == JointType::Revolute;
    const Transform tip = (revolute ? Transform(Eigen::AngleAxisd(joint.offset, Eigen::Vector3d::UnitZ()))
                                    : Transform(Eigen::Translation3d(0, 0, joint.offset))) *
                          joint.after;
    KDL::RigidBodyInertia body = KDL::RigidBodyInertia::Zero();
    if (joint.inertial) {
      const Eigen::Matrix3d& i = joint.inertial->inertia;
      body = KDL::RigidBodyInertia(joint.inertial->mass, to_kdl(joint.inertial->com),
                                   KDL::RotationalInertia(i(0, 0), i(1, 1), i(2, 2), i(0, 1), i(0, 2), i(1, 2)));
    }
    k.addSegment(KDL::Segment(KDL::Joint(revolute ? KDL::Joint::RotZ : KDL::Joint::TransZ), to_kdl(tip), body));
  }
  k.addSegment(KDL::Segment(KDL::Joint(KDL::Joint::Fixed), to_kdl(chain.tool())));
  return k;
}

}  // namespace ftforce::test
