// ftforce/kinematics.hpp — forward kinematics, the geometric Jacobian and the gravity torque.
// Room: kinematics layer. Reads a Chain, writes into caller-owned fixed-size buffers;
// the functions taking a `Kinematics&` are noexcept and never allocate.
#pragma once

#include "ftforce/chain.hpp"

#include <Eigen/Core>

#include <array>

namespace ftforce {

/// Which frame a Jacobian, a force or a wrench is expressed in.
/// Base: the chain's base (world) frame, as Corke's jacob0. Tool: the tool frame, as jacobn.
enum class Frame { Base, Tool };
const char* to_string(Frame frame) noexcept;

/// n-vector of joint values, n <= kMaxDof, stored inline (no heap).
using JointVector = Eigen::Matrix<double, Eigen::Dynamic, 1, 0, kMaxDof, 1>;
/// Geometric Jacobian, 6 x n, rows [vx vy vz wx wy wz], stored inline (no heap).
using Jacobian = Eigen::Matrix<double, 6, Eigen::Dynamic, 0, 6, kMaxDof>;

/// Result of one forward pass (all poses in the base/world frame). Plain buffers: fill it
/// with forward_kinematics and read the fields.
struct Kinematics {
  int dof = 0;
  /// Pose of joint i's motion frame: its z axis is the joint axis, its origin on the axis.
  std::array<Transform, kMaxDof> motion{};
  /// Pose of link frame i (for DH chains, DH frame i).
  std::array<Transform, kMaxDof> link{};
  /// Pose of the tool frame.
  Transform tool = Transform::Identity();
};

/// Forward kinematics at q (rad or m, 0-based joint order). Precondition: q.size() == dof.
void forward_kinematics(const Chain& chain, const Eigen::Ref<const Eigen::VectorXd>& q,
                        Kinematics& out) noexcept;

/// Geometric Jacobian (6 x n) from a forward pass: rows [v; w] of the tool origin,
/// expressed in `frame`. tau = J^T F maps a wrench F at the tool (same frame) to torques.
void jacobian(const Chain& chain, const Kinematics& fk, Frame frame, Jacobian& out) noexcept;

/// Gravity torque G(q) (n): the joint torques the motors must give to hold the arm still
/// against gravity, G = dV/dq with V the potential energy. Precondition: chain.has_inertials().
void gravity_torque(const Chain& chain, const Kinematics& fk, JointVector& out) noexcept;

// Convenience forms for set-up code and tests; they check sizes and throw std::invalid_argument.
[[nodiscard]] Transform tool_pose(const Chain& chain, const Eigen::VectorXd& q);
[[nodiscard]] Jacobian jacobian(const Chain& chain, const Eigen::VectorXd& q, Frame frame);
[[nodiscard]] JointVector gravity_torque(const Chain& chain, const Eigen::VectorXd& q);

}  // namespace ftforce
