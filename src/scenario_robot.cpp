// scenario_robot.cpp — the sections that make the robot model: `angle_unit` (the unit of the
// file's angles) and `robot` (a built-in name, a URDF file, or an inline DH table).
// Room: scenario reader. May touch robots, urdf, bundled, chain.
#include "scenario_sections.hpp"

#include "ftforce/robots.hpp"
#include "ftforce/urdf.hpp"
#include "suggest.hpp"
#include "text.hpp"

#include <algorithm>
#include <numbers>
#include <stdexcept>

namespace ftforce::sections {
namespace {

using detail::in_quotes;

constexpr double kDegree = std::numbers::pi / 180.0;

Robot builtin_robot(const Reader& r, const Item& item) {
  const std::string name = r.text(item, "a built-in robot name, an inline table or {urdf: PATH}");
  const std::vector<std::string>& names = robots::names();
  if (std::find(names.begin(), names.end(), name) == names.end()) {
    const std::string near = detail::nearest(name, names);
    r.fail(item, "unknown robot " + in_quotes(name) + (near.empty() ? "" : " (did you mean " + in_quotes(near) + "?)") +
                     "; built-in robots: " + detail::join(names) + "; or give an inline DH table or {urdf: PATH}");
  }
  Robot out{.source = {}, .chain = robots::by_name(name), .warnings = {}};
  out.source.kind = RobotSource::Kind::BuiltIn;
  out.source.name = name;
  return out;
}

Robot urdf_robot(const Reader& r, const Item& item, const std::string& base_dir) {
  r.check_keys(item, {"urdf", "base", "tip"});
  const Item path_item = *r.find(item, "urdf");
  const std::string path = r.text(path_item, "a URDF file: a path or a bundled file name");
  urdf::Options options;
  if (std::optional<Item> base = r.find(item, "base")) options.base_link = r.text(*base, "a link name");
  if (std::optional<Item> tip = r.find(item, "tip")) options.tip_link = r.text(*tip, "a link name");
  try {
    // A path first (relative to the scenario's folder), then a bundled file name, whose
    // entry brings the arm's base and tip where the file gives none.
    bundled::LocatedUrdf located;
    urdf::LoadReport report = urdf::load_named(path, options, base_dir, &located);
    Robot out{.source = {}, .chain = std::move(report.chain), .warnings = {}};
    out.source.kind = RobotSource::Kind::Urdf;
    out.source.name = out.chain.name();
    out.source.urdf_path = path;
    out.source.urdf_file = located.path;
    out.source.urdf_bundled = located.in_bundled_folder;
    out.source.base_link = report.base_link;
    out.source.tip_link = report.tip_link;
    for (const std::string& warning : report.warnings) out.warnings.push_back("robot.urdf: " + warning);
    return out;
  } catch (const std::invalid_argument& e) {
    // The file parsed but the request (links, joints) cannot be met.
    r.fail(item.key_line, item.path, e.what());
  } catch (const std::exception& e) {
    r.fail(path_item, e.what());
  }
}

Joint inline_joint(Reader& r, const Item& item, DhConvention convention, const Units& units) {
  r.expect_map(item, "a map such as {type: revolute, a: 0.5, alpha: 0, d: 0.05}");
  r.check_keys(item, {"type", "name", "a", "alpha", "d", "theta", "offset", "q_min", "q_max", "torque_limit",
                      "mass", "com"});
  const std::string type =
      r.word(r.require(item, "type", "revolute or prismatic"), "joint type", {"revolute", "prismatic"});
  DhRow row;
  row.type = type == "revolute" ? JointType::Revolute : JointType::Prismatic;
  const bool revolute = row.type == JointType::Revolute;
  const std::string a_hint = convention == DhConvention::Standard ? "m, a_i" : "m, a_{i-1} (modified DH)";
  const std::string alpha_hint =
      (convention == DhConvention::Standard ? "alpha_i in " : "alpha_{i-1} (modified DH) in ") + units.angle_name;
  row.a = r.number(r.require(item, "a", a_hint));
  row.alpha = r.number(r.require(item, "alpha", alpha_hint)) * units.angle_factor;
  if (revolute) {
    if (std::optional<Item> theta = r.find(item, "theta")) {
      r.fail(*theta, "a revolute joint's theta is its variable q; use 'offset' for a constant angle");
    }
    row.d = r.number(r.require(item, "d", "m"));
  } else {
    if (std::optional<Item> d = r.find(item, "d")) {
      r.fail(*d, "a prismatic joint's d is its variable q; use 'offset' for a constant length");
    }
    row.theta = r.number(r.require(item, "theta", "the fixed angle of a prismatic joint, in " + units.angle_name)) *
                units.angle_factor;
  }
  const double q_factor = revolute ? units.angle_factor : 1.0;
  if (std::optional<Item> offset = r.find(item, "offset")) row.offset = r.number(*offset) * q_factor;

  Joint joint = dh_joint(convention, row);
  if (std::optional<Item> name = r.find(item, "name")) joint.name = r.text(*name, "a joint name");
  if (std::optional<Item> q_min = r.find(item, "q_min")) {
    joint.q_min = r.number(*q_min, AllowedInfinity::Negative) * q_factor;
  }
  if (std::optional<Item> q_max = r.find(item, "q_max")) {
    joint.q_max = r.number(*q_max, AllowedInfinity::Positive) * q_factor;
  }
  if (joint.q_min > joint.q_max) {
    r.fail(item, "q_min " + echo_number(joint.q_min / q_factor) + " is greater than q_max " +
                     echo_number(joint.q_max / q_factor));
  }
  if (std::optional<Item> limit = r.find(item, "torque_limit")) {
    yaml::LimitItem value(r, *limit, "expected a number (symmetric limit) or {min: ..., max: ...}, got ");
    limits::Spec spec;
    spec.single = true;
    spec.side_unit = "N m";
    const limits::Bounds bounds = limits::read(value, spec);
    joint.torque_min = bounds.min[0];
    joint.torque_max = bounds.max[0];
  }
  std::optional<Item> mass = r.find(item, "mass");
  std::optional<Item> com = r.find(item, "com");
  if (com && !mass) r.fail(*com, "a centre of mass needs the link's mass (add 'mass')");
  if (mass) {
    Inertial inertial;
    inertial.mass = r.number(*mass);
    if (inertial.mass < 0) r.fail(*mass, "must be >= 0 kg, got " + echo_number(inertial.mass));
    if (com) {
      const std::vector<double> c = r.numbers(*com, 3, "x, y, z in m in the link frame");
      inertial.com = Eigen::Vector3d(c[0], c[1], c[2]);
    }
    joint.inertial = inertial;
  }
  return joint;
}

Robot inline_robot(Reader& r, const Item& item, const Units& units) {
  r.check_keys(item, {"name", "convention", "joints"});
  std::string name = "inline";
  if (std::optional<Item> n = r.find(item, "name")) name = r.text(*n, "a robot name");
  const std::string convention_text =
      r.word(r.require(item, "convention", "standard or modified"), "DH convention", {"standard", "modified"});
  const DhConvention convention = convention_text == "standard" ? DhConvention::Standard : DhConvention::Modified;
  const Item joints_item = r.require(item, "joints", "one DH row per joint");
  const std::vector<Item> rows = r.list(joints_item, "a list of joints (one DH row each)");
  if (rows.empty()) r.fail(joints_item, "the list is empty: a robot needs at least one joint");
  if (rows.size() > static_cast<std::size_t>(kMaxDof)) {
    r.fail(joints_item, "has " + std::to_string(rows.size()) + " joints; at most " + std::to_string(kMaxDof) +
                            " are supported");
  }
  std::vector<Joint> joints;
  int with_mass = 0;
  for (std::size_t i = 0; i < rows.size(); ++i) {
    Joint joint = inline_joint(r, rows[i], convention, units);
    if (joint.name.empty()) joint.name = "joint" + std::to_string(i + 1);
    for (std::size_t k = 0; k < joints.size(); ++k) {
      if (joints[k].name == joint.name) {
        r.fail(rows[i], "joint name " + in_quotes(joint.name) + " is already used by joint " + std::to_string(k + 1));
      }
    }
    with_mass += joint.inertial ? 1 : 0;
    joints.push_back(std::move(joint));
  }
  if (with_mass != 0 && with_mass != static_cast<int>(joints.size())) {
    for (std::size_t i = 0; i < joints.size(); ++i) {
      if (!joints[i].inertial) {
        r.fail(rows[i], "joint " + std::to_string(i + 1) +
                            " has no mass while others have one; give every link a mass (0 for massless) or none");
      }
    }
  }
  try {
    Robot out{.source = {},
              .chain = Chain(name, std::move(joints), Transform::Identity(), Transform::Identity(),
                             "inline " + convention_text + " DH table, " + r.source()),
              .warnings = {}};
    out.source.kind = RobotSource::Kind::Inline;
    out.source.name = name;
    out.source.convention = convention;
    return out;
  } catch (const std::invalid_argument& e) {
    r.fail(item.key_line, item.path, e.what());
  }
}

}  // namespace

Units read_angle_unit(const Reader& r, const Item& root) {
  const Item item =
      r.require(root, "angle_unit", "deg or rad: the unit of q and of the inline DH angles; there is no default");
  const std::string unit = r.word(item, "angle unit", {"deg", "rad"});
  return Units{.unit = unit == "deg" ? AngleUnit::Degree : AngleUnit::Radian,
               .angle_factor = unit == "deg" ? kDegree : 1.0,
               .angle_name = unit};
}

Robot read_robot(Reader& r, const Item& item, const Units& units, const std::string& base_dir) {
  if (item.node.IsScalar()) return builtin_robot(r, item);
  if (item.node.IsMap()) return r.find(item, "urdf") ? urdf_robot(r, item, base_dir) : inline_robot(r, item, units);
  r.fail(item, "expected a built-in robot name, an inline DH table or {urdf: PATH}, got " + yaml::describe(item.node));
}

}  // namespace ftforce::sections
