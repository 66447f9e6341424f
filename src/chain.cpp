// chain.cpp — building and validating the robot model (see chain.hpp).
#include "ftforce/chain.hpp"

#include <cmath>
#include <sstream>
#include <stdexcept>
#include <utility>

namespace ftforce {
namespace {

Transform rot_z(double angle) { return Transform(Eigen::AngleAxisd(angle, Eigen::Vector3d::UnitZ())); }
Transform rot_x(double angle) { return Transform(Eigen::AngleAxisd(angle, Eigen::Vector3d::UnitX())); }
Transform trans_z(double d) { return Transform(Eigen::Translation3d(0.0, 0.0, d)); }
Transform trans_x(double a) { return Transform(Eigen::Translation3d(a, 0.0, 0.0)); }

bool finite_transform(const Transform& t) { return t.matrix().allFinite(); }

// A rigid transform's rotation must be orthonormal; a scaled or sheared one would make
// every Jacobian silently wrong.
bool rigid_transform(const Transform& t) {
  const Eigen::Matrix3d r = t.linear();
  return finite_transform(t) && (r.transpose() * r - Eigen::Matrix3d::Identity()).norm() < 1e-9 &&
         r.determinant() > 0.0;
}

[[noreturn]] void fail(const std::string& chain, const std::string& field, const std::string& what) {
  throw std::invalid_argument("robot '" + chain + "': " + field + " " + what);
}

std::string joint_field(int i, const char* field) {
  std::ostringstream out;
  out << "joint " << (i + 1) << " " << field;  // 1-based in messages, as users number joints
  return out.str();
}

}  // namespace

const char* to_string(JointType type) noexcept {
  return type == JointType::Revolute ? "revolute" : "prismatic";
}

const char* to_string(DhConvention convention) noexcept {
  return convention == DhConvention::Standard ? "standard" : "modified";
}

bool Joint::has_torque_limits() const noexcept {
  return std::isfinite(torque_min) || std::isfinite(torque_max);
}

Joint dh_joint(DhConvention convention, const DhRow& row, std::string name) {
  Joint joint;
  joint.name = std::move(name);
  joint.type = row.type;
  joint.offset = row.offset;
  // The motion is Rz(q + offset) for revolute, Tz(q + offset) for prismatic. The fixed
  // parts of the DH product around it go into `before` and `after`.
  if (convention == DhConvention::Standard) {
    // A = Rz(theta) Tz(d) Tx(a) Rx(alpha)
    if (row.type == JointType::Revolute) {
      joint.after = trans_z(row.d) * trans_x(row.a) * rot_x(row.alpha);
    } else {
      joint.before = rot_z(row.theta);
      joint.after = trans_x(row.a) * rot_x(row.alpha);
    }
  } else {
    // A = Rx(alpha_{i-1}) Tx(a_{i-1}) Rz(theta) Tz(d)
    joint.before = rot_x(row.alpha) * trans_x(row.a);
    if (row.type == JointType::Revolute) {
      joint.after = trans_z(row.d);
    } else {
      joint.before = joint.before * rot_z(row.theta);
    }
  }
  return joint;
}

Chain::Chain(std::string name, std::vector<Joint> joints, Transform base, Transform tool,
             std::string description)
    : name_(std::move(name)),
      description_(std::move(description)),
      joints_(std::move(joints)),
      base_(base),
      tool_(tool) {
  if (name_.empty()) fail("(unnamed)", "name", "is empty");
  if (joints_.empty()) fail(name_, "joints", "is empty: a chain needs at least one joint");
  if (dof() > kMaxDof) {
    fail(name_, "joints", "has " + std::to_string(dof()) + " joints; at most " +
                              std::to_string(kMaxDof) + " are supported");
  }
  if (!rigid_transform(base_)) fail(name_, "base", "is not a finite rigid transform");
  if (!rigid_transform(tool_)) fail(name_, "tool", "is not a finite rigid transform");
  for (int i = 0; i < dof(); ++i) {
    Joint& joint = joints_[static_cast<std::size_t>(i)];
    if (joint.name.empty()) joint.name = "joint" + std::to_string(i + 1);
    for (int k = 0; k < i; ++k) {
      if (joints_[static_cast<std::size_t>(k)].name == joint.name) {
        fail(name_, joint_field(i, "name"), "'" + joint.name + "' is used twice");
      }
    }
    if (!rigid_transform(joint.before)) fail(name_, joint_field(i, "placement"), "is not a finite rigid transform");
    if (!rigid_transform(joint.after)) fail(name_, joint_field(i, "placement"), "is not a finite rigid transform");
    if (!std::isfinite(joint.offset)) fail(name_, joint_field(i, "offset"), "is not finite");
    if (std::isnan(joint.q_min) || std::isnan(joint.q_max) || joint.q_min > joint.q_max) {
      fail(name_, joint_field(i, "position limits"), "are not an interval [min, max]");
    }
    if (std::isnan(joint.torque_min) || std::isnan(joint.torque_max) || joint.torque_min > joint.torque_max) {
      fail(name_, joint_field(i, "torque limits"), "are not an interval [min, max]");
    }
    if (joint.inertial) {
      const Inertial& in = *joint.inertial;
      if (!std::isfinite(in.mass) || in.mass < 0.0) fail(name_, joint_field(i, "mass"), "must be finite and >= 0");
      if (!in.com.allFinite()) fail(name_, joint_field(i, "centre of mass"), "is not finite");
      if (!in.inertia.allFinite()) fail(name_, joint_field(i, "inertia"), "is not finite");
    }
  }
}

bool Chain::has_inertials() const noexcept {
  for (const Joint& joint : joints_) {
    if (!joint.inertial) return false;
  }
  return true;
}

bool Chain::has_torque_limits() const noexcept {
  for (const Joint& joint : joints_) {
    if (joint.has_torque_limits()) return true;
  }
  return false;
}

int Chain::joint_index(const std::string& joint_name) const noexcept {
  for (int i = 0; i < dof(); ++i) {
    if (joints_[static_cast<std::size_t>(i)].name == joint_name) return i;
  }
  return -1;
}

Chain Chain::with_tool(const Transform& tool) const {
  Chain copy = *this;
  if (!rigid_transform(tool)) fail(name_, "tool", "is not a finite rigid transform");
  copy.tool_ = tool;
  return copy;
}

Transform xyz_rpy(const Eigen::Vector3d& xyz, const Eigen::Vector3d& rpy) {
  if (!xyz.allFinite()) throw std::invalid_argument("xyz has a value that is not finite");
  if (!rpy.allFinite()) throw std::invalid_argument("rpy has a value that is not finite");
  Transform t = Transform::Identity();
  t.linear() = (Eigen::AngleAxisd(rpy.z(), Eigen::Vector3d::UnitZ()) *
                Eigen::AngleAxisd(rpy.y(), Eigen::Vector3d::UnitY()) *
                Eigen::AngleAxisd(rpy.x(), Eigen::Vector3d::UnitX()))
                   .toRotationMatrix();
  t.translation() = xyz;
  return t;
}

Chain Chain::with_tool(const Tool& tool) const {
  if (!rigid_transform(tool.offset)) fail(name_, "tool offset", "is not a finite rigid transform");
  if (!std::isfinite(tool.mass) || tool.mass < 0.0) fail(name_, "tool payload mass", "must be finite and >= 0");
  if (!tool.com.allFinite()) fail(name_, "tool payload centre of mass", "is not finite");
  Chain copy = *this;
  copy.tool_ = tool_ * tool.offset;
  if (tool.mass > 0.0) {
    if (!has_inertials()) {
      fail(name_, "tool payload",
           "needs the link inertials, which this model lacks: its gravity torque would leave out the arm's weight");
    }
    // A point mass rigid with the last link: merged by mass-weighted centre of mass and the
    // parallel-axis theorem, as a URDF's fixed child links are.
    Inertial& last = *copy.joints_.back().inertial;
    const Eigen::Vector3d at = copy.tool_ * tool.com;  // in the last link frame
    const double mass = last.mass + tool.mass;
    const Eigen::Vector3d com = (last.mass * last.com + tool.mass * at) / mass;
    const auto shift = [&](double m, const Eigen::Vector3d& c) {
      const Eigen::Vector3d d = c - com;
      return Eigen::Matrix3d(m * (d.squaredNorm() * Eigen::Matrix3d::Identity() - d * d.transpose()));
    };
    last.inertia = last.inertia + shift(last.mass, last.com) + shift(tool.mass, at);
    last.mass = mass;
    last.com = com;
  }
  return copy;
}

Chain Chain::with_base(const Transform& base) const {
  Chain copy = *this;
  if (!rigid_transform(base)) fail(name_, "base", "is not a finite rigid transform");
  copy.base_ = base;
  return copy;
}

Chain Chain::with_gravity(const Eigen::Vector3d& gravity) const {
  if (!gravity.allFinite()) fail(name_, "gravity", "is not finite");
  Chain copy = *this;
  copy.gravity_ = gravity;
  return copy;
}

namespace dh {
namespace {
Chain from_rows(DhConvention convention, std::string name, const std::vector<DhRow>& rows,
                Transform base, Transform tool, std::string description) {
  std::vector<Joint> joints;
  joints.reserve(rows.size());
  for (std::size_t i = 0; i < rows.size(); ++i) {
    const DhRow& row = rows[i];
    if (!std::isfinite(row.a) || !std::isfinite(row.alpha) || !std::isfinite(row.d) ||
        !std::isfinite(row.theta) || !std::isfinite(row.offset)) {
      fail(name, "DH row " + std::to_string(i + 1), "has a value that is not finite");
    }
    joints.push_back(dh_joint(convention, row));
  }
  return Chain(std::move(name), std::move(joints), base, tool, std::move(description));
}
}  // namespace

Chain standard(std::string name, const std::vector<DhRow>& rows, Transform base, Transform tool,
               std::string description) {
  return from_rows(DhConvention::Standard, std::move(name), rows, base, tool, std::move(description));
}

Chain modified(std::string name, const std::vector<DhRow>& rows, Transform base, Transform tool,
               std::string description) {
  return from_rows(DhConvention::Modified, std::move(name), rows, base, tool, std::move(description));
}
}  // namespace dh

}  // namespace ftforce
