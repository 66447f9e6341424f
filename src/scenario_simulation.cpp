// scenario_simulation.cpp — the `simulation:` section (ftforce simulate; solve, faults and
// sweep ignore it): duration and step, the hold, the fault in time, the human's response and
// the controller (docs/scenario-format.md, "simulation").
// Room: scenario reader. May touch simulation_settings (plain values, no MuJoCo).
#include "scenario_sections.hpp"

#include <algorithm>

namespace ftforce::sections {
namespace {

double duration(Reader& r, const Item& item, bool allow_zero) {
  const double value = r.number(item);
  if (allow_zero ? value < 0.0 : value <= 0.0) {
    r.fail(item, std::string("must be ") + (allow_zero ? ">= 0" : "> 0") + " s, got " + echo_number(value));
  }
  return value;
}

sim::Softness read_softness(Reader& r, const Item& map, sim::Softness out) {
  if (std::optional<Item> k = r.find(map, "stiffness")) {
    out.stiffness = r.number(*k);
    if (out.stiffness <= 0.0) r.fail(*k, "must be > 0 (1/s^2), got " + echo_number(out.stiffness));
  }
  if (std::optional<Item> b = r.find(map, "damping")) {
    out.damping = r.number(*b);
    if (out.damping < 0.0) r.fail(*b, "must be >= 0 (1/s), got " + echo_number(out.damping));
  }
  return out;
}

}  // namespace

sim::Settings read_simulation(Reader& r, const Item& item, const Chain& chain, const ForceTask& task) {
  r.expect_map(item, "a map (duration, timestep, gravity, hold, fault, detection_delay, strategy, human, controller)");
  check_schema_keys(r, item, "simulation");
  sim::Settings out;
  if (std::optional<Item> d = r.find(item, "duration")) out.duration = duration(r, *d, false);
  if (std::optional<Item> dt = r.find(item, "timestep")) {
    out.timestep = duration(r, *dt, false);
    if (out.timestep > 0.01) r.fail(*dt, "must be <= 0.01 s for a stable simulation, got " + echo_number(out.timestep));
  }
  if (out.duration / out.timestep > 1.0e7) {
    r.fail(item, "duration / timestep is " + echo_number(out.duration / out.timestep) + " steps; at most 1e7");
  }
  if (std::optional<Item> g = r.find(item, "gravity")) {
    out.gravity = r.boolean(*g);
  }
  if (std::optional<Item> hold = r.find(item, "hold")) {
    r.expect_map(*hold, "a map such as {type: point, stiffness: 1.0e5, damping: 1.0e3}");
    check_schema_keys(r, *hold, "simulation.hold");
    const std::string type =
        r.word(r.require(*hold, "type", "point, weld or wall"), "hold type", {"point", "weld", "wall"});
    out.hold.type = type == "point" ? sim::HoldType::Point : type == "weld" ? sim::HoldType::Weld : sim::HoldType::Wall;
    out.hold_given = true;
    out.hold.softness = read_softness(r, *hold, out.hold.softness);
    std::optional<Item> normal = r.find(*hold, "normal");
    std::optional<Item> friction = r.find(*hold, "friction");
    if (out.hold.type == sim::HoldType::Wall) {
      if (!normal) {
        r.fail(hold->key_line, hold->path + ".normal",
               "missing required key (the wall's normal, base frame, towards the robot)");
      }
      const std::vector<double> v = r.numbers(*normal, 3, "x, y, z in the base frame");
      const Eigen::Vector3d n(v[0], v[1], v[2]);
      if (!(n.norm() > 1e-9)) r.fail(*normal, "must not be the zero vector");
      out.hold.normal = n.normalized();
      if (friction) {
        out.hold.friction = r.number(*friction);
        if (out.hold.friction < 0.0) r.fail(*friction, "must be >= 0, got " + echo_number(out.hold.friction));
      }
    } else {
      if (normal) r.fail(*normal, "only a wall hold has a normal");
      if (friction) r.fail(*friction, "only a wall hold has a friction");
    }
    const bool moments = std::any_of(task.components.begin(), task.components.end(),
                                     [](Component c) { return static_cast<int>(c) >= 3; });
    if (moments && out.hold.type != sim::HoldType::Weld) {
      r.fail(*hold, "a " + type + " hold transmits no moment, and the task has moment components (use type: weld)");
    }
  }
  const Item fault = r.require(item, "fault", "{joints: [2], at: 0.5, kind: task_torque_loss}");
  r.expect_map(fault, "a map such as {joints: [2], at: 0.5, kind: task_torque_loss}");
  check_schema_keys(r, fault, "simulation.fault");
  const Item joints = r.require(fault, "joints", "the failing joints, e.g. [2]");
  const std::vector<Item> entries = r.list(joints, "a list of joints, e.g. [2]");
  if (entries.empty()) r.fail(joints, "the list is empty: name the failing joint(s)");
  for (const Item& entry : entries) {
    const int j = joint_ref(r, entry, chain);
    if (std::find(task.joints.begin(), task.joints.end(), j) == task.joints.end()) {
      r.fail(entry, "joint " + std::to_string(j + 1) + " does not produce the task force (task joints " +
                        joints_text(task.joints) + ")");
    }
    if (out.fault.joints.contains(j)) r.fail(entry, "joint " + std::to_string(j + 1) + " is named twice");
    out.fault.joints.add(j);
  }
  if (out.fault.joints.size() >= static_cast<int>(task.joints.size())) {
    r.fail(joints, "every task joint fails: nothing is left to compensate");
  }
  // > 0: the force before the fault is read on the steps before it.
  if (std::optional<Item> at = r.find(fault, "at")) out.fault.at = duration(r, *at, false);
  if (out.fault.at >= out.duration) {
    r.fail(r.find(fault, "at") ? r.find(fault, "at")->line : fault.line, fault.path + ".at",
           "the fault at " + echo_number(out.fault.at) + " s must come before the end (duration " +
               echo_number(out.duration) + " s)");
  }
  if (std::optional<Item> kind = r.find(fault, "kind")) {
    const std::string k = r.word(*kind, "fault kind", {"task_torque_loss", "torque_loss", "brake"});
    out.fault.kind = k == "task_torque_loss" ? sim::FaultKind::TaskTorqueLoss
                     : k == "torque_loss"    ? sim::FaultKind::TorqueLoss
                                             : sim::FaultKind::Brake;
  }
  if (std::optional<Item> brake = r.find(fault, "brake")) {
    if (out.fault.kind != sim::FaultKind::Brake) r.fail(*brake, "only kind: brake has a brake");
    r.expect_map(*brake, "a map such as {stiffness: 1.0e5, damping: 1.0e3}");
    check_schema_keys(r, *brake, "simulation.fault.brake");
    out.fault.brake = read_softness(r, *brake, out.fault.brake);
  }
  if (std::optional<Item> delay = r.find(item, "detection_delay")) out.detection_delay = duration(r, *delay, true);
  if (std::optional<Item> strategy = r.find(item, "strategy")) {
    const std::string name = r.word(*strategy, "strategy", strategy_words());
    out.strategy = *strategy_from_string(name.c_str());
  }
  if (std::optional<Item> human = r.find(item, "human")) {
    r.expect_map(*human, "a map such as {reaction_time: 0.2, time_constant: 0.1}");
    check_schema_keys(r, *human, "simulation.human");
    if (std::optional<Item> reaction = r.find(*human, "reaction_time")) {
      out.human.reaction_time = duration(r, *reaction, true);
    }
    if (std::optional<Item> tc = r.find(*human, "time_constant")) out.human.time_constant = duration(r, *tc, true);
  }
  if (std::optional<Item> controller = r.find(item, "controller")) {
    r.expect_map(*controller, "a map such as {gravity_compensation: true, ramp: 0.0}");
    check_schema_keys(r, *controller, "simulation.controller");
    if (std::optional<Item> g = r.find(*controller, "gravity_compensation")) {
      out.controller.gravity_compensation = r.boolean(*g);
    }
    if (std::optional<Item> ramp = r.find(*controller, "ramp")) out.controller.ramp = duration(r, *ramp, true);
    if (std::optional<Item> rate = r.find(*controller, "rate")) {
      out.controller.rate = r.number(*rate);
      std::size_t steps = 1;
      switch (sim::control_rate_fit(out.controller.rate, out.timestep, steps)) {
        case sim::RateFit::Fits: break;
        case sim::RateFit::NotPositive: r.fail(*rate, "must be > 0 Hz, got " + echo_number(out.controller.rate));
        case sim::RateFit::FasterThanPhysics:
          r.fail(*rate, echo_number(out.controller.rate) + " Hz is faster than the physics (timestep " +
                            echo_number(out.timestep) + " s: at most " + echo_number(1.0 / out.timestep) + " Hz)");
        case sim::RateFit::NotWholeSteps:
          r.fail(*rate, "1 / rate = " + echo_number(1.0 / out.controller.rate) +
                            " s is not a whole number of timesteps (" + echo_number(out.timestep) + " s)");
      }
    }
    if (std::optional<Item> ns = r.find(*controller, "null_space")) out.controller.null_space = r.boolean(*ns) ? 1 : 0;
    if (std::optional<Item> k = r.find(*controller, "null_stiffness")) {
      out.controller.null_stiffness = r.number(*k);
      if (out.controller.null_stiffness < 0.0) {
        r.fail(*k, "must be >= 0 N m/rad, got " + echo_number(out.controller.null_stiffness));
      }
    }
    if (std::optional<Item> b = r.find(*controller, "null_damping")) {
      out.controller.null_damping = r.number(*b);
      if (out.controller.null_damping < 0.0) {
        r.fail(*b, "must be >= 0 N m s/rad, got " + echo_number(out.controller.null_damping));
      }
    }
  }
  return out;
}

}  // namespace ftforce::sections
