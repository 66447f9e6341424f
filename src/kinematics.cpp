// kinematics.cpp — one recursive pass over the chain; see kinematics.hpp.
// The pass works on rotation + translation (3x3 and 3-vector), never on 4x4 matrices, and
// skips the work the DH structure makes trivial: a fixed transform that is the identity
// (standard DH revolute joints have none before the motion) or a pure translation (modified
// DH revolute joints have Tz(d) after it) costs nothing or a matrix-vector product; the
// joint's own motion Rz(q) rotates two columns, Tz(q) moves the origin along the third.
#include "ftforce/kinematics.hpp"

#include <cmath>
#include <stdexcept>
#include <string>

namespace ftforce {
namespace {

void check_q(const Chain& chain, const Eigen::VectorXd& q) {
  if (q.size() != chain.dof()) {
    throw std::invalid_argument("q has " + std::to_string(q.size()) + (q.size() == 1 ? " value" : " values") +
                                "; robot '" + chain.name() + "' has " + std::to_string(chain.dof()) +
                                (chain.dof() == 1 ? " joint" : " joints"));
  }
  if (!q.allFinite()) throw std::invalid_argument("q has a value that is not finite");
}

// True when the rotation part is exactly the identity (checked entry by entry: cheaper than
// the product it saves).
inline bool rotation_is_identity(const Transform& t) noexcept {
  const double* m = t.matrix().data();  // column-major 4x4
  return m[0] == 1.0 && m[1] == 0.0 && m[2] == 0.0 && m[4] == 0.0 && m[5] == 1.0 && m[6] == 0.0 &&
         m[8] == 0.0 && m[9] == 0.0 && m[10] == 1.0;
}

// pose = pose * t for a rigid t.
inline void compose(Transform& pose, const Transform& t) noexcept {
  if (rotation_is_identity(t)) {
    const Eigen::Vector3d& p = t.translation();
    if (p.x() != 0.0 || p.y() != 0.0 || p.z() != 0.0) pose.translation().noalias() += pose.linear() * p;
    return;
  }
  pose.translation().noalias() += pose.linear() * t.translation();
  const Eigen::Matrix3d r = pose.linear() * t.linear();
  pose.linear() = r;
}

}  // namespace

const char* to_string(Frame frame) noexcept { return frame == Frame::Base ? "base" : "tool"; }

void forward_kinematics(const Chain& chain, const Eigen::Ref<const Eigen::VectorXd>& q,
                        Kinematics& out) noexcept {
  const int n = chain.dof();
  out.dof = n;
  Transform pose = chain.base();
  for (int i = 0; i < n; ++i) {
    const Joint& joint = chain.joints()[static_cast<std::size_t>(i)];
    compose(pose, joint.before);
    out.motion[static_cast<std::size_t>(i)] = pose;
    const double value = q[i] + joint.offset;
    if (joint.type == JointType::Revolute) {
      // Right-multiplying by Rz(value) rotates only the first two columns.
      const double c = std::cos(value);
      const double s = std::sin(value);
      const Eigen::Vector3d x = pose.linear().col(0);
      const Eigen::Vector3d y = pose.linear().col(1);
      pose.linear().col(0) = c * x + s * y;
      pose.linear().col(1) = c * y - s * x;
    } else {
      pose.translation() += value * pose.linear().col(2);
    }
    compose(pose, joint.after);
    out.link[static_cast<std::size_t>(i)] = pose;
  }
  compose(pose, chain.tool());
  out.tool = pose;
}

void jacobian(const Chain& chain, const Kinematics& fk, Frame frame, Jacobian& out) noexcept {
  const int n = chain.dof();
  out.resize(6, n);
  const Eigen::Vector3d tip = fk.tool.translation();
  for (int i = 0; i < n; ++i) {
    const Transform& motion = fk.motion[static_cast<std::size_t>(i)];
    const Eigen::Vector3d axis = motion.linear().col(2);
    if (chain.joints()[static_cast<std::size_t>(i)].type == JointType::Revolute) {
      out.block<3, 1>(0, i) = axis.cross(tip - motion.translation());
      out.block<3, 1>(3, i) = axis;
    } else {
      out.block<3, 1>(0, i) = axis;
      out.block<3, 1>(3, i).setZero();
    }
  }
  if (frame == Frame::Tool) {
    // Same reference point (the tool origin), components rotated into the tool frame.
    const Eigen::Matrix3d rt = fk.tool.linear().transpose();
    out.topRows<3>() = (rt * out.topRows<3>()).eval();
    out.bottomRows<3>() = (rt * out.bottomRows<3>()).eval();
  }
}

void gravity_torque(const Chain& chain, const Kinematics& fk, JointVector& out) noexcept {
  const int n = chain.dof();
  out.setZero(n);
  const Eigen::Vector3d& g = chain.gravity();
  // Walk from the tip: accumulate the mass and first moment of every link beyond joint i.
  // Gravity pulls with the wrench (m g at the centre of mass); the motors hold it with the
  // opposite torque, G_i = -axis_i . ((moment - mass * o_i) x g) for a revolute joint.
  double mass = 0.0;
  Eigen::Vector3d moment = Eigen::Vector3d::Zero();  // sum m_k c_k (world)
  for (int i = n - 1; i >= 0; --i) {
    const Joint& joint = chain.joints()[static_cast<std::size_t>(i)];
    if (joint.inertial) {
      const Transform& link = fk.link[static_cast<std::size_t>(i)];
      mass += joint.inertial->mass;
      moment += joint.inertial->mass * (link * joint.inertial->com);
    }
    const Transform& motion = fk.motion[static_cast<std::size_t>(i)];
    const Eigen::Vector3d axis = motion.linear().col(2);
    if (joint.type == JointType::Revolute) {
      out[i] = -axis.dot((moment - mass * motion.translation()).cross(g));
    } else {
      out[i] = -axis.dot(mass * g);
    }
  }
}

Transform tool_pose(const Chain& chain, const Eigen::VectorXd& q) {
  check_q(chain, q);
  Kinematics fk;
  forward_kinematics(chain, q, fk);
  return fk.tool;
}

Jacobian jacobian(const Chain& chain, const Eigen::VectorXd& q, Frame frame) {
  check_q(chain, q);
  Kinematics fk;
  forward_kinematics(chain, q, fk);
  Jacobian j;
  jacobian(chain, fk, frame, j);
  return j;
}

JointVector gravity_torque(const Chain& chain, const Eigen::VectorXd& q) {
  check_q(chain, q);
  if (!chain.has_inertials()) {
    throw std::invalid_argument("robot '" + chain.name() + "' has no link inertials: no gravity torque");
  }
  Kinematics fk;
  forward_kinematics(chain, q, fk);
  JointVector g;
  gravity_torque(chain, fk, g);
  return g;
}

}  // namespace ftforce
