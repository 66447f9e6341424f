// kinematics.cpp — one recursive pass over the chain; see kinematics.hpp.
#include "ftforce/kinematics.hpp"

#include <cmath>
#include <stdexcept>
#include <string>

namespace ftforce {
namespace {

void check_q(const Chain& chain, const Eigen::VectorXd& q) {
  if (q.size() != chain.dof()) {
    throw std::invalid_argument("q has " + std::to_string(q.size()) + " values; robot '" +
                                chain.name() + "' has " + std::to_string(chain.dof()) + " joints");
  }
  if (!q.allFinite()) throw std::invalid_argument("q has a value that is not finite");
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
    pose = pose * joint.before;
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
    pose = pose * joint.after;
    out.link[static_cast<std::size_t>(i)] = pose;
  }
  out.tool = pose * chain.tool();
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
