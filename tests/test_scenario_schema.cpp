// test_scenario_schema.cpp — the scenario schema (ftforce/scenario_schema.hpp) against the
// reader and the docs: the reference tables of docs/scenario-format.md are the schema's rows
// rendered, key by key both ways (an undocumented key, or a documented key the reader does not
// take, fails here); the reader checks every map of the schema against exactly its keys; the
// documented defaults are the values the library starts from.
#include "ftforce/dh_table.hpp"
#include "ftforce/number.hpp"
#include "ftforce/scenario.hpp"
#include "ftforce/scenario_schema.hpp"
#include "support/scenarios.hpp"

#include <gtest/gtest.h>

#include <fstream>
#include <map>
#include <set>
#include <sstream>
#include <string>
#include <vector>

namespace ftforce {
namespace {

namespace schema = scenario_schema;

const std::string kSource = FTFORCE_SOURCE_DIR;

std::string read_text(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream out;
  out << in.rdbuf();
  return out.str();
}

// The text between "<!-- schema: NAME -->\n" and "<!-- end schema -->" in scenario-format.md.
std::string documented_table(const std::string& name) {
  const std::string doc = read_text(kSource + "/docs/scenario-format.md");
  const std::string begin = "<!-- schema: " + name + " -->\n";
  const std::size_t at = doc.find(begin);
  if (at == std::string::npos) return "(no marker '" + begin + "' in docs/scenario-format.md)";
  const std::size_t from = at + begin.size();
  const std::size_t to = doc.find("<!-- end schema -->", from);
  if (to == std::string::npos) return "(no end marker after '" + begin + "')";
  return doc.substr(from, to - from);
}

struct DocTable {
  const char* name;
  schema::Table table;
  std::string prefix;  // what the table's key column leaves out of the key path
};

const std::vector<DocTable> kTables = {{"keys", schema::Table::Top, ""},
                                       {"robot", schema::Table::Robot, ""},
                                       {"joint", schema::Table::Joint, "robot.joints[]."},
                                       {"simulation", schema::Table::Simulation, "simulation."}};

// The key paths of a Markdown table's first column ("| `task.frame` | ..." -> "task.frame").
std::set<std::string> key_column(const std::string& table, const std::string& prefix) {
  std::set<std::string> out;
  std::istringstream lines(table);
  std::string line;
  while (std::getline(lines, line)) {
    if (line.rfind("| `", 0) != 0) continue;
    const std::size_t end = line.find('`', 3);
    out.insert(prefix + line.substr(3, end - 3));
  }
  return out;
}

TEST(ScenarioSchema, DocumentedTablesAreTheSchemaRendered) {
  for (const DocTable& t : kTables) {
    const std::string rendered = schema::markdown_table(t.table);
    EXPECT_EQ(documented_table(t.name), rendered)
        << "docs/scenario-format.md's table '" << t.name << "' is not the schema's (src/scenario_schema.cpp); "
        << "the schema's, to paste between the markers:\n" << rendered;
  }
}

TEST(ScenarioSchema, DocumentedKeysAreTheReadersKeysBothWays) {
  std::set<std::string> documented;
  for (const DocTable& t : kTables) {
    const std::set<std::string> keys = key_column(documented_table(t.name), t.prefix);
    documented.insert(keys.begin(), keys.end());
  }
  std::set<std::string> read;
  for (const schema::Key& key : schema::keys()) {
    read.insert(key.map.empty() ? std::string(key.name) : std::string(key.map) + "." + std::string(key.name));
  }
  for (const std::string& key : read) EXPECT_TRUE(documented.count(key)) << "read but not documented: " << key;
  for (const std::string& key : documented) EXPECT_TRUE(read.count(key)) << "documented but not read: " << key;
  EXPECT_GE(read.size(), 60u);  // the schema is the whole format, not a part of it
}

// A scenario with an unknown key `zzzzzz` in one map of the schema, and that map's path in
// the message (list entries numbered).
struct UnknownIn {
  std::string map;
  std::string form;
  std::string yaml;
  std::string path;
};

std::string with_unknown_key_in(const std::string& section, const std::string& base) {
  // "section:\n" -> "section:\n  zzzzzz: 1\n" (the base writes each of these maps in block style)
  const std::string from = section + ":\n";
  const std::size_t at = base.find(from);
  return base.substr(0, at + from.size()) + "  zzzzzz: 1\n" + base.substr(at + from.size());
}

std::vector<UnknownIn> unknown_key_cases() {
  const std::string base = test::kCase2Yaml + "faults: [[2]]\n";
  const std::string inline_arm =
      "robot:\n  convention: standard\n  joints:\n    - {type: revolute, a: 0.5, alpha: 0, d: 0}\n"
      "    - {type: revolute, a: 0.4, alpha: 0, d: 0}\n"
      "angle_unit: deg\nq: [10, 20]\nmanipulator: {force: [1, 1, 0]}\nhuman: {force: [0, 0, 0], limit: [5, 5, 0]}\n"
      "faults: [[1]]\n";
  const std::string sim = base + "simulation:\n";
  // The base with its `q:` line replaced by a `pose:` map of these lines.
  const auto by_pose = [&base](const std::string& lines) {
    const std::size_t at = base.find("\nq: ") + 1;
    return base.substr(0, at) + "pose:\n" + lines + base.substr(base.find('\n', at) + 1);
  };
  return {
      {"", "", base + "zzzzzz: 1\n", ""},
      {"task", "", with_unknown_key_in("task", base), "task"},
      {"manipulator", "", with_unknown_key_in("manipulator", base), "manipulator"},
      {"human", "", with_unknown_key_in("human", base), "human"},
      {"robot", "inline",
       "robot:\n  zzzzzz: 1\n  convention: standard\n  joints: []\n" + inline_arm.substr(inline_arm.find("angle_unit")),
       "robot"},
      {"robot", "urdf", "robot: {urdf: nowhere.urdf, zzzzzz: 1}\n" + base.substr(base.find("angle_unit")), "robot"},
      {"robot.joints[]", "",
       "robot:\n  convention: standard\n  joints:\n    - {type: revolute, a: 0.5, alpha: 0, d: 0, zzzzzz: 1}\n" +
           inline_arm.substr(inline_arm.find("    - {type: revolute, a: 0.4")),
       "robot.joints[0]"},
      {"simulation", "", sim + "  zzzzzz: 1\n  fault: {joints: [2]}\n", "simulation"},
      {"simulation.hold", "", sim + "  hold: {type: point, zzzzzz: 1}\n  fault: {joints: [2]}\n", "simulation.hold"},
      {"simulation.fault", "", sim + "  fault: {joints: [2], zzzzzz: 1}\n", "simulation.fault"},
      {"simulation.fault.brake", "", sim + "  fault: {joints: [2], kind: brake, brake: {zzzzzz: 1}}\n",
       "simulation.fault.brake"},
      {"simulation.human", "", sim + "  fault: {joints: [2]}\n  human: {zzzzzz: 1}\n", "simulation.human"},
      {"simulation.controller", "", sim + "  fault: {joints: [2]}\n  controller: {zzzzzz: 1}\n",
       "simulation.controller"},
      // ik's sections (src/scenario_cartesian.cpp): the tool, and a pose in place of q.
      {"tool", "", base + "tool:\n  zzzzzz: 1\n", "tool"},
      {"tool.offset", "", base + "tool: {offset: {zzzzzz: 1}}\n", "tool.offset"},
      {"tool.payload", "", base + "tool: {payload: {zzzzzz: 1}}\n", "tool.payload"},
      {"pose", "", by_pose("  position: [0.3, 0.2, 0.4]\n  zzzzzz: 1\n"), "pose"},
      {"pose.orientation", "", by_pose("  position: [0.3, 0.2, 0.4]\n  orientation: {zzzzzz: 1}\n"),
       "pose.orientation"},
  };
}

TEST(ScenarioSchema, EveryMapOfTheSchemaIsCheckedAgainstExactlyItsKeys) {
  std::set<std::pair<std::string, std::string>> covered;
  for (const UnknownIn& c : unknown_key_cases()) {
    covered.insert({c.map, c.form});
    const std::vector<std::string> keys = schema::keys_of(c.map, c.form);
    std::string list;
    for (const std::string& k : keys) list += (list.empty() ? "" : ", ") + k;
    const std::string expected =
        "(valid keys" + (c.path.empty() ? std::string() : " under " + c.path) + ": " + list + ")";
    try {
      (void)load_scenario_string(c.yaml, "case.yaml", "");
      ADD_FAILURE() << "map '" << c.map << "': no error for\n" << c.yaml;
    } catch (const ScenarioError& e) {
      EXPECT_EQ(e.key(), (c.path.empty() ? "" : c.path + ".") + "zzzzzz") << e.what();
      EXPECT_NE(e.problem().find(expected), std::string::npos) << e.what() << "\nexpected: " << expected;
    }
  }
  // Every map of the schema has its case here.
  for (const schema::Key& key : schema::keys()) {
    EXPECT_TRUE(covered.count({std::string(key.map), std::string(key.form)}))
        << "no unknown-key case for map '" << key.map << "' " << key.form;
  }
}

TEST(ScenarioSchema, AJointRowTakesTheKeysOfTheDhTable) {
  EXPECT_EQ(schema::keys_of("robot.joints[]"), dh_table::row_keys());
}

// The documented default of a number key, as the number it reads as.
double documented_default(const std::string& map, const std::string& name) {
  for (const schema::Key& key : schema::keys()) {
    if (key.map == map && key.name == name) {
      std::string text(key.default_value);
      if (text.size() >= 2 && text.front() == '`' && text.back() == '`') text = text.substr(1, text.size() - 2);
      const NumberText read = read_number(text);
      EXPECT_TRUE(read.ok) << map << "." << name << ": default '" << key.default_value << "' is not a number";
      return read.value;
    }
  }
  ADD_FAILURE() << "no key " << map << "." << name;
  return 0.0;
}

TEST(ScenarioSchema, DocumentedNumberDefaultsAreTheLibrarysDefaults) {
  const sim::Settings settings;
  const SolverOptions options;
  const std::map<std::pair<std::string, std::string>, double> defaults = {
      {{"", "tie_tolerance"}, options.tie_tolerance},
      {{"simulation", "duration"}, settings.duration},
      {{"simulation", "timestep"}, settings.timestep},
      {{"simulation", "detection_delay"}, settings.detection_delay},
      {{"simulation.hold", "stiffness"}, settings.hold.softness.stiffness},
      {{"simulation.hold", "damping"}, settings.hold.softness.damping},
      {{"simulation.hold", "friction"}, settings.hold.friction},
      {{"simulation.fault", "at"}, settings.fault.at},
      {{"simulation.fault.brake", "stiffness"}, settings.fault.brake.stiffness},
      {{"simulation.fault.brake", "damping"}, settings.fault.brake.damping},
      {{"simulation.human", "reaction_time"}, settings.human.reaction_time},
      {{"simulation.human", "time_constant"}, settings.human.time_constant},
      {{"simulation.controller", "ramp"}, settings.controller.ramp},
      {{"simulation.controller", "null_stiffness"}, settings.controller.null_stiffness},
      {{"simulation.controller", "null_damping"}, settings.controller.null_damping},
  };
  for (const auto& [key, value] : defaults) {
    EXPECT_EQ(documented_default(key.first, key.second), value) << key.first << "." << key.second;
  }
}

}  // namespace
}  // namespace ftforce
