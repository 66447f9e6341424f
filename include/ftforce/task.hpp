// ftforce/task.hpp — the force task: which wrench components, produced by which joints,
// expressed in which frame. Room: task layer; plain data plus validation.
#pragma once

#include "ftforce/chain.hpp"
#include "ftforce/kinematics.hpp"

#include <Eigen/Core>

#include <optional>
#include <string>
#include <vector>

namespace ftforce {

/// Compile-time maximum number of task components (a full wrench).
inline constexpr int kMaxTask = 6;

/// One component of the wrench at the tool origin: forces in N, moments in N m.
enum class Component { Fx = 0, Fy, Fz, Mx, My, Mz };
const char* to_string(Component component) noexcept;
/// "fx" -> Component::Fx, ...; empty when the name is not a component.
std::optional<Component> component_from_string(const std::string& name) noexcept;

/// Vector over the task components (m <= 6), inline storage.
using TaskVector = Eigen::Matrix<double, Eigen::Dynamic, 1, 0, kMaxTask, 1>;
/// Vector over the task's force joints (nt <= kMaxDof), inline storage.
using TaskJointVector = Eigen::Matrix<double, Eigen::Dynamic, 1, 0, kMaxDof, 1>;
/// m x nt matrix, e.g. P = pinv(J_task^T), inline storage.
using TaskMatrix = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, 0, kMaxTask, kMaxDof>;

/// Which part of the wrench the cooperation must hold, and who produces it.
struct ForceTask {
  /// Frame the task forces are expressed in (the paper's tables use Frame::Tool).
  Frame frame = Frame::Tool;
  /// Wrench components in the task, in the order fx fy fz mx my mz (a subsequence).
  std::vector<Component> components{Component::Fx, Component::Fy, Component::Fz};
  /// 0-based chain joints that produce the manipulator's force, increasing; empty = all.
  std::vector<int> joints;
  /// Singular values below rank_tolerance * (largest singular value) count as zero in
  /// every pseudo-inverse. Relative, so it does not depend on the robot's scale.
  double rank_tolerance = 1e-10;
  /// Weight of each task component in every jump norm, ||W v|| with W = diag(weights):
  /// one positive finite weight per component, or empty for all 1. Mixed units (a wrench
  /// in N and N m) need them: 1 for the forces and 1/L for the moments, L a characteristic
  /// length (e.g. [1, 1, 1, 10, 10, 10] for L = 0.1 m; docs/analysis.md). The paper's
  /// strategies keep their formulas (only their norms are weighted); Strategy::Optimal
  /// minimises ||W dF||, its later stages unchanged.
  std::vector<double> weights;

  static std::vector<Component> forces() { return {Component::Fx, Component::Fy, Component::Fz}; }
  static std::vector<Component> wrench() {
    return {Component::Fx, Component::Fy, Component::Fz, Component::Mx, Component::My, Component::Mz};
  }
};

/// The task with `joints` filled in (all joints when empty), checked against the chain.
/// Throws std::invalid_argument naming the problem (unknown joint, duplicates, order...).
ForceTask resolve_task(const Chain& chain, const ForceTask& task);

}  // namespace ftforce
