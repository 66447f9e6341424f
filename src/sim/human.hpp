// src/sim/human.hpp — the human of a simulation (private to the simulation layer): an
// impedance on the task components (stiffness, damping) around the tool's start pose, whose
// intended force follows a first-order loop (time constant) toward a target: the force
// before the fault, and from fault.at + reaction_time the force the strategy asks for,
// within the human's limits; the force they give saturates at those limits.
// Room: simulation layer, its human model. Plain Eigen, fixed size, noexcept after setup.
#pragma once

#include "ftforce/simulation_settings.hpp"
#include "ftforce/task.hpp"

#include <Eigen/Core>

#include <cstdint>

namespace ftforce::sim::detail {

class HumanModel {
 public:
  /// `force0` the human's force before the fault, `min`/`max` their limits (task order);
  /// `fault_at` s; `timestep` s.
  HumanModel(const ForceTask& task, const TaskVector& force0, const TaskVector& min, const TaskVector& max,
             const Human& settings, double fault_at, double timestep);

  /// One step at time t: `motion` the tool's displacement from its start (dx dy dz, then a
  /// rotation vector) and `rate` its velocity (v, w), both in the task frame; `target` the
  /// strategy's human force (task order). Updates force(), wanted() and at_limit().
  void update(double t, const Eigen::Matrix<double, 6, 1>& motion, const Eigen::Matrix<double, 6, 1>& rate,
              const TaskVector& target) noexcept;

  /// The force the human gives (task order), within their limits.
  [[nodiscard]] const TaskVector& force() const noexcept { return force_; }
  /// The force before the limits clip it.
  [[nodiscard]] const TaskVector& wanted() const noexcept { return wanted_; }
  /// Bit i: component i is at (within 1e-3 of) or beyond a limit.
  [[nodiscard]] std::uint32_t at_limit() const noexcept { return at_limit_; }

 private:
  ForceTask task_;
  Human settings_;
  TaskVector min_, max_, force0_;
  double react_at_ = 0.0;
  double gain_ = 1.0;        // min(1, timestep / time_constant); 1 when the time constant is 0
  TaskVector intent_;        // the human's intended force at the start pose
  TaskVector force_, wanted_;
  std::uint32_t at_limit_ = 0;
};

}  // namespace ftforce::sim::detail
