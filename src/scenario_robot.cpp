// scenario_robot.cpp — the sections that make the robot model: `angle_unit` (the unit of the
// file's angles) and `robot` (a built-in name, a URDF file, or an inline DH table).
// Room: scenario reader. May touch robots, urdf, bundled, chain, dh_table.
#include "scenario_sections.hpp"

#include "ftforce/dh_table.hpp"
#include "ftforce/robots.hpp"
#include "ftforce/urdf.hpp"
#include "suggest.hpp"
#include "text.hpp"

#include <algorithm>
#include <memory>
#include <numbers>
#include <stdexcept>
#include <string_view>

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
  check_schema_keys(r, item, "robot", "urdf");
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

// An inline joint row, as the DH table's checks ask for it (ftforce/dh_table.hpp).
class JointRow final : public dh_table::Row {
 public:
  JointRow(Reader& r, Item item) : r_(r), item_(std::move(item)) {
    r_.expect_map(item_, "a map such as {type: revolute, a: 0.5, alpha: 0, d: 0.05}");
    check_schema_keys(r_, item_, "robot.joints[]");
  }
  bool has(std::string_view key) override { return r_.find(item_, std::string(key)).has_value(); }
  JointType type() override {
    const Item type = r_.require(item_, "type", "revolute or prismatic");
    return r_.word(type, "joint type", {"revolute", "prismatic"}) == "revolute" ? JointType::Revolute
                                                                               : JointType::Prismatic;
  }
  double number(std::string_view key, const std::string& hint, AllowedInfinity allowed) override {
    return r_.number(r_.require(item_, std::string(key), hint), allowed);
  }
  std::string name(std::string_view key) override { return r_.text(at(key), "a joint name"); }
  Eigen::Vector3d vector3(std::string_view key, const std::string& why) override {
    const std::vector<double> v = r_.numbers(at(key), 3, why);
    return Eigen::Vector3d(v[0], v[1], v[2]);
  }
  std::unique_ptr<limits::Value> limit(std::string_view key) override {
    return std::make_unique<yaml::LimitItem>(r_, at(key),
                                             "expected a number (symmetric limit) or {min: ..., max: ...}, got ");
  }
  [[noreturn]] void fail(std::string_view key, const std::string& problem) override { r_.fail(at(key), problem); }
  [[noreturn]] void fail_row(const std::string& problem) override { r_.fail(item_, problem); }

 private:
  Item at(std::string_view key) const { return *r_.find(item_, std::string(key)); }
  Reader& r_;
  Item item_;
};

// The `joints` list of an inline table.
class JointTable final : public dh_table::Table {
 public:
  JointTable(Reader& r, Item item) : r_(r), item_(std::move(item)), rows_(r.list(item_, "a list of joints (one DH row each)")) {}
  std::size_t size() override { return rows_.size(); }
  std::unique_ptr<dh_table::Row> row(std::size_t i) override { return std::make_unique<JointRow>(r_, rows_[i]); }
  [[noreturn]] void fail(const std::string& problem) override { r_.fail(item_, problem); }

 private:
  Reader& r_;
  Item item_;
  std::vector<Item> rows_;
};

Robot inline_robot(Reader& r, const Item& item, const Units& units) {
  check_schema_keys(r, item, "robot", "inline");
  std::string name = "inline";
  if (std::optional<Item> n = r.find(item, "name")) name = r.text(*n, "a robot name");
  const std::string convention_text =
      r.word(r.require(item, "convention", "standard or modified"), "DH convention", {"standard", "modified"});
  const DhConvention convention = convention_text == "standard" ? DhConvention::Standard : DhConvention::Modified;
  JointTable table(r, r.require(item, "joints", "one DH row per joint"));
  try {
    Robot out{.source = {},
              .chain = dh_table::read_table(table, convention,
                                            dh_table::AngleUnit{.factor = units.angle_factor, .name = units.angle_name},
                                            name, Transform::Identity(), Transform::Identity(),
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
