// src/sim/events.cpp — EventMonitor (sim/events.hpp). Room: simulation layer, its events.
#include "events.hpp"

#include <Eigen/Geometry>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <string>

namespace ftforce::sim::detail {
namespace {

std::string number(double v) {
  char buffer[32];
  std::snprintf(buffer, sizeof buffer, "%.4g", v);
  return buffer;
}

const char* unit_of(const Chain& chain, int j) { return chain.joint(j).type == JointType::Revolute ? "rad" : "m"; }
const char* torque_unit_of(const Chain& chain, int j) {
  return chain.joint(j).type == JointType::Revolute ? "N m" : "N";
}

}  // namespace

EventMonitor::EventMonitor(const Chain& chain, const ForceTask& task, const Settings& settings,
                           const JointVector& torque_min, const JointVector& torque_max, const Transform& tool0)
    : chain_(chain), task_(task), tolerance_(settings.motion_tolerance), torque_min_(torque_min),
      torque_max_(torque_max), tool0_(tool0) {
  contact_debounce_ = std::max(kContactDebounce, 4.0 * settings.timestep);
  events_.reserve(16);
}

void EventMonitor::add(double t, EventKind kind, int index, std::string detail) {
  events_.push_back(Event{t, kind, index, std::move(detail)});
}

double EventMonitor::motor(double t, int j, double asked) {
  const double given = std::clamp(asked, torque_min_[j], torque_max_[j]);
  if (given != asked && (torque_seen_ & (1u << j)) == 0) {
    torque_seen_ |= 1u << j;
    add(t, EventKind::TorqueAtLimit, j,
        "joint " + std::to_string(j + 1) + "'s motor is asked for " + number(asked) + " " + torque_unit_of(chain_, j) +
            " and gives its limit " + number(given) + " " + torque_unit_of(chain_, j));
  }
  return given;
}

void EventMonitor::contact(double t, bool in_contact) {
  if (in_contact) {
    touched_ = true;
    off_since_ = -1.0;
    return;
  }
  if (!touched_ || left_) return;
  if (off_since_ < 0.0) off_since_ = t;
  // Lost when it stays lost: a rigid contact pressed by a fraction of a micrometre opens for
  // a step as the tool creeps along it, which is no loss of the wall.
  if (t - off_since_ >= contact_debounce_ - 1e-12) {
    left_ = true;
    add(off_since_, EventKind::ContactLost, -1,
        "the tool left the wall (its contact force fell to 0 and stayed there for " +
            number(contact_debounce_ * 1000.0) + " ms)");
  }
}

void EventMonitor::human(double t, std::uint32_t at_limit, const TaskVector& wanted, const TaskVector& min,
                         const TaskVector& max) {
  const std::uint32_t fresh = at_limit & ~human_seen_;
  if (fresh == 0) return;
  for (Eigen::Index i = 0; i < wanted.size(); ++i) {
    if ((fresh & (1u << i)) == 0) continue;
    human_seen_ |= 1u << i;
    if (!(max[i] > min[i])) continue;  // a component the human holds fixed (min = max) is always at it
    const Component c = task_.components[static_cast<std::size_t>(i)];
    const char* unit = static_cast<int>(c) >= 3 ? "N m" : "N";
    const bool high = std::abs(wanted[i] - max[i]) <= std::abs(wanted[i] - min[i]);
    const double limit = high ? max[i] : min[i];
    const bool beyond = high ? wanted[i] > limit : wanted[i] < limit;
    add(t, EventKind::HumanAtLimit, static_cast<int>(i),
        std::string("the human's ") + to_string(c) + " is at its " + (high ? "upper" : "lower") + " limit " +
            number(limit) + " " + unit +
            (beyond ? std::string(" (wants ") + number(wanted[i]) + " " + unit + ")" : std::string()));
  }
}

void EventMonitor::joints(double t, const JointVector& q) {
  for (int j = 0; j < chain_.dof(); ++j) {
    if ((joint_seen_ & (1u << j)) != 0) continue;
    const Joint& joint = chain_.joint(j);
    if (q[j] >= joint.q_min && q[j] <= joint.q_max) continue;
    joint_seen_ |= 1u << j;
    const double limit = q[j] < joint.q_min ? joint.q_min : joint.q_max;
    add(t, EventKind::JointAtLimit, j,
        "joint " + std::to_string(j + 1) + " at " + number(q[j]) + " " + unit_of(chain_, j) + ", beyond its " +
            (q[j] < joint.q_min ? "lower" : "upper") + " limit " + number(limit) + " " + unit_of(chain_, j) +
            " (the simulation does not stop it)");
  }
}

void EventMonitor::tool(double t, const Eigen::Vector3d& position, const Eigen::Matrix3d& rotation) {
  if (!moved_) {
    const double distance = (position - tool0_.translation()).norm();
    if (distance > tolerance_.position) {
      moved_ = true;
      add(t, EventKind::ToolMoved, -1,
          "the tool moved " + number(distance * 100.0) + " cm from its start (tolerance " +
              number(tolerance_.position * 100.0) + " cm)");
    }
  }
  if (!turned_) {
    const double angle = Eigen::AngleAxisd(tool0_.linear().transpose() * rotation).angle();
    if (angle > tolerance_.orientation) {
      turned_ = true;
      constexpr double kDeg = 180.0 / 3.14159265358979323846;
      add(t, EventKind::ToolMoved, -1,
          "the tool turned " + number(angle * kDeg) + " deg from its start (tolerance " +
              number(tolerance_.orientation * kDeg) + " deg)");
    }
  }
}

}  // namespace ftforce::sim::detail
