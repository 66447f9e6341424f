// scenario_state.cpp — the sections of the cooperation before the fault: `q` (the pose),
// `task` (which force, in which frame, by which joints), `manipulator` and `human` (their
// shares of the force and their limits).
// Room: scenario reader. May touch chain, task, solver options, limits.
#include "scenario_sections.hpp"

#include "ftforce/scenario_schema.hpp"
#include "suggest.hpp"
#include "text.hpp"

#include <charconv>
#include <stdexcept>
#include <system_error>

namespace ftforce::sections {
namespace {

using detail::in_quotes;

std::string components_why(const ForceTask& task) {
  return "one per task component, task.components has " + std::to_string(task.components.size());
}

}  // namespace

void check_schema_keys(const Reader& r, const Item& item, std::string_view map, std::string_view form) {
  r.check_keys(item, scenario_schema::keys_of(map, form));
}

std::string joints_text(const std::vector<int>& joints) {
  std::vector<std::string> numbers;
  for (int j : joints) numbers.push_back(std::to_string(j + 1));
  std::string text = "[";  // appended: GCC 12 warns (-Wrestrict, a false positive) on "[" + join(...)
  text += detail::join(numbers);
  text += ']';
  return text;
}

int joint_ref(const Reader& r, const Item& item, const Chain& chain) {
  if (!item.node.IsScalar()) {
    r.fail(item, "expected a joint number 1.." + std::to_string(chain.dof()) + " or a joint name, got " +
                     yaml::describe(item.node));
  }
  const std::string value = item.node.Scalar();
  if (!yaml::is_string_scalar(item.node)) {
    long long number = 0;
    const char* begin = value.data();
    const char* end = value.data() + value.size();
    const auto [ptr, ec] = std::from_chars(begin, end, number);
    if (ec == std::errc{} && ptr == end) {
      if (number < 1 || number > chain.dof()) {
        r.fail(item, "joint " + value + " is out of range 1.." + std::to_string(chain.dof()));
      }
      return static_cast<int>(number - 1);
    }
  }
  const int index = chain.joint_index(value);
  if (index < 0) {
    std::vector<std::string> names;
    for (const Joint& joint : chain.joints()) names.push_back(joint.name);
    r.fail(item, "no joint " + in_quotes(value) + " in robot " + in_quotes(chain.name()) + " " +
                     detail::choices_hint(value, names, "joint numbers 1.." + std::to_string(chain.dof()) + " or names"));
  }
  return index;
}

JointVector read_q(Reader& r, const Item& item, const Chain& chain, const Units& units,
                   std::vector<std::string>& warnings) {
  const std::vector<double> values =
      r.numbers(item, static_cast<std::size_t>(chain.dof()),
                "one per joint of " + in_quotes(chain.name()) + ", which has " + std::to_string(chain.dof()));
  JointVector q(chain.dof());
  for (int i = 0; i < chain.dof(); ++i) {
    const Joint& joint = chain.joint(i);
    const bool revolute = joint.type == JointType::Revolute;
    const double value = values[static_cast<std::size_t>(i)];
    q[i] = revolute ? value * units.angle_factor : value;
    if (q[i] < joint.q_min || q[i] > joint.q_max) {
      const double factor = revolute ? units.angle_factor : 1.0;
      const std::string unit = revolute ? units.angle_name : "m";
      warnings.push_back(item.path + "[" + std::to_string(i) + "]: " + echo_number(value) + " " + unit +
                         " is outside the range of joint " + std::to_string(i + 1) + " [" +
                         echo_number(joint.q_min / factor) + ", " + echo_number(joint.q_max / factor) + "] " + unit);
    }
  }
  return q;
}

ForceTask read_task(Reader& r, const std::optional<Item>& item, const Chain& chain) {
  ForceTask task;
  task.frame = Frame::Tool;
  task.components = ForceTask::forces();
  task.joints.clear();
  if (item) {
    r.expect_map(*item, "a map with frame, components, joints, weights");
    check_schema_keys(r, *item, "task");
    if (std::optional<Item> frame = r.find(*item, "frame")) {
      task.frame = r.word(*frame, "frame", {"tool", "base"}) == "tool" ? Frame::Tool : Frame::Base;
    }
    if (std::optional<Item> components = r.find(*item, "components")) {
      const std::vector<Item> items = r.list(*components, "a list of components (fx fy fz mx my mz)");
      if (items.empty()) r.fail(*components, "the list is empty: name at least one of fx fy fz mx my mz");
      task.components.clear();
      const std::vector<std::string> valid = {"fx", "fy", "fz", "mx", "my", "mz"};
      for (const Item& element : items) {
        const Component c = *component_from_string(r.word(element, "component", valid));
        for (Component earlier : task.components) {
          if (earlier == c) r.fail(element, "component " + in_quotes(to_string(c)) + " is named twice");
          if (static_cast<int>(earlier) > static_cast<int>(c)) {
            r.fail(element, "component " + in_quotes(to_string(c)) + " comes after " + in_quotes(to_string(earlier)) +
                                "; list the components in the order fx fy fz mx my mz");
          }
        }
        task.components.push_back(c);
      }
    }
    // `all` is every joint of the chain, as an absent key (and as `faults: all`).
    std::optional<Item> joints = r.find(*item, "joints");
    if (joints && yaml::is_word(*joints, "all")) joints.reset();
    if (joints) {
      const std::vector<Item> items = r.list(*joints, "a list of joints (numbers from 1, or names), or the word all");
      if (items.empty()) {
        r.fail(*joints, "the list is empty: name the joints that produce the force (or omit the key for all)");
      }
      for (const Item& element : items) {
        const int j = joint_ref(r, element, chain);
        for (int earlier : task.joints) {
          if (earlier == j) r.fail(element, "joint " + std::to_string(j + 1) + " is named twice");
          if (earlier > j) {
            r.fail(element, "joint " + std::to_string(j + 1) + " comes after joint " + std::to_string(earlier + 1) +
                                "; list the joints in increasing order");
          }
        }
        task.joints.push_back(j);
      }
    }
    if (std::optional<Item> weights = r.find(*item, "weights")) {
      const std::size_t m = task.components.size();
      task.weights = r.numbers(*weights, m, components_why(task));
      const std::vector<Item> items = r.list(*weights, "");
      for (std::size_t i = 0; i < m; ++i) {
        if (!(task.weights[i] > 0.0)) r.fail(items[i], "a weight must be positive, got " + echo_number(task.weights[i]));
      }
    }
  }
  try {
    return resolve_task(chain, task);
  } catch (const std::invalid_argument& e) {
    r.fail(item ? item->key_line : 0, "task", e.what());
  }
}

void read_manipulator(Reader& r, const Item& item, const ForceTask& task, Cooperation& state, SolverOptions& options) {
  r.expect_map(item, "a map with force or torque (and optionally torque_limit)");
  check_schema_keys(r, item, "manipulator");
  const std::size_t m = task.components.size();
  const std::size_t nt = task.joints.size();
  std::optional<Item> force = r.find(item, "force");
  std::optional<Item> torque = r.find(item, "torque");
  if (force && torque) {
    r.fail(torque->key_line, torque->path, "give exactly one of manipulator.force and manipulator.torque, not both");
  }
  if (!force && !torque) {
    r.fail(item.key_line, item.path + ".force",
           "missing: give exactly one of manipulator.force (N, per task component) or manipulator.torque (N m, per "
           "task joint)");
  }
  const std::string joints_why = "one per task joint, task.joints " + joints_text(task.joints);
  if (force) {
    const std::vector<double> v = r.numbers(*force, m, components_why(task));
    state.manipulator_force = Eigen::Map<const Eigen::VectorXd>(v.data(), static_cast<Eigen::Index>(v.size()));
  } else {
    const std::vector<double> v = r.numbers(*torque, nt, joints_why);
    state.torque = Eigen::Map<const Eigen::VectorXd>(v.data(), static_cast<Eigen::Index>(v.size()));
  }
  if (std::optional<Item> limit = r.find(item, "torque_limit")) {
    yaml::LimitItem value(r, *limit,
                          "expected a number (every task joint), a list of symmetric limits, {min: ..., max: ...}, "
                          "or none; got ");
    limits::Spec spec;
    spec.size = nt;
    for (int j : task.joints) spec.labels.push_back("joint " + std::to_string(j + 1));
    spec.why = joints_why;
    spec.side_unit = "N m per task joint";
    const limits::Bounds bounds = limits::read(value, spec);
    if (bounds.none) {
      options.no_torque_limits = true;
    } else {
      options.torque_min = Eigen::Map<const Eigen::VectorXd>(bounds.min.data(), static_cast<Eigen::Index>(nt));
      options.torque_max = Eigen::Map<const Eigen::VectorXd>(bounds.max.data(), static_cast<Eigen::Index>(nt));
    }
  }
}

void read_human(Reader& r, const Item& item, const ForceTask& task, Cooperation& state) {
  r.expect_map(item, "a map with force and limit");
  check_schema_keys(r, item, "human");
  const std::size_t m = task.components.size();
  const std::string why = components_why(task);
  const std::vector<double> force = r.numbers(r.require(item, "force", "N, per task component"), m, why);
  state.human_force = Eigen::Map<const Eigen::VectorXd>(force.data(), static_cast<Eigen::Index>(m));
  const Item limit = r.require(item, "limit", "bound on |human force| per component, {min: [...], max: [...]} or none");
  yaml::LimitItem value(r, limit,
                        "expected a number (every component), a list of symmetric limits, {min: ..., max: ...} or "
                        "none; got ");
  limits::Spec spec;
  spec.size = m;
  for (Component c : task.components) spec.labels.emplace_back(to_string(c));
  spec.why = why;
  spec.side_unit = "N per component";
  spec.negative_hint = " (use {min: [...], max: [...]})";
  const limits::Bounds bounds = limits::read(value, spec);
  state.human_min = Eigen::Map<const Eigen::VectorXd>(bounds.min.data(), static_cast<Eigen::Index>(m));
  state.human_max = Eigen::Map<const Eigen::VectorXd>(bounds.max.data(), static_cast<Eigen::Index>(m));
}

}  // namespace ftforce::sections
