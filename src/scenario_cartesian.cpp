// scenario_cartesian.cpp — the scenario's Cartesian sections: `tool` (the TCP offset and the
// payload, mounted on the chain) and `pose` (where the TCP is, turned into q by inverse
// kinematics) with its `q_seed`.
// Room: ik's sections of the scenario reader (the reader's style: one function per section,
// every problem a ScenarioError at the key's line). May touch chain, ik, cartesian.
#include "scenario_sections.hpp"

#include "ftforce/cartesian.hpp"
#include "text.hpp"

#include <cmath>
#include <sstream>
#include <stdexcept>

namespace ftforce::sections {
namespace {

Eigen::Vector3d vector3(Reader& r, const Item& item, const std::string& why, double factor = 1.0) {
  const std::vector<double> v = r.numbers(item, 3, why);
  return Eigen::Vector3d(v[0], v[1], v[2]) * factor;
}

// The attempts the scenario's inverse kinematics makes: a count, not a time budget, so that a
// file gives the same q on every machine (IkOptions: time_budget 0 is reproducible bit for bit).
constexpr int kPoseAttempts = 200;

std::string q_text(const JointVector& q, const Chain& chain, const Units& units) {
  std::string text = "[";
  for (int i = 0; i < q.size(); ++i) {
    const bool revolute = chain.joint(i).type == JointType::Revolute;
    std::ostringstream value;
    value.precision(10);
    value << (revolute ? q[i] / units.angle_factor : q[i]);
    text += (i > 0 ? ", " : "") + value.str();
  }
  bool prismatic = false;
  for (const Joint& joint : chain.joints()) prismatic = prismatic || joint.type == JointType::Prismatic;
  return text + "] " + units.angle_name + (prismatic ? " (prismatic joints in m)" : "");
}

}  // namespace

Tool read_tool(Reader& r, const Item& item, const Chain& chain, const Units& units) {
  r.expect_map(item, "a map {offset: {xyz: [x, y, z], rpy: [r, p, y]}, payload: {mass: kg, com: [x, y, z]}}");
  check_schema_keys(r, item, "tool");
  Tool tool;
  if (std::optional<Item> offset = r.find(item, "offset")) {
    r.expect_map(*offset, "a map {xyz: [x, y, z], rpy: [r, p, y]}");
    check_schema_keys(r, *offset, "tool.offset");
    Eigen::Vector3d xyz = Eigen::Vector3d::Zero();
    Eigen::Vector3d rpy = Eigen::Vector3d::Zero();
    if (std::optional<Item> v = r.find(*offset, "xyz")) xyz = vector3(r, *v, "x, y, z of the TCP in the flange frame, m");
    if (std::optional<Item> v = r.find(*offset, "rpy")) {
      rpy = vector3(r, *v, "roll, pitch, yaw in " + units.angle_name + ", fixed axes X-Y-Z as URDF", units.angle_factor);
    }
    tool.offset = xyz_rpy(xyz, rpy);
  }
  if (std::optional<Item> payload = r.find(item, "payload")) {
    r.expect_map(*payload, "a map {mass: kg, com: [x, y, z]}");
    check_schema_keys(r, *payload, "tool.payload");
    const Item mass = r.require(*payload, "mass", "kg, >= 0");
    tool.mass = r.number(mass);
    if (tool.mass < 0.0) r.fail(mass, "must be >= 0 (kg), got " + echo_number(tool.mass));
    if (std::optional<Item> com = r.find(*payload, "com")) {
      tool.com = vector3(r, *com, "the centre of mass in the TCP frame, m");
    }
    if (tool.mass > 0.0 && !chain.has_inertials()) {
      r.fail(mass, "a payload needs the link masses of the robot model, which " + detail::in_quotes(chain.name()) +
                       " lacks (its gravity torque would leave out the arm's own weight)");
    }
  }
  return tool;
}

PoseQ read_pose(Reader& r, const Item& item, const std::optional<Item>& seed_item, const Chain& chain,
                const Units& units, std::vector<std::string>& warnings) {
  r.expect_map(item, "a map {position: [x, y, z], orientation: {quaternion: [qx, qy, qz, qw]} or {rpy: [r, p, y]}, keep: [...]}");
  check_schema_keys(r, item, "pose");
  Scenario::PoseGoal goal;
  goal.line = item.key_line;
  const Eigen::Vector3d position =
      vector3(r, r.require(item, "position", "x, y, z of the TCP in the base frame, m"), "x, y, z of the TCP in the base frame, m");
  Eigen::Quaterniond orientation = Eigen::Quaterniond::Identity();
  goal.position_only = true;
  if (std::optional<Item> o = r.find(item, "orientation")) {
    r.expect_map(*o, "a map {quaternion: [qx, qy, qz, qw]} or {rpy: [r, p, y]}");
    check_schema_keys(r, *o, "pose.orientation");
    const std::optional<Item> quaternion = r.find(*o, "quaternion");
    const std::optional<Item> rpy = r.find(*o, "rpy");
    if (quaternion && rpy) r.fail(rpy->key_line, rpy->path, "give quaternion or rpy, not both");
    if (!quaternion && !rpy) r.fail(*o, "needs quaternion: [qx, qy, qz, qw] or rpy: [r, p, y]");
    if (quaternion) {
      const std::vector<double> v = r.numbers(*quaternion, 4, "qx, qy, qz, qw, ROS order");
      try {
        orientation = cartesian::unit_quaternion(v[0], v[1], v[2], v[3], "the quaternion");
      } catch (const std::invalid_argument& e) {
        r.fail(*quaternion, e.what());
      }
    } else {
      const Eigen::Vector3d angles =
          vector3(r, *rpy, "roll, pitch, yaw in " + units.angle_name + ", fixed axes X-Y-Z as URDF", units.angle_factor);
      orientation = Eigen::Quaterniond(xyz_rpy(Eigen::Vector3d::Zero(), angles).linear());
    }
    goal.position_only = false;
  }
  goal.target = cartesian::pose(position, orientation);

  IkOptions options;
  options.mode = goal.position_only ? IkMode::Position : IkMode::Pose;
  options.time_budget = 0.0;
  options.max_attempts = kPoseAttempts;
  std::optional<IkSolver> solver;
  try {
    solver.emplace(chain, options);
  } catch (const std::invalid_argument& e) {
    r.fail(item, std::string("inverse kinematics cannot start: ") + e.what());
  }
  goal.seed = solver->middle();
  if (seed_item) {
    goal.seed = read_q(r, *seed_item, chain, units, warnings);
    goal.has_seed = true;
  }
  if (std::optional<Item> keep = r.find(item, "keep")) {
    for (const Item& entry : r.list(*keep, "a list of joints (numbers 1.." + std::to_string(chain.dof()) + " or names)")) {
      const int joint = joint_ref(r, entry, chain);
      if (goal.keep.contains(joint)) r.fail(entry, "joint " + std::to_string(joint + 1) + " is given twice");
      const Joint& j = chain.joint(joint);
      if (goal.seed[joint] < j.q_min || goal.seed[joint] > j.q_max) {
        r.fail(entry, "joint " + std::to_string(joint + 1) + " is kept at its " + (goal.has_seed ? "q_seed" : "middle") +
                          " value, which is outside its range");
      }
      goal.keep.add(joint);
    }
    if (goal.keep.size() == chain.dof()) r.fail(*keep, "keeps every joint: nothing is left to reach the pose");
  }
  solver->solve(goal.target, goal.seed, goal.keep, goal.ik);
  if (goal.ik.status != IkStatus::Ok) {
    std::string problem = std::string("inverse kinematics did not reach this ") +
                          (goal.position_only ? "position" : "pose") + " within the joint limits";
    if (goal.ik.beyond_reach) {
      problem += " (it lies beyond the arm's reach, at most " + echo_number(solver->reach()) + " m from joint 1)";
    } else {
      problem += " in " + std::to_string(goal.ik.attempts) + " attempts (the best is " +
                 echo_number(goal.ik.position_error) + " m" +
                 (goal.position_only ? std::string{} : " and " + echo_number(goal.ik.orientation_error) + " rad") +
                 " from it)";
    }
    r.fail(goal.line, item.path, problem + "; give another pose, a q_seed near an answer, or q");
  }
  PoseQ out;
  out.q = goal.ik.q;
  out.note = "pose: inverse kinematics gave q = " + q_text(goal.ik.q, chain, units) + ", " +
             echo_number(goal.ik.position_error) + " m" +
             (goal.position_only ? std::string{} : " and " + echo_number(goal.ik.orientation_error) + " rad") +
             " from the " + (goal.position_only ? "position" : "pose");
  out.goal = std::move(goal);
  return out;
}

}  // namespace ftforce::sections
