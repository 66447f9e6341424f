// src/sim/events.hpp — what a run notices as it goes (private to the simulation layer): the
// tool leaving a wall, the human at a limit, a joint beyond its range, a motor at its torque
// limit, the tool moved from its start; the first time of each, per component or joint.
// Room: simulation layer, its events. Plain Eigen; a call allocates only when it records an
// event (a few per run at most: each condition once).
#pragma once

#include "ftforce/chain.hpp"
#include "ftforce/simulation.hpp"

#include <Eigen/Core>

#include <cstdint>
#include <vector>

namespace ftforce::sim::detail {

class EventMonitor {
 public:
  /// `chain` gives the joints' position ranges, `torque_min`/`torque_max` the motors' limits
  /// (dof entries, +-inf: none), `tool0` the tool's pose at the start.
  EventMonitor(const Chain& chain, const ForceTask& task, const Settings& settings, const JointVector& torque_min,
               const JointVector& torque_max, const Transform& tool0);

  /// The motor torque joint j can give for `asked` (clipped to its limits; an event the first
  /// time it clips).
  double motor(double t, int j, double asked);
  /// (Wall) whether the contact pushes this step. Lost when it stays lost for kContactDebounce
  /// (and at least 4 timesteps); the event's time is when it opened.
  void contact(double t, bool in_contact);
  static constexpr double kContactDebounce = 0.005;  ///< s
  /// The human's state this step: bit i of `at_limit` for component i, the force wanted;
  /// a component whose limits are equal (held fixed) is never reported.
  void human(double t, std::uint32_t at_limit, const TaskVector& wanted, const TaskVector& min, const TaskVector& max);
  void joints(double t, const JointVector& q);
  void tool(double t, const Eigen::Vector3d& position, const Eigen::Matrix3d& rotation);

  [[nodiscard]] const std::vector<Event>& events() const noexcept { return events_; }

 private:
  void add(double t, EventKind kind, int index, std::string detail);

  const Chain& chain_;
  ForceTask task_;
  MotionTolerance tolerance_;
  JointVector torque_min_, torque_max_;
  Transform tool0_;
  bool touched_ = false, left_ = false;
  double off_since_ = -1.0;          // s, when the contact last opened (-1: it is closed)
  double contact_debounce_ = kContactDebounce;
  std::uint32_t human_seen_ = 0, joint_seen_ = 0, torque_seen_ = 0;
  bool moved_ = false, turned_ = false;
  std::vector<Event> events_;
};

}  // namespace ftforce::sim::detail
