// scenario.cpp — the scenario file: YAML (yaml-cpp) to a validated Scenario. Every problem
// is one ScenarioError naming the file, the line and the key path (see scenario.hpp and
// docs/scenario-format.md). Nothing the file says is ignored: unknown keys, duplicate keys,
// extra documents and settings without effect are errors or warnings.
// Room: scenario reader. This file reads the top level and calls one function per section
// (scenario_sections.hpp) in the order of the checks; the YAML layer is yaml_reader.hpp.
#include "ftforce/scenario.hpp"

#include "ftforce/input.hpp"
#include "scenario_sections.hpp"
#include "text.hpp"
#include "yaml_reader.hpp"

#include <filesystem>
#include <utility>

namespace ftforce {
namespace {

using yaml::Item;

// The key path is the file's text (unknown keys included): escaped like quoted names. The
// problem quotes names through in_quotes already; escaping it again changes nothing there
// and keeps any other text (a URDF loader's message) on one line too.
std::string format_message(const std::string& source, int line, const std::string& key,
                           const std::string& problem) {
  std::string text = detail::printable(source);
  if (line > 0) {
    text += ':';  // appended: GCC 12 warns (-Wrestrict, a false positive) on ":" + std::to_string(line)
    text += std::to_string(line);
  }
  text += ": ";
  if (!key.empty()) text += detail::printable(detail::shortened(key)) + ": ";
  return text + detail::printable(problem);
}

Scenario read(const std::string& text, const std::string& source, const std::string& base_dir) {
  yaml::Reader r(source);
  Item root = r.load(text);
  if (root.node.IsNull()) {
    r.fail(0, "", "the scenario is empty; it needs the keys robot, angle_unit, q, manipulator, human, faults");
  }
  if (!root.node.IsMap()) {
    r.fail(root.line, "", "expected a map of keys (robot, q, ...) at the top, got " + yaml::describe(root.node));
  }
  root.line = root.key_line = 0;  // missing top-level keys have no line
  sections::check_schema_keys(r, root, "");

  // The required keys first, so that a file missing several names the first of them.
  const Item robot_item =
      r.require(root, "robot", "a built-in name such as puma560, an inline DH table or {urdf: PATH}");
  // The pose is either q or (ftforce/ik.hpp) a TCP pose inverse kinematics turns into q.
  const std::optional<Item> pose_item = r.find(root, "pose");
  const std::optional<Item> q_seed_item = r.find(root, "q_seed");
  if (pose_item) {
    if (const std::optional<Item> q = r.find(root, "q")) {
      r.fail(q->key_line, "q", "give q or pose, not both (pose is turned into q by inverse kinematics)");
    }
  } else if (q_seed_item) {
    r.fail(q_seed_item->key_line, "q_seed", "seeds the inverse kinematics of pose:, which is not given (q is used as written)");
  }
  const std::optional<Item> q_item =
      pose_item ? std::nullopt
                : std::optional<Item>(r.require(root, "q", "the joint positions before the fault, one per joint, or pose: {position: [x, y, z], ...}"));
  const Item manipulator_item = r.require(root, "manipulator", "force: [...] or torque: [...]");
  const Item human_item = r.require(root, "human", "force: [...] and limit: [...]");
  const Item faults_item = r.require(root, "faults", "a list of locked-joint sets such as [[2]], or all");
  const sections::Units units = sections::read_angle_unit(r, root);

  sections::Robot robot = sections::read_robot(r, robot_item, units, base_dir);
  std::vector<std::string> warnings = std::move(robot.warnings);  // the URDF's, then q's, then the others
  std::optional<Tool> tool;
  if (const std::optional<Item> tool_item = r.find(root, "tool")) {
    tool = sections::read_tool(r, *tool_item, robot.chain, units);
    robot.chain = robot.chain.with_tool(*tool);
  }
  std::optional<sections::PoseQ> by_pose;
  if (pose_item) by_pose = sections::read_pose(r, *pose_item, q_seed_item, robot.chain, units, warnings);
  const JointVector q = by_pose ? by_pose->q : sections::read_q(r, *q_item, robot.chain, units, warnings);
  ForceTask task = sections::read_task(r, r.find(root, "task"), robot.chain);

  Scenario s{.source = source,
             .robot = std::move(robot.source),
             .chain = std::move(robot.chain),
             .angle_unit = units.unit,
             .task = std::move(task),
             .state = {},
             .options = {},
             .faults = {},
             .all_single_faults = false,
             .faults_up_to = 0,
             .strategies = {},
             .warnings = {},
             .unreachable_is_error = false,
             .manipulator_force_line = 0,
             .largest = {},
             .tool = tool,
             .pose = {},
             .notes = {},
             .simulation = {}};
  if (by_pose) {
    s.pose = std::move(by_pose->goal);
    s.notes.push_back(std::move(by_pose->note));
  }
  s.state.q = q;
  sections::read_manipulator(r, manipulator_item, s.task, s.state, s.options);
  sections::read_human(r, human_item, s.task, s.state);
  sections::Faults faults = sections::read_faults(r, faults_item, s.chain, s.task);
  s.faults = std::move(faults.sets);
  s.all_single_faults = faults.all_single;
  s.faults_up_to = faults.up_to;
  s.strategies = sections::read_strategies(r, r.find(root, "strategies"));
  sections::read_policies(r, root, s.chain, s);
  if (std::optional<Item> force = r.find(manipulator_item, "force")) s.manipulator_force_line = force->line;
  if (std::optional<Item> simulation = r.find(root, "simulation")) {
    s.simulation = sections::read_simulation(r, *simulation, s.chain, s.task);
  }
  s.largest = r.largest();
  s.warnings.insert(s.warnings.begin(), warnings.begin(), warnings.end());
  return s;
}

}  // namespace

ScenarioError::ScenarioError(std::string source, int line, std::string key, std::string problem)
    : std::runtime_error(format_message(source, line, key, problem)),
      source_(std::move(source)),
      line_(line),
      key_(std::move(key)),
      problem_(std::move(problem)) {}

const char* to_string(AngleUnit unit) noexcept { return unit == AngleUnit::Degree ? "deg" : "rad"; }

Scenario load_scenario_string(const std::string& yaml, const std::string& source_name, const std::string& base_dir) {
  return read(yaml, source_name, base_dir);
}

Scenario load_scenario_file(const std::string& path) {
  std::string text;
  try {
    text = read_input_file(path);
  } catch (const std::exception& e) {  // InputError, or a bad FTFORCE_MAX_INPUT_BYTES
    const std::string problem = e.what();
    throw ScenarioError(path, 0, "", "cannot read the scenario: " + (problem == "is a directory" ? "it is a directory" : problem));
  }
  const std::filesystem::path parent = std::filesystem::path(path).parent_path();
  return load_scenario_string(text, path, parent.empty() ? std::string(".") : parent.string());
}

}  // namespace ftforce
