// ftforce/chain.hpp — the robot model: an immutable serial chain of revolute and
// prismatic joints, with limits and optional link inertials.
// Room: model layer. Depends on Eigen only; knows nothing of tasks, faults or I/O.
// Every joint moves about the z axis of its own "motion frame"; DH tables (both
// conventions) and URDF joints are all reduced to that one shape, so kinematics has
// a single code path.
#pragma once

#include <Eigen/Geometry>

#include <limits>
#include <optional>
#include <string>
#include <vector>

namespace ftforce {

/// Compile-time maximum number of joints; buffers on the solve path are sized by it.
inline constexpr int kMaxDof = 7;

using Transform = Eigen::Isometry3d;

enum class JointType { Revolute, Prismatic };

/// How a DH table is read.
/// Standard (distal; Paul, Corke's RevoluteDH): A_i = Rz(theta_i) Tz(d_i) Tx(a_i) Rx(alpha_i).
/// Modified (proximal; Craig):                  A_i = Rx(alpha_{i-1}) Tx(a_{i-1}) Rz(theta_i) Tz(d_i).
enum class DhConvention { Standard, Modified };

const char* to_string(JointType type) noexcept;
const char* to_string(DhConvention convention) noexcept;

/// Mass properties of one link, expressed in that link's frame (the frame after its joint).
struct Inertial {
  double mass = 0.0;                                   ///< kg, >= 0
  Eigen::Vector3d com = Eigen::Vector3d::Zero();       ///< m, centre of mass in the link frame
  Eigen::Matrix3d inertia = Eigen::Matrix3d::Zero();   ///< kg m^2, about the centre of mass
};

/// One joint and the link it moves.
struct Joint {
  std::string name;
  JointType type = JointType::Revolute;
  /// Fixed transform from the previous link frame to this joint's motion frame; the joint
  /// rotates about (revolute) or slides along (prismatic) the motion frame's z axis.
  Transform before = Transform::Identity();
  /// Fixed transform from the moved motion frame to this joint's link frame (DH frame i).
  Transform after = Transform::Identity();
  /// Joint variable seen by the geometry = q + offset (rad or m).
  double offset = 0.0;
  double q_min = -std::numeric_limits<double>::infinity();  ///< rad or m
  double q_max = std::numeric_limits<double>::infinity();
  /// Motor torque (N m) or force (N) limits; infinite when the model states none.
  double torque_min = -std::numeric_limits<double>::infinity();
  double torque_max = std::numeric_limits<double>::infinity();
  std::optional<Inertial> inertial;   ///< empty when the model gives no mass data

  [[nodiscard]] bool has_torque_limits() const noexcept;
};

/// A tool mounted on a chain's tool frame (the flange, or a URDF tip): where its tool centre
/// point (TCP) is and what it carries. Chain::with_tool(const Tool&) applies it.
struct Tool {
  /// The TCP in the chain's tool frame. xyz_rpy() builds it from a URDF-style origin.
  Transform offset = Transform::Identity();
  /// Payload mass, kg, >= 0: the tool and whatever it holds, as one rigid body.
  double mass = 0.0;
  /// The payload's centre of mass in the TCP frame, m.
  Eigen::Vector3d com = Eigen::Vector3d::Zero();
};

/// A rigid transform from a translation (m) and roll, pitch, yaw (rad), fixed-axis X-Y-Z as
/// URDF's <origin rpy>: R = Rz(yaw) Ry(pitch) Rx(roll). Throws std::invalid_argument on a
/// value that is not finite.
[[nodiscard]] Transform xyz_rpy(const Eigen::Vector3d& xyz, const Eigen::Vector3d& rpy);

/// One row of a DH table. For DhConvention::Standard the fields are (a_i, alpha_i, d_i);
/// for Modified they are (a_{i-1}, alpha_{i-1}, d_i), as Craig lists them.
/// For a revolute joint theta = q + offset and d is fixed; for a prismatic one
/// d = q + offset and `theta` is the fixed angle.
struct DhRow {
  JointType type = JointType::Revolute;
  double a = 0.0;       ///< m
  double alpha = 0.0;   ///< rad
  double d = 0.0;       ///< m (fixed for revolute)
  double theta = 0.0;   ///< rad (fixed for prismatic)
  double offset = 0.0;  ///< rad (revolute) or m (prismatic)
};

/// The joint a DH row describes, with its motion frame placed per the convention.
Joint dh_joint(DhConvention convention, const DhRow& row, std::string name = {});

/// An immutable serial chain: base transform, joints, tool transform.
/// The constructor validates everything and throws std::invalid_argument naming the field.
class Chain {
 public:
  Chain(std::string name, std::vector<Joint> joints,
        Transform base = Transform::Identity(), Transform tool = Transform::Identity(),
        std::string description = {});

  [[nodiscard]] const std::string& name() const noexcept { return name_; }
  /// Free text for listings: convention and source of the data.
  [[nodiscard]] const std::string& description() const noexcept { return description_; }
  [[nodiscard]] int dof() const noexcept { return static_cast<int>(joints_.size()); }
  /// Joint i, 0-based.
  [[nodiscard]] const Joint& joint(int i) const { return joints_.at(static_cast<std::size_t>(i)); }
  [[nodiscard]] const std::vector<Joint>& joints() const noexcept { return joints_; }
  /// World (base) frame to the frame before joint 1.
  [[nodiscard]] const Transform& base() const noexcept { return base_; }
  /// Last link frame to the tool frame (tool centre point).
  [[nodiscard]] const Transform& tool() const noexcept { return tool_; }
  /// Gravity acceleration in the base frame, m/s^2 (default [0, 0, -9.81]).
  [[nodiscard]] const Eigen::Vector3d& gravity() const noexcept { return gravity_; }
  /// True when every link has an inertial (the gravity torque is then defined).
  [[nodiscard]] bool has_inertials() const noexcept;
  /// True when any joint has a finite torque limit.
  [[nodiscard]] bool has_torque_limits() const noexcept;
  /// 0-based index of the joint with this name, or -1.
  [[nodiscard]] int joint_index(const std::string& joint_name) const noexcept;

  /// A copy with another tool transform (chains are immutable; this replaces the TCP).
  [[nodiscard]] Chain with_tool(const Transform& tool) const;
  /// A copy with `tool` mounted on the current tool frame: the new tool frame (the task
  /// frame `tool`, the TCP) is tool() * tool.offset, and the payload joins the last link's
  /// inertial as a point mass (rigidly attached, so the gravity torque, and any dynamics
  /// built from the inertials, include it). A payload with mass > 0 needs every link's
  /// inertial (has_inertials()): without them the arm's own weight would be left out of the
  /// gravity torque, and the payload with it. Throws std::invalid_argument naming the field.
  [[nodiscard]] Chain with_tool(const Tool& tool) const;
  /// A copy with another base transform.
  [[nodiscard]] Chain with_base(const Transform& base) const;
  /// A copy with another gravity vector (base frame, m/s^2).
  [[nodiscard]] Chain with_gravity(const Eigen::Vector3d& gravity) const;

 private:
  std::string name_;
  std::string description_;
  std::vector<Joint> joints_;
  Transform base_;
  Transform tool_;
  Eigen::Vector3d gravity_{0.0, 0.0, -9.81};
};

namespace dh {
/// Chain from a standard (distal) DH table, one row per joint.
Chain standard(std::string name, const std::vector<DhRow>& rows,
               Transform base = Transform::Identity(), Transform tool = Transform::Identity(),
               std::string description = {});
/// Chain from a modified (Craig) DH table, one row per joint.
Chain modified(std::string name, const std::vector<DhRow>& rows,
               Transform base = Transform::Identity(), Transform tool = Transform::Identity(),
               std::string description = {});
}  // namespace dh

}  // namespace ftforce
