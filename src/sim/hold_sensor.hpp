// src/sim/hold_sensor.hpp — what the simulation measures at the hold (private to the
// simulation layer): the tool's pose, velocity and Jacobian, the wrench on the hold read from
// its constraint rows, a wall's contact, and the brakes' reaction torques.
// Room: simulation layer, its sensor. Touches MuJoCo and simulation_settings; every call
// after the constructor is noexcept and works on fixed-size buffers.
#pragma once

#include "ftforce/kinematics.hpp"
#include "ftforce/simulation_settings.hpp"
#include "ftforce/task.hpp"

#include <mujoco/mujoco.h>

#include <Eigen/Core>

#include <array>
#include <vector>

namespace ftforce::sim::detail {

using Vector6 = Eigen::Matrix<double, 6, 1>;

class HoldSensor {
 public:
  /// Names looked up in the model of build_mjcf: the tool body, the hold's equality, the
  /// wall's geom, each joint's brake.
  HoldSensor(const mjModel* m, HoldType type, const ForceTask& task);

  /// After mj_step1: the tool's pose and its Jacobian at the tool point (world frame).
  void kinematics(const mjModel* m, const mjData* d) noexcept;
  /// After mj_step2 (whose constraint forces belong to the pose kinematics() read): the
  /// wrench on the hold, the wall's contact and the brakes' reaction torques.
  void read(const mjModel* m, const mjData* d) noexcept;

  [[nodiscard]] const Eigen::Vector3d& tool_position() const noexcept { return position_; }
  [[nodiscard]] const Eigen::Matrix3d& tool_rotation() const noexcept { return rotation_; }
  /// [v; w] of the tool point, world frame, from the Jacobian and qvel at kinematics().
  [[nodiscard]] Vector6 tool_velocity(const mjData* d) const noexcept;
  /// Adds J^T w (the generalized force of a wrench w at the tool point, world frame) to qfrc.
  void add_wrench(const Vector6& w, double* qfrc) const noexcept;

  /// The wrench on the hold at the tool point, world frame: what the arm (its motors and
  /// the human's hand on the tool) pushes into it, from J^T w = -qfrc_hold (moments 0 for a
  /// point or a wall).
  [[nodiscard]] const Vector6& wrench_world() const noexcept { return wrench_; }
  /// The same in the task frame, on the task's components (m entries).
  void task_force(TaskVector& out) const noexcept;
  /// (Wall) the wall's contact exists and pushes: its normal force (N) is above 0.
  [[nodiscard]] bool in_contact() const noexcept { return normal_force_ > 0.0; }
  [[nodiscard]] double normal_force() const noexcept { return normal_force_; }
  /// Each joint's brake reaction torque (0 unless braked), dof entries.
  [[nodiscard]] const JointVector& lock_torque() const noexcept { return lock_; }
  /// MuJoCo's own efc_force of the hold's rows (3 for point, 6 for weld, none for a wall).
  [[nodiscard]] std::vector<double> hold_efc_force(const mjData* d) const;

 private:
  HoldType type_;
  ForceTask task_;
  int nv_ = 0;
  int tool_body_ = -1, hold_eq_ = -1, wall_geom_ = -1;
  std::array<int, kMaxDof> brake_eq_{};
  std::array<double, 3 * kMaxDof> jacp_{}, jacr_{};  // mj_jac's row-major 3 x nv
  Eigen::Vector3d position_ = Eigen::Vector3d::Zero();
  Eigen::Matrix3d rotation_ = Eigen::Matrix3d::Identity();
  JointVector qfrc_;
  Vector6 wrench_ = Vector6::Zero();
  double normal_force_ = 0.0;
  JointVector lock_;
};

}  // namespace ftforce::sim::detail
