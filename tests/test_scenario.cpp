// test_scenario.cpp — the scenario file (src/scenario.cpp), the reports (src/report.cpp)
// and `ftforce solve` (apps/ftforce/cmd_solve.cpp): the paper's two cases parse into
// exactly paper::case_one()/case_two(); the CLI reproduces Table 7; every kind of bad
// scenario is one ScenarioError naming the line and the key; the CLI's error contract.
#include "support/child.hpp"
#include "support/cli.hpp"

#include "ftforce/analysis.hpp"
#include "ftforce/paper.hpp"
#include "ftforce/report.hpp"
#include "ftforce/robots.hpp"
#include "ftforce/scenario.hpp"

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>


#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <numbers>
#include <sstream>
#include <string>
#include <vector>

namespace ftforce {
namespace {

namespace fs = std::filesystem;

const std::string kSource = FTFORCE_SOURCE_DIR;
const std::string kExamples = kSource + "/examples/scenarios";

// ---- helpers -----------------------------------------------------------------------------------

using test::CliRun;

// A fresh folder for one test's files.
fs::path scenario_scratch(const std::string& name) { return test::scratch_dir("test_scenario_" + name); }

// The Case II scenario as inline text; line numbers are used by the error tests.
const std::string kBase =
    "robot: puma560\n"                  // 1
    "angle_unit: deg\n"                 // 2
    "q: [25, 60, 10, 0, 0, 0]\n"        // 3
    "task:\n"                           // 4
    "  frame: tool\n"                   // 5
    "  components: [fx, fy, fz]\n"      // 6
    "  joints: [1, 2, 3]\n"             // 7
    "manipulator:\n"                    // 8
    "  force: [45, 70, 5]\n"            // 9
    "human:\n"                          // 10
    "  force: [5, 10, 5]\n"             // 11
    "  limit: [20, 20, 20]\n"           // 12
    "faults:\n"                         // 13
    "  - [2]\n";                        // 14

// kBase with one exact piece of text replaced (the piece must occur once).
std::string edit(const std::string& from, const std::string& to, const std::string& base = kBase) {
  const std::size_t at = base.find(from);
  if (at == std::string::npos || base.find(from, at + 1) != std::string::npos) {
    ADD_FAILURE() << "edit: '" << from << "' must occur exactly once";
    return base;
  }
  return base.substr(0, at) + to + base.substr(at + from.size());
}

Scenario parse(const std::string& yaml, const std::string& base_dir = kExamples) {
  return load_scenario_string(yaml, "case.yaml", base_dir);
}

// ---- the paper's two scenarios -----------------------------------------------------------

void expect_same_vector(const Eigen::Ref<const Eigen::VectorXd>& a, const Eigen::Ref<const Eigen::VectorXd>& b,
                        const char* what) {
  ASSERT_EQ(a.size(), b.size()) << what;
  for (Eigen::Index i = 0; i < a.size(); ++i) EXPECT_DOUBLE_EQ(a[i], b[i]) << what << "[" << i << "]";
}

void expect_case(const Scenario& s, const paper::CaseStudy& c) {
  EXPECT_EQ(s.chain.name(), c.chain.name());
  EXPECT_EQ(s.chain.dof(), c.chain.dof());
  const ForceTask expected_task = resolve_task(c.chain, c.task);
  EXPECT_EQ(s.task.frame, expected_task.frame);
  EXPECT_EQ(s.task.components, expected_task.components);
  EXPECT_EQ(s.task.joints, expected_task.joints);
  EXPECT_DOUBLE_EQ(s.task.rank_tolerance, expected_task.rank_tolerance);
  expect_same_vector(s.state.q, c.state.q, "q");
  expect_same_vector(s.state.torque, c.state.torque, "torque");
  expect_same_vector(s.state.manipulator_force, c.state.manipulator_force, "manipulator_force");
  expect_same_vector(s.state.human_force, c.state.human_force, "human_force");
  expect_same_vector(s.state.human_min, c.state.human_min, "human_min");
  expect_same_vector(s.state.human_max, c.state.human_max, "human_max");
  ASSERT_EQ(s.faults.size(), 1u);
  EXPECT_EQ(s.faults.front(), c.faults);
  EXPECT_EQ(s.strategies, (std::vector<Strategy>{Strategy::RobotFirst, Strategy::HumanFirst, Strategy::Optimal}));
  EXPECT_TRUE(s.warnings.empty());
}

TEST(ScenarioPaper, CaseOneParsesIntoThePapersCase) {
  const Scenario s = load_scenario_file(kExamples + "/paper_case1.yaml");
  EXPECT_EQ(s.robot.kind, RobotSource::Kind::BuiltIn);
  EXPECT_EQ(s.robot.name, "planar3");
  EXPECT_EQ(s.angle_unit, AngleUnit::Degree);
  expect_case(s, paper::case_one());
  EXPECT_FALSE(s.options.gravity);  // planar3 has no inertials
}

TEST(ScenarioPaper, CaseTwoParsesIntoThePapersCase) {
  const Scenario s = load_scenario_file(kExamples + "/paper_case2.yaml");
  EXPECT_EQ(s.robot.name, "puma560");
  expect_case(s, paper::case_two());
  EXPECT_TRUE(s.options.gravity);
  EXPECT_EQ(s.options.prefer, Prefer::Robot);
}

TEST(ScenarioPaper, CaseOneRunReproducesTables3And4) {
  const report::Report r = analysis::run(load_scenario_file(kExamples + "/paper_case1.yaml"));
  ASSERT_EQ(r.faults.size(), 1u);
  ASSERT_EQ(r.faults[0].results.size(), 3u);
  const Result& robot_first = r.faults[0].results[0];
  const Result& human_first = r.faults[0].results[1];
  // Table 3 torques [48.74, Locked, 89.32]; Table 4 [34.89, Locked, 71.26] and human [20, 20, 0].
  EXPECT_NEAR(robot_first.torque[0], 48.74, 0.01);
  EXPECT_NEAR(robot_first.torque[2], 89.32, 0.01);
  EXPECT_NEAR(robot_first.final_jump_norm, 0.0, 1e-9);
  EXPECT_NEAR(human_first.torque[0], 34.89, 0.01);
  EXPECT_NEAR(human_first.torque[2], 71.26, 0.01);
  EXPECT_NEAR(human_first.human_force[0], 20.0, 1e-9);
  EXPECT_NEAR(human_first.human_force[1], 20.0, 1e-9);
}

TEST(ScenarioCli, PaperCaseTwoJsonMatchesTable7) {
  const CliRun run = test::run_cli({"solve", kExamples + "/paper_case2.yaml", "--format", "json"});
  ASSERT_EQ(run.status, 0) << run.err;
  const nlohmann::json j = nlohmann::json::parse(run.out);
  EXPECT_EQ(j["robot"], "puma560");
  EXPECT_EQ(j["frame"], "tool");
  EXPECT_EQ(j["components"], nlohmann::json({"fx", "fy", "fz"}));
  EXPECT_EQ(j["joints"], nlohmann::json({1, 2, 3}));
  EXPECT_EQ(j["rank"], 3);
  EXPECT_NEAR(j["torque"][0].get<double>(), -11.1997, 1e-4);
  EXPECT_NEAR(j["torque"][1].get<double>(), -13.8291, 1e-4);
  EXPECT_NEAR(j["torque"][2].get<double>(), -19.3295, 1e-4);
  EXPECT_NEAR(j["task_force"][0].get<double>(), 50.0, 1e-9);
  ASSERT_EQ(j["faults"].size(), 1u);
  const nlohmann::json& fault = j["faults"][0];
  EXPECT_EQ(fault["locked"], nlohmann::json({2}));
  EXPECT_EQ(fault["rank"], 2);
  EXPECT_NEAR(fault["jump_at_fault"][0].get<double>(), 1.516, 1e-3);
  EXPECT_NEAR(fault["jump_at_fault"][1].get<double>(), -24.437, 1e-3);
  EXPECT_NEAR(fault["jump_at_fault"][2].get<double>(), 32.253, 1e-3);
  const nlohmann::json& rf = fault["strategies"]["robot_first"];
  EXPECT_NEAR(rf["final_jump_norm"].get<double>(), 0.1446, 1e-4);
  ASSERT_EQ(rf["torque"].size(), 3u);
  EXPECT_NEAR(rf["torque"][0].get<double>(), -14.643, 1e-3);
  EXPECT_TRUE(rf["torque"][1].is_null());
  EXPECT_NEAR(rf["torque"][2].get<double>(), -12.406, 1e-3);
  EXPECT_EQ(rf["status"], "degraded");
  EXPECT_EQ(rf["human_saturated"], nlohmann::json({true, false, false}));
  EXPECT_EQ(rf["torque_violation"], nlohmann::json({false, false, false}));
  for (const char* key : {"manipulator_force", "human_force", "final_jump"}) EXPECT_EQ(rf[key].size(), 3u) << key;
  const nlohmann::json& opt = fault["strategies"]["optimal"];
  EXPECT_TRUE(opt.contains("active"));
  EXPECT_EQ(opt["active"]["human"].size(), 3u);
  EXPECT_EQ(opt["active"]["joints"].size(), 3u);
  EXPECT_TRUE(opt["iterations"].is_number_integer());
  EXPECT_EQ(opt["torque_bound"], "motor");
  EXPECT_LT(opt["final_jump_norm"].get<double>(), 1e-9);
  EXPECT_FALSE(rf.contains("active"));
}

TEST(ScenarioCli, JsonHasFullDoublePrecision) {
  const CliRun run = test::run_cli({"solve", kExamples + "/paper_case2.yaml", "--format", "json"});
  ASSERT_EQ(run.status, 0) << run.err;
  const nlohmann::json j = nlohmann::json::parse(run.out);
  const report::Report r = analysis::run(load_scenario_file(kExamples + "/paper_case2.yaml"));
  EXPECT_EQ(j["torque"][0].get<double>(), r.torque[0]);  // bit for bit
  EXPECT_EQ(j["faults"][0]["strategies"]["robot_first"]["final_jump_norm"].get<double>(),
            r.faults[0].results[0].final_jump_norm);
}

TEST(ScenarioCli, TableShowsLockedJointsUnitsAndFinalJump) {
  const CliRun run = test::run_cli({"solve", kExamples + "/paper_case2.yaml"});
  ASSERT_EQ(run.status, 0) << run.err;
  EXPECT_NE(run.out.find("locked"), std::string::npos);
  EXPECT_NE(run.out.find("fx (N)"), std::string::npos);
  EXPECT_NE(run.out.find("joint 1 (N m)"), std::string::npos);
  EXPECT_NE(run.out.find("final jump |dF| = 0.1446 N"), std::string::npos) << run.out;
  EXPECT_NE(run.out.find("robot_first: degraded"), std::string::npos);
  EXPECT_EQ(run.err, "");
}

TEST(ScenarioCli, CsvHasTheHeaderAndOneRowPerFaultAndStrategy) {
  const std::string path = kExamples + "/inline_dh_arm.yaml";
  const Scenario s = load_scenario_file(path);
  const CliRun run = test::run_cli({"solve", path, "--format", "csv"});
  ASSERT_EQ(run.status, 0) << run.err;
  std::istringstream lines(run.out);
  std::string header;
  // The state before the fault comes first, as "# " comment lines.
  while (std::getline(lines, header) && header.rfind("# ", 0) == 0) {
  }
  const report::Report r = analysis::run(s);
  std::string expected;
  for (const std::string& column : report::csv_columns(r)) expected += (expected.empty() ? "" : ",") + column;
  EXPECT_EQ(header, expected);
  EXPECT_EQ(header.rfind("fault,strategy,status,rank,final_jump_norm,", 0), 0u) << header;
  std::vector<std::string> rows;
  for (std::string line; std::getline(lines, line);) rows.push_back(line);
  ASSERT_EQ(rows.size(), s.faults.size() * s.strategies.size());
  ASSERT_EQ(rows.size(), 9u);
  const std::size_t columns = report::csv_columns(r).size();
  for (const std::string& row : rows) {
    EXPECT_EQ(static_cast<std::size_t>(std::count(row.begin(), row.end(), ',')) + 1, columns) << row;
  }
  EXPECT_EQ(rows[0].rfind("2,robot_first,", 0), 0u) << rows[0];
  EXPECT_EQ(rows[8].rfind("2 3,optimal,", 0), 0u) << rows[8];
}

TEST(ScenarioCli, OutputWritesTheFileAndNothingToStdout) {
  const fs::path dir = scenario_scratch("output_ok");
  const fs::path out = dir / "result.json";
  const CliRun run = test::run_cli({"solve", kExamples + "/paper_case1.yaml", "--format", "json", "--output", out.string()});
  ASSERT_EQ(run.status, 0) << run.err;
  EXPECT_EQ(run.out, "");
  const nlohmann::json j = nlohmann::json::parse(test::read_file(out));
  EXPECT_EQ(j["robot"], "planar3");
  fs::remove_all(dir);
}

// ---- bad scenarios -------------------------------------------------------------------------------

struct BadScenario {
  const char* name;
  std::string yaml;
  int line;                      // expected line, 0 = none in the message
  std::string key;               // expected key path, "" = none
  std::vector<std::string> says; // further text the message must contain
};

void PrintTo(const BadScenario& c, std::ostream* os) { *os << c.name; }

std::vector<BadScenario> bad_scenarios() {
  return {
      {"MalformedYaml", edit("  force: [45, 70, 5]\n", "  force: [45, 70, 5\n"), 10, "", {"malformed YAML"}},
      {"BadIndentation", edit("  frame: tool\n", "  frame: tool\n   components: [fx]\n"), 6, "", {"malformed YAML"}},
      {"MissingRobot", edit("robot: puma560\n", ""), 0, "robot", {"missing required key"}},
      {"MissingAngleUnit", edit("angle_unit: deg\n", ""), 0, "angle_unit", {"missing required key", "deg or rad"}},
      {"MissingQ", edit("q: [25, 60, 10, 0, 0, 0]\n", ""), 0, "q", {"missing required key"}},
      {"MissingManipulator", edit("manipulator:\n  force: [45, 70, 5]\n", ""), 0, "manipulator", {"missing required key"}},
      {"MissingHuman", edit("human:\n  force: [5, 10, 5]\n  limit: [20, 20, 20]\n", ""), 0, "human", {"missing required key"}},
      {"MissingFaults", edit("faults:\n  - [2]\n", ""), 0, "faults", {"missing required key"}},
      {"MissingHumanLimit", edit("  limit: [20, 20, 20]\n", ""), 10, "human.limit", {"missing required key"}},
      {"UnknownTopLevelKey", edit("robot: puma560\n", "robt: puma560\n"), 1, "robt", {"unknown key 'robt'", "did you mean 'robot'"}},
      {"UnknownNestedKey", edit("  limit: [20, 20, 20]\n", "  limt: [20, 20, 20]\n"), 12, "human.limt",
       {"unknown key 'human.limt' (did you mean 'limit'?)"}},
      {"UnknownKeyWithoutNearMatch", edit("  frame: tool\n", "  frame: tool\n  zzzzzz: 1\n"), 6, "task.zzzzzz",
       {"valid keys under task: frame, components, joints"}},
      {"DuplicateKey", edit("  force: [5, 10, 5]\n", "  force: [5, 10, 5]\n  force: [5, 10, 5]\n"), 12, "human.force",
       {"given twice"}},
      {"StringWhereNumber", edit("q: [25, 60, 10, 0, 0, 0]", "q: [25, sixty, 10, 0, 0, 0]"), 3, "q[1]",
       {"expected a number", "'sixty'"}},
      {"QuotedNumber", edit("  force: [5, 10, 5]", "  force: ['5', 10, 5]"), 11, "human.force[0]", {"quoted string"}},
      {"MapWhereList", edit("q: [25, 60, 10, 0, 0, 0]", "q: {a: 1}"), 3, "q", {"expected a list", "got a map"}},
      {"ListWhereMap", edit("human:\n  force: [5, 10, 5]\n  limit: [20, 20, 20]\n", "human: [5, 10, 5]\n"), 10, "human",
       {"expected a map", "got a list"}},
      {"QWrongLength", edit("q: [25, 60, 10, 0, 0, 0]", "q: [25, 60, 10]"), 3, "q", {"needs 6 values", "got 3"}},
      {"ForceWrongLength", edit("  force: [45, 70, 5]", "  force: [45, 70]"), 9, "manipulator.force",
       {"needs 3 values", "task.components"}},
      {"TorqueWrongLength", edit("  force: [45, 70, 5]", "  torque: [1, 2, 3, 4]"), 9, "manipulator.torque",
       {"needs 3 values", "task.joints [1, 2, 3]"}},
      {"LimitWrongLength", edit("  limit: [20, 20, 20]", "  limit: [20, 20]"), 12, "human.limit", {"needs 3 values"}},
      {"JointOutOfRange", edit("  joints: [1, 2, 3]", "  joints: [1, 2, 9]"), 7, "task.joints[2]",
       {"joint 9 is out of range 1..6"}},
      {"JointZero", edit("  - [2]", "  - [0]"), 14, "faults[0][0]", {"joint 0 is out of range 1..6"}},
      {"JointNamedTwice", edit("  joints: [1, 2, 3]", "  joints: [1, 2, 2]"), 7, "task.joints[2]", {"named twice"}},
      {"JointNamedTwiceByName", edit("  joints: [1, 2, 3]", "  joints: [1, joint2, 2]"), 7, "task.joints[2]",
       {"named twice"}},
      {"JointsNotIncreasing", edit("  joints: [1, 2, 3]", "  joints: [2, 1, 3]"), 7, "task.joints[1]", {"increasing order"}},
      {"UnknownJointName", edit("  - [2]", "  - [elbow]"), 14, "faults[0][0]", {"no joint 'elbow'", "puma560"}},
      {"LockedJointOutsideTask", edit("  - [2]", "  - [5]"), 14, "faults[0][0]",
       {"joint 5 is not one of task.joints [1, 2, 3]"}},
      {"FaultJointTwice", edit("  - [2]", "  - [2, 2]"), 14, "faults[0][1]", {"joint 2 is named twice"}},
      {"FaultNotAList", edit("faults:\n  - [2]\n", "faults: [2]\n"), 13, "faults[0]", {"expected a list of the joints"}},
      {"FaultSetEmpty", edit("  - [2]", "  - []"), 14, "faults[0]", {"empty"}},
      {"FaultSetRepeated", edit("  - [2]", "  - [2]\n  - [joint2]"), 15, "faults[1]", {"same joints {2} as faults[0]"}},
      {"EmptyFaultsList", edit("faults:\n  - [2]\n", "faults: []\n"), 13, "faults", {"the list is empty"}},
      {"FaultsWrongWord", edit("faults:\n  - [2]\n", "faults: some\n"), 13, "faults", {"or the word all"}},
      {"NegativeSymmetricLimit", edit("  limit: [20, 20, 20]", "  limit: [20, -5, 20]"), 12, "human.limit[1]",
       {"must be >= 0", "-5"}},
      {"MinGreaterThanMax", edit("  limit: [20, 20, 20]", "  limit: {min: [-20, 30, -20], max: [20, 20, 20]}"), 12,
       "human.limit", {"fy: min 30 is greater than max 20"}},
      {"NaN", edit("  force: [5, 10, 5]", "  force: [.nan, 10, 5]"), 11, "human.force[0]", {".nan"}},
      {"Infinity", edit("  force: [45, 70, 5]", "  force: [45, .inf, 5]"), 9, "manipulator.force[1]",
       {"must be a finite number", ".inf"}},
      {"InfiniteQ", edit("q: [25, 60, 10, 0, 0, 0]", "q: [25, 60, -.inf, 0, 0, 0]"), 3, "q[2]", {"finite"}},
      {"UnknownRobot", edit("robot: puma560", "robot: puma650"), 1, "robot",
       {"unknown robot 'puma650'", "did you mean 'puma560'", "planar3, puma560, ur5e, panda, iiwa14"}},
      {"UnknownStrategy", kBase + "strategies: [robot_first, optimum]\n", 15, "strategies[1]",
       {"unknown strategy 'optimum'", "did you mean 'optimal'"}},
      {"StrategyTwice", kBase + "strategies: [optimal, optimal]\n", 15, "strategies[1]", {"named twice"}},
      {"EmptyStrategies", kBase + "strategies: []\n", 15, "strategies", {"empty"}},
      {"UnknownFrame", edit("  frame: tool", "  frame: world"), 5, "task.frame", {"unknown frame 'world'", "tool, base"}},
      {"UnknownComponent", edit("  components: [fx, fy, fz]", "  components: [fx, fy, fq]"), 6, "task.components[2]",
       {"unknown component 'fq'"}},
      {"ComponentsOutOfOrder", edit("  components: [fx, fy, fz]", "  components: [fy, fx, fz]"), 6,
       "task.components[1]", {"order fx fy fz mx my mz"}},
      {"UnknownAngleUnit", edit("angle_unit: deg", "angle_unit: degrees"), 2, "angle_unit",
       {"unknown angle unit 'degrees'", "did you mean 'deg'"}},
      {"UnknownPrefer", kBase + "prefer: machine\n", 15, "prefer", {"unknown prefer value 'machine'"}},
      {"NegativeTieTolerance", kBase + "tie_tolerance: -1e-7\n", 15, "tie_tolerance", {"must be >= 0"}},
      {"InfiniteTieTolerance", kBase + "tie_tolerance: .inf\n", 15, "tie_tolerance", {"finite"}},
      {"GravityNotBoolean", kBase + "gravity: 'yes'\n", 15, "gravity", {"expected true or false"}},
      {"GravityWithoutMasses",
       "robot: planar3\nangle_unit: deg\nq: [25, 90, 80]\nmanipulator: {force: [45, 70, 0]}\n"
       "human: {force: [5, 10, 0], limit: [20, 20, 0]}\nfaults: [[2]]\ngravity: true\n",
       7, "gravity", {"needs the link masses", "planar3"}},
      {"BothForceAndTorque", edit("  force: [45, 70, 5]\n", "  force: [45, 70, 5]\n  torque: [1, 2, 3]\n"), 10,
       "manipulator.torque", {"exactly one of manipulator.force and manipulator.torque"}},
      {"NeitherForceNorTorque", edit("manipulator:\n  force: [45, 70, 5]\n", "manipulator:\n  torque_limit: none\n"), 8,
       "manipulator.force", {"exactly one of manipulator.force"}},
      {"TorqueLimitMinAboveMax",
       edit("  force: [45, 70, 5]\n", "  force: [45, 70, 5]\n  torque_limit: {min: [-10, 5, -10], max: [10, 1, 10]}\n"),
       10, "manipulator.torque_limit", {"joint 2: min 5 is greater than max 1"}},
      {"TorqueLimitWrongWord", edit("  force: [45, 70, 5]\n", "  force: [45, 70, 5]\n  torque_limit: off\n"), 10,
       "manipulator.torque_limit", {"or none"}},
      {"TwoDocuments", kBase + "---\nrobot: planar3\n", 16, "", {"2 YAML documents"}},
      {"ThreeDocuments", kBase + "---\nrobot: planar3\n---\nrobot: ur5e\n", 16, "", {"the file holds 3 YAML documents"}},
      {"EmptyDocument", "# nothing here\n", 0, "", {"the scenario is empty"}},
      {"TopLevelNotAMap", "- robot\n- q\n", 1, "", {"expected a map"}},
      {"InlineUnknownConvention",
       edit("robot: puma560\n",
            "robot:\n  convention: craig\n  joints:\n    - {type: revolute, a: 0, alpha: 0, d: 0}\n"),
       2, "robot.convention", {"unknown DH convention 'craig'", "standard, modified"}},
      {"InlineMissingConvention",
       edit("robot: puma560\n", "robot:\n  joints:\n    - {type: revolute, a: 0, alpha: 0, d: 0}\n"), 1,
       "robot.convention", {"missing required key"}},
      {"InlinePrismaticWithD",
       edit("robot: puma560\n",
            "robot:\n  convention: standard\n  joints:\n    - {type: prismatic, a: 0, alpha: 0, d: 0.2}\n"),
       4, "robot.joints[0].d", {"prismatic joint's d is its variable"}},
      {"InlineUnknownJointKey",
       edit("robot: puma560\n",
            "robot:\n  convention: standard\n  joints:\n    - {type: revolute, a: 0, alpha: 0, d: 0, lenght: 1}\n"),
       4, "robot.joints[0].lenght", {"unknown key"}},
      {"InlineNegativeTorqueLimit",
       edit("robot: puma560\n",
            "robot:\n  convention: standard\n  joints:\n    - {type: revolute, a: 0.5, alpha: 0, d: 0, torque_limit: -3}\n"),
       4, "robot.joints[0].torque_limit", {"must be >= 0"}},
      {"InlineSomeMasses",
       "robot:\n  convention: standard\n  joints:\n    - {type: revolute, a: 0.5, alpha: 0, d: 0, mass: 1}\n"
       "    - {type: revolute, a: 0.4, alpha: 0, d: 0}\n"
       "angle_unit: deg\nq: [10, 20]\nmanipulator: {force: [1, 1, 0]}\nhuman: {force: [0, 0, 0], limit: [5, 5, 0]}\n"
       "faults: [[1]]\n",
       5, "robot.joints[1]", {"no mass while others have one"}},
      {"InlineJointNameTwice",
       "robot:\n  convention: standard\n  joints:\n    - {name: a, type: revolute, a: 0.5, alpha: 0, d: 0}\n"
       "    - {name: a, type: revolute, a: 0.4, alpha: 0, d: 0}\n"
       "angle_unit: deg\nq: [10, 20]\nmanipulator: {force: [1, 1, 0]}\nhuman: {force: [0, 0, 0], limit: [5, 5, 0]}\n"
       "faults: [[1]]\n",
       5, "robot.joints[1]", {"'a' is already used by joint 1"}},
      {"UrdfFileMissing", edit("robot: puma560\n", "robot: {urdf: no_such_robot.urdf}\n"), 1, "robot.urdf",
       {"no_such_robot.urdf"}},
      // The short forms (issue 20 item 5) refuse what they cannot mean, at their key and line.
      {"TaskJointsWrongWord", edit("  joints: [1, 2, 3]", "  joints: alll"), 7, "task.joints",
       {"or the word all", "got 'alll'"}},
      {"HumanLimitNegativeNumber", edit("  limit: [20, 20, 20]", "  limit: -5"), 12, "human.limit",
       {"a symmetric limit must be >= 0, got -5", "{min: [...], max: [...]}"}},
      {"HumanLimitNanNumber", edit("  limit: [20, 20, 20]", "  limit: .nan"), 12, "human.limit",
       {"must be a number, got .nan"}},
      {"HumanLimitMinusInfNumber", edit("  limit: [20, 20, 20]", "  limit: -.inf"), 12, "human.limit",
       {"only .inf, for no bound, is allowed here"}},
      {"HumanLimitWord", edit("  limit: [20, 20, 20]", "  limit: off"), 12, "human.limit",
       {"expected a number (every component), a list of symmetric limits", "or none; got 'off'"}},
      {"TorqueLimitNumberSidesMinAboveMax",
       edit("  force: [45, 70, 5]\n", "  force: [45, 70, 5]\n  torque_limit: {min: 10, max: 5}\n"), 10,
       "manipulator.torque_limit", {"torque_limit: min 10 is greater than max 5"}},
      {"TorqueLimitMixedSidesMinAboveMax",
       edit("  force: [45, 70, 5]\n", "  force: [45, 70, 5]\n  torque_limit: {min: -10, max: [10, -20, 10]}\n"), 10,
       "manipulator.torque_limit", {"joint 2: min -10 is greater than max -20"}},
      {"TorqueLimitNumberSideWrongLength",
       edit("  force: [45, 70, 5]\n", "  force: [45, 70, 5]\n  torque_limit: {min: -10, max: [10, 20]}\n"), 10,
       "manipulator.torque_limit.max", {"needs 3 values (one per task joint, task.joints [1, 2, 3]), got 2"}},
  };
}

class ScenarioBad : public testing::TestWithParam<BadScenario> {};

TEST_P(ScenarioBad, NamesTheLineAndTheKey) {
  const BadScenario& c = GetParam();
  try {
    (void)parse(c.yaml);
    FAIL() << c.name << ": no error for\n" << c.yaml;
  } catch (const ScenarioError& e) {
    const std::string message = e.what();
    SCOPED_TRACE(message);
    EXPECT_EQ(message.find('\n'), std::string::npos) << "one line";
    std::string prefix = "case.yaml";
    if (c.line > 0) prefix += ":" + std::to_string(c.line);
    prefix += ": ";
    if (!c.key.empty()) prefix += c.key + ": ";
    EXPECT_EQ(message.rfind(prefix, 0), 0u) << "expected the prefix '" << prefix << "'";
    EXPECT_EQ(e.line(), c.line);
    EXPECT_EQ(e.key(), c.key);
    EXPECT_EQ(e.source(), "case.yaml");
    for (const std::string& text : c.says) EXPECT_NE(message.find(text), std::string::npos) << "should say: " << text;
  }
}

INSTANTIATE_TEST_SUITE_P(Scenario, ScenarioBad, testing::ValuesIn(bad_scenarios()),
                         [](const testing::TestParamInfo<BadScenario>& info) { return std::string(info.param.name); });

TEST(ScenarioBadFile, UnreadableFileIsAScenarioError) {
  const std::string path = "/nonexistent/dir/case.yaml";
  try {
    (void)load_scenario_file(path);
    FAIL() << "no error";
  } catch (const ScenarioError& e) {
    EXPECT_EQ(std::string(e.what()).rfind(path + ": cannot read the scenario", 0), 0u) << e.what();
  }
  try {
    (void)load_scenario_file(kExamples);
    FAIL() << "no error for a directory";
  } catch (const ScenarioError& e) {
    EXPECT_NE(std::string(e.what()).find("is a directory"), std::string::npos) << e.what();
  }
}

TEST(ScenarioBadFile, LineNumbersCountFromTheFileStart) {
  const fs::path dir = scenario_scratch("lines");
  const fs::path path = dir / "case2.yaml";
  std::ofstream(path) << edit("  joints: [1, 2, 3]", "  joints: [1, 2, 9]");
  try {
    (void)load_scenario_file(path.string());
    FAIL() << "no error";
  } catch (const ScenarioError& e) {
    EXPECT_EQ(std::string(e.what()), path.string() + ":7: task.joints[2]: joint 9 is out of range 1..6");
  }
  fs::remove_all(dir);
}

// ---- bad input found by fuzzing (docs/testing.md, "Fuzzing") ------------------------------------

// The ScenarioError message of parse(yaml), computed in a child process with a time limit
// (support/child.hpp): for inputs that made yaml-cpp loop forever allocating. Else "no
// error", or the other exception.
std::string error_in_child(const std::string& yaml, unsigned seconds = 10) {
  return test::in_child(
      [&]() -> std::string {
        try {
          (void)parse(yaml);
        } catch (const ScenarioError& e) {
          return e.what();
        } catch (const std::exception& e) {
          return std::string("another exception: ") + e.what();
        }
        return "no error";
      },
      seconds);
}

TEST(ScenarioBadFile, StrayCommaIsMalformedYamlNotAHang) {
  // Finding 1: yaml-cpp 0.7's LoadAll pushed null documents forever on a ',' outside a flow
  // collection (jbeder/yaml-cpp#1040); the parser counts documents itself and stops there.
  EXPECT_EQ(error_in_child(",\n"), "case.yaml:1: malformed YAML: unexpected ',' (column 1)");
  EXPECT_EQ(error_in_child("[a, b],\n"), "case.yaml:1: malformed YAML: unexpected ',' (column 7)");
  EXPECT_EQ(error_in_child(kBase + "---\n,\n"), "case.yaml:16: malformed YAML: unexpected ',' (column 1)");
  // Inside a map yaml-cpp itself says what is wrong.
  EXPECT_EQ(error_in_child(edit("robot: puma560\n", "robot: puma560\n,\n")),
            "case.yaml:2: malformed YAML: end of map not found (column 1)");
}

TEST(ScenarioBadFile, ControlCharactersInKeysAndNamesAreEscaped) {
  // Finding 5: a quoted key or name may hold any character; what() stays one line, with
  // control characters escaped. key() keeps the key as the file wrote it.
  try {
    (void)parse(edit("angle_unit: deg\n", "\"ang\\nle\": deg\nangle_unit: deg\n"));
    FAIL() << "no error";
  } catch (const ScenarioError& e) {
    const std::string message = e.what();
    EXPECT_EQ(message.find_first_of("\r\n"), std::string::npos) << message;
    EXPECT_EQ(message.rfind("case.yaml:2: ang\\nle: unknown key 'ang\\nle' ", 0), 0u) << message;
    EXPECT_EQ(e.key(), "ang\nle");
  }
  try {
    (void)parse(edit("  - [2]", "  - [\"el\\x01bow\\t\"]"));
    FAIL() << "no error";
  } catch (const ScenarioError& e) {
    EXPECT_EQ(std::string(e.what()).rfind("case.yaml:14: faults[0][0]: no joint 'el\\x01bow\\t' in robot 'puma560'", 0),
              0u)
        << e.what();
  }
}

// A one-joint inline robot whose name holds the byte 0x99 (not UTF-8).
const std::string kNotUtf8 =
    "robot: {name: \"arm-\x99\", convention: standard, joints: [{type: revolute, a: 1, alpha: 0, d: 0}]}\n"
    "angle_unit: rad\nq: [0.5]\ntask: {components: [fy]}\nmanipulator: {force: [1]}\n"
    "human: {force: [0], limit: none}\nfaults: [[1]]\n";

TEST(ScenarioRun, JsonReplacesBytesThatAreNotUtf8) {
  // Finding 2: dump() threw nlohmann type_error 316 on the name (and on a Latin-1 file name).
  const report::Report r = analysis::run(load_scenario_string(kNotUtf8, "caf\xe9.yaml", kExamples));
  std::string one, both;
  ASSERT_NO_THROW(one = report::to_json(r));
  ASSERT_NO_THROW(both = report::to_json(std::vector<report::Report>{r, r}));
  const nlohmann::json j = nlohmann::json::parse(one);
  EXPECT_EQ(j["robot"], "arm-\xef\xbf\xbd");  // U+FFFD
  EXPECT_EQ(j["source"], "caf\xef\xbf\xbd.yaml");
  EXPECT_EQ(nlohmann::json::parse(both).size(), 2u);
  EXPECT_EQ(r.robot, "arm-\x99");  // the report itself keeps the bytes (the table and CSV print them)
}

TEST(ScenarioCli, JsonOfANameThatIsNotUtf8ExitsZero) {
  const fs::path dir = scenario_scratch("not_utf8");
  const fs::path scenario = dir / "arm.yaml";
  std::ofstream(scenario) << kNotUtf8;
  const CliRun run = test::run_cli({"solve", scenario.string(), "--format", "json"});
  EXPECT_EQ(run.status, 0) << run.err;
  EXPECT_EQ(run.err, "");
  EXPECT_EQ(nlohmann::json::parse(run.out)["robot"], "arm-\xef\xbf\xbd");
  // `ftforce kinematics --urdf` prints a URDF's names the same way (apps/ftforce/cmd_kinematics.cpp).
  const fs::path urdf = dir / "arm.urdf";
  std::ofstream(urdf) << "<robot name=\"arm-\x99\"><link name=\"a\"/><link name=\"b\"/><joint name=\"j\x99\" "
                         "type=\"continuous\"><parent link=\"a\"/><child link=\"b\"/></joint></robot>";
  const CliRun kinematics = test::run_cli({"kinematics", "--urdf", urdf.string(), "--q", "0.1", "--format", "json"});
  EXPECT_EQ(kinematics.status, 0) << kinematics.err;
  const nlohmann::json k = nlohmann::json::parse(kinematics.out);
  EXPECT_EQ(k["robot"], "arm-\xef\xbf\xbd");
  EXPECT_EQ(k["joint_names"], nlohmann::json({"j\xef\xbf\xbd"}));
  fs::remove_all(dir);
}

// ---- the CLI on bad input ----------------------------------------------------------------------

TEST(ScenarioCli, BadScenarioExitsTwoWithOneLineAndNoOutput) {
  const fs::path dir = scenario_scratch("bad_cli");
  const fs::path scenario = dir / "bad.yaml";
  std::ofstream(scenario) << edit("  limit: [20, 20, 20]\n", "  limt: [20, 20, 20]\n");
  const fs::path out = dir / "result.json";
  for (const bool to_file : {false, true}) {
    std::vector<std::string> args = {"solve", scenario.string(), "--format", "json"};
    if (to_file) args.insert(args.end(), {"--output", out.string()});
    test::expect_cli_error(args, {scenario.string() + ":12: human.limt: unknown key"});
    EXPECT_FALSE(fs::exists(out));
  }
  // Nothing else (no temporary file) is left in the folder either.
  EXPECT_EQ(std::distance(fs::directory_iterator(dir), fs::directory_iterator{}), 1);
  fs::remove_all(dir);
}

TEST(ScenarioCli, InfeasibleBeforeFaultExitsThreeWithTheDocumentNamingTheComponent) {
  // No answer before the fault is not bad input: the complete document, its status, exit 3.
  const fs::path dir = scenario_scratch("infeasible_cli");
  const fs::path scenario = dir / "infeasible.yaml";
  std::ofstream(scenario) << edit("  force: [5, 10, 5]", "  force: [5, 25, 5]");
  const fs::path out = dir / "result.csv";
  const std::string why = "infeasible_before_fault: the pre-fault human force fy = 25 N is outside its limit [-20, 20]";
  const test::CliRun csv = test::run_cli({"solve", scenario.string(), "--format", "csv", "--output", out.string()});
  EXPECT_EQ(csv.status, 3) << csv.err;
  EXPECT_TRUE(csv.out.empty());
  EXPECT_NE(csv.err.find(why), std::string::npos) << csv.err;
  const std::string text = test::read_file(out);
  // The "# " lines of the state before the fault first, then the header and one row per strategy.
  const std::string rows = text.substr(text.find("\nfault,") + 1);
  EXPECT_EQ(test::count_lines(rows), 1 + 3) << text;
  EXPECT_NE(rows.find("\n2,robot_first,infeasible_before_fault,"), std::string::npos) << rows;
  const test::CliRun json = test::run_cli({"solve", scenario.string(), "--format", "json"});
  EXPECT_EQ(json.status, 3);
  const nlohmann::json doc = nlohmann::json::parse(json.out);
  EXPECT_EQ(doc["status"], "infeasible_before_fault");
  EXPECT_NE(doc["message"].get<std::string>().find(why), std::string::npos);
  EXPECT_TRUE(doc["task_force"].is_null());
  EXPECT_EQ(doc["faults"][0]["strategies"]["optimal"]["status"], "infeasible_before_fault");
  fs::remove_all(dir);
}

TEST(ScenarioCli, MissingScenarioFileExitsTwo) {
  test::expect_cli_error({"solve", "/nonexistent/scenario.yaml"}, {"/nonexistent/scenario.yaml: cannot read the scenario"});
}

TEST(ScenarioCli, UnknownFormatExitsTwo) {
  test::expect_cli_error({"solve", kExamples + "/paper_case1.yaml", "--format", "xml"}, {});
}

// ---- the solver's negative statuses, explained -------------------------------------------------

TEST(ScenarioRun, PrefaultTorqueBeyondItsLimitNamesTheJoint) {
  // The optimal strategy needs the motor torque within its limits before the fault. It has
  // no answer, with its status and message; the paper's strategy beside it still answers.
  const std::string yaml = edit("  force: [45, 70, 5]\n", "  force: [45, 70, 5]\n  torque_limit: [100, 3, 100]\n") +
                           "strategies: [robot_first, optimal]\n";
  const Scenario s = parse(yaml);
  const report::Report failed = analysis::run(s);
  EXPECT_TRUE(analysis::any_failed(failed));
  ASSERT_EQ(failed.faults[0].results.size(), 2u);
  EXPECT_EQ(failed.faults[0].results[0].status, Status::Degraded);
  EXPECT_EQ(failed.faults[0].results[1].status, Status::InfeasibleBeforeFault);
  {
    const std::string message = failed.faults[0].messages[1];
    EXPECT_EQ(message.rfind("infeasible_before_fault: the pre-fault torque of joint 2 (G + tau = ", 0), 0u) << message;
    EXPECT_NE(message.find("is outside its limit [-3, 3] N m"), std::string::npos) << message;
    EXPECT_NE(message.find("strategy optimal"), std::string::npos) << message;
    EXPECT_TRUE(failed.faults[0].messages[0].empty());
  }
  // The paper's strategies only report the violation.
  const report::Report r = analysis::run(parse(edit("  force: [45, 70, 5]\n",
                                                  "  force: [45, 70, 5]\n  torque_limit: [100, 3, 100]\n") +
                                             "strategies: [robot_first]\n"));
  EXPECT_EQ(r.faults[0].results[0].status, Status::Degraded);
  EXPECT_EQ(r.faults[0].results[0].torque_violation, 0b010u);  // the locked joint 2 keeps G + tau = -4.257
}

// ---- what parses -----------------------------------------------------------------------------------

TEST(ScenarioParse, TaskDefaultsToToolFrameForcesAllJoints) {
  const Scenario s = parse(
      "robot: planar3\nangle_unit: rad\nq: [0.1, 0.2, 0.3]\nmanipulator: {force: [1, 2, 0]}\n"
      "human: {force: [0, 0, 0], limit: {min: [-1, -1, 0], max: [1, 1, 0]}}\nfaults: all\n");
  EXPECT_EQ(s.task.frame, Frame::Tool);
  EXPECT_EQ(s.task.components, ForceTask::forces());
  EXPECT_EQ(s.task.joints, (std::vector<int>{0, 1, 2}));
  EXPECT_TRUE(s.all_single_faults);
  EXPECT_EQ(s.faults, (std::vector<FaultSet>{FaultSet{0}, FaultSet{1}, FaultSet{2}}));
  EXPECT_EQ(s.strategies.size(), 3u);
  EXPECT_EQ(s.options.prefer, Prefer::Robot);
  EXPECT_DOUBLE_EQ(s.state.q[1], 0.2);
}

TEST(ScenarioParse, TorqueInputLimitsAndNamedJoints) {
  const Scenario s = parse(edit("manipulator:\n  force: [45, 70, 5]\n",
                                "manipulator:\n  torque: [-11.2, -13.83, -19.33]\n"
                                "  torque_limit: {min: [-50, -60, -.inf], max: [50, 60, .inf]}\n",
                                edit("  - [2]", "  - [joint2]\n  - [1, joint3]")) +
                           "strategies: [optimal]\nprefer: human\ngravity: false\n");
  ASSERT_EQ(s.state.torque.size(), 3);
  EXPECT_DOUBLE_EQ(s.state.torque[1], -13.83);
  EXPECT_EQ(s.state.manipulator_force.size(), 0);
  EXPECT_DOUBLE_EQ(s.options.torque_min[1], -60);
  EXPECT_TRUE(std::isinf(s.options.torque_max[2]));
  EXPECT_EQ(s.faults, (std::vector<FaultSet>{FaultSet{1}, FaultSet{0, 2}}));
  EXPECT_EQ(s.strategies, std::vector<Strategy>{Strategy::Optimal});
  EXPECT_EQ(s.options.prefer, Prefer::Human);
  EXPECT_FALSE(s.options.gravity);
  const report::Report r = analysis::run(s);
  ASSERT_EQ(r.faults.size(), 2u);
}

TEST(ScenarioParse, TorqueLimitNoneAndHumanLimitNone) {
  const Scenario s = parse(edit("  limit: [20, 20, 20]", "  limit: none",
                                edit("  force: [45, 70, 5]\n", "  force: [45, 70, 5]\n  torque_limit: none\n")));
  EXPECT_TRUE(s.options.no_torque_limits);
  EXPECT_TRUE(std::isinf(s.state.human_max[0]) && s.state.human_max[0] > 0);
  EXPECT_TRUE(std::isinf(s.state.human_min[2]) && s.state.human_min[2] < 0);
}

TEST(ScenarioParse, TieToleranceReachesTheSolver) {
  EXPECT_EQ(parse(kBase).options.tie_tolerance, SolverOptions{}.tie_tolerance);
  EXPECT_EQ(parse(kBase + "tie_tolerance: 0\n").options.tie_tolerance, 0.0);
  EXPECT_EQ(parse(kBase + "tie_tolerance: 1e-5\n").options.tie_tolerance, 1e-5);
}

TEST(ScenarioParse, PreferWithoutOptimalWarns) {
  const Scenario s = parse(kBase + "strategies: [robot_first]\nprefer: human\n");
  ASSERT_EQ(s.warnings.size(), 1u);
  EXPECT_NE(s.warnings[0].find("prefer"), std::string::npos);
}

TEST(ScenarioParse, QOutsideTheJointRangeWarns) {
  const Scenario s = parse(edit("q: [25, 60, 10, 0, 0, 0]", "q: [25, 260, 10, 0, 0, 0]"));
  ASSERT_EQ(s.warnings.size(), 1u);
  EXPECT_EQ(s.warnings[0].rfind("q[1]: 260 deg is outside the range of joint 2 [-45, 225] deg", 0), 0u) << s.warnings[0];
}

TEST(ScenarioParse, InlineModifiedDhArm) {
  const Scenario s = load_scenario_file(kExamples + "/inline_dh_arm.yaml");
  EXPECT_EQ(s.robot.kind, RobotSource::Kind::Inline);
  EXPECT_EQ(s.robot.convention, DhConvention::Modified);
  EXPECT_EQ(s.chain.name(), "demo-arm-4");
  EXPECT_EQ(s.chain.dof(), 4);
  EXPECT_TRUE(s.chain.has_inertials());
  EXPECT_EQ(s.chain.joint(2).name, "elbow");
  EXPECT_DOUBLE_EQ(s.chain.joint(2).torque_min, -60);
  EXPECT_DOUBLE_EQ(s.chain.joint(0).q_max, 170 * std::numbers::pi / 180);
  EXPECT_EQ(s.task.frame, Frame::Base);
  EXPECT_EQ(s.task.joints, (std::vector<int>{0, 1, 2}));
  EXPECT_EQ(s.faults, (std::vector<FaultSet>{FaultSet{1}, FaultSet{2}, FaultSet{1, 2}}));
  EXPECT_TRUE(s.options.gravity);
  // The inline table is the same chain as dh::modified on the same rows.
  const double deg = std::numbers::pi / 180;
  const Chain reference = dh::modified("ref", {{JointType::Revolute, 0, 0, 0.30, 0, 0},
                                               {JointType::Revolute, 0, 90 * deg, 0, 0, 0},
                                               {JointType::Revolute, 0.40, 0, 0, 0, 0},
                                               {JointType::Revolute, 0.35, 0, 0, 0, 0}});
  const Transform a = tool_pose(s.chain, s.state.q), b = tool_pose(reference, s.state.q);
  EXPECT_LT((a.matrix() - b.matrix()).norm(), 1e-12);
  const report::Report r = analysis::run(s);
  EXPECT_EQ(r.faults.size(), 3u);
}

TEST(ScenarioParse, UrdfRobotRelativeToTheScenario) {
  const std::string dir = std::string(FTFORCE_SOURCE_DIR) + "/robots";
  const Scenario s = load_scenario_string(
      "robot: {urdf: drake_panda_arm.urdf}\nangle_unit: rad\nq: [0, 0.3, 0, -1.5, 0, 1.8, 0.7]\n"
      "task: {frame: tool, components: [fx, fy, fz], joints: [panda_joint2, panda_joint4, 6]}\n"
      "manipulator: {force: [5, 0, 10]}\nhuman: {force: [0, 0, 0], limit: [10, 10, 10]}\nfaults: [[panda_joint4]]\n",
      "urdf_case.yaml", dir);
  EXPECT_EQ(s.robot.kind, RobotSource::Kind::Urdf);
  EXPECT_EQ(s.robot.urdf_path, "drake_panda_arm.urdf");
  EXPECT_FALSE(s.robot.urdf_bundled);  // found as a path relative to the scenario, not by name
  EXPECT_EQ(s.chain.dof(), 7);
  EXPECT_EQ(s.task.joints, (std::vector<int>{1, 3, 5}));
  EXPECT_EQ(s.faults, std::vector<FaultSet>{FaultSet{3}});
  EXPECT_FALSE(s.robot.tip_link.empty());
}

TEST(ScenarioParse, DegreesAndRadiansGiveTheSameResult) {
  const double deg = std::numbers::pi / 180;
  auto rad = [deg](double degrees) {
    char buffer[64];
    std::snprintf(buffer, sizeof buffer, "%.17g", degrees * deg);
    return std::string(buffer);
  };
  // Built-in robot: only q changes.
  const std::string in_rad = edit("angle_unit: deg\nq: [25, 60, 10, 0, 0, 0]",
                                  "angle_unit: rad\nq: [" + rad(25) + ", " + rad(60) + ", " + rad(10) + ", 0, 0, 0]");
  // Inline robot: q, alpha, offsets and q limits change.
  const std::string arm_deg =
      "robot:\n  convention: standard\n  joints:\n"
      "    - {type: revolute, a: 0.3, alpha: 90, d: 0.2, offset: 10, q_min: -170, q_max: 170}\n"
      "    - {type: revolute, a: 0.4, alpha: 0, d: 0, offset: -5}\n"
      "    - {type: prismatic, a: 0, alpha: -90, theta: 30, offset: 0.1}\n"
      "angle_unit: deg\nq: [20, 45, 0.05]\nmanipulator: {force: [10, -5, 3]}\n"
      "human: {force: [1, 1, 1], limit: [6, 6, 6]}\nfaults: all\n";
  const std::string arm_rad =
      "robot:\n  convention: standard\n  joints:\n"
      "    - {type: revolute, a: 0.3, alpha: " + rad(90) + ", d: 0.2, offset: " + rad(10) + ", q_min: " + rad(-170) +
      ", q_max: " + rad(170) + "}\n"
      "    - {type: revolute, a: 0.4, alpha: 0, d: 0, offset: " + rad(-5) + "}\n"
      "    - {type: prismatic, a: 0, alpha: " + rad(-90) + ", theta: " + rad(30) + ", offset: 0.1}\n"
      "angle_unit: rad\nq: [" + rad(20) + ", " + rad(45) + ", 0.05]\nmanipulator: {force: [10, -5, 3]}\n"
      "human: {force: [1, 1, 1], limit: [6, 6, 6]}\nfaults: all\n";
  const std::vector<std::pair<std::string, std::string>> pairs = {{kBase, in_rad}, {arm_deg, arm_rad}};
  for (const auto& [deg_text, rad_text] : pairs) {
    const Scenario a = parse(deg_text), b = parse(rad_text);
    EXPECT_EQ(a.angle_unit, AngleUnit::Degree);
    EXPECT_EQ(b.angle_unit, AngleUnit::Radian);
    EXPECT_DOUBLE_EQ(a.chain.joint(0).q_max, b.chain.joint(0).q_max);
    const report::Report ra = analysis::run(a), rb = analysis::run(b);
    ASSERT_EQ(ra.faults.size(), rb.faults.size());
    for (Eigen::Index i = 0; i < ra.torque.size(); ++i) EXPECT_NEAR(ra.torque[i], rb.torque[i], 1e-12);
    for (std::size_t f = 0; f < ra.faults.size(); ++f) {
      for (std::size_t k = 0; k < ra.faults[f].results.size(); ++k) {
        const Result& x = ra.faults[f].results[k];
        const Result& y = rb.faults[f].results[k];
        EXPECT_EQ(x.status, y.status);
        EXPECT_NEAR(x.final_jump_norm, y.final_jump_norm, 1e-12);
        EXPECT_LT((x.torque - y.torque).norm(), 1e-12);
        EXPECT_LT((x.human_force - y.human_force).norm(), 1e-12);
      }
    }
  }
}

// The short forms of issue 20 item 5 read as the long forms they stand for: the same Scenario
// and the same report, byte for byte (a limit that binds, so that a wrong reading shows).
TEST(ScenarioParse, ShortFormsReadAsTheirLongForms) {
  const std::string torque = "  force: [45, 70, 5]\n";
  const auto with_torque_limit = [&](const std::string& limit) {
    return edit(torque, torque + "  torque_limit: " + limit + "\n");
  };
  struct Pair {
    const char* what;
    std::string short_form, long_form;
  };
  const std::vector<Pair> pairs = {
      {"task.joints: all", edit("  joints: [1, 2, 3]", "  joints: all"), edit("  joints: [1, 2, 3]", "  joints: [1, 2, 3, 4, 5, 6]")},
      {"task.joints: all is the absent key", edit("  joints: [1, 2, 3]", "  joints: all"), edit("  joints: [1, 2, 3]\n", "")},
      {"human.limit: 12", edit("  limit: [20, 20, 20]", "  limit: 12"), edit("  limit: [20, 20, 20]", "  limit: [12, 12, 12]")},
      {"human.limit: .inf", edit("  limit: [20, 20, 20]", "  limit: .inf"),
       edit("  limit: [20, 20, 20]", "  limit: [.inf, .inf, .inf]")},
      {"human.limit: {min: -12, max: 15}", edit("  limit: [20, 20, 20]", "  limit: {min: -12, max: 15}"),
       edit("  limit: [20, 20, 20]", "  limit: {min: [-12, -12, -12], max: [15, 15, 15]}")},
      {"torque_limit: 30", with_torque_limit("30"), with_torque_limit("[30, 30, 30]")},
      {"torque_limit: {min: -25, max: [30, 40, 50]}", with_torque_limit("{min: -25, max: [30, 40, 50]}"),
       with_torque_limit("{min: [-25, -25, -25], max: [30, 40, 50]}")},
  };
  for (const Pair& p : pairs) {
    SCOPED_TRACE(p.what);
    const Scenario a = parse(p.short_form + "strategies: [robot_first, optimal]\n");
    const Scenario b = parse(p.long_form + "strategies: [robot_first, optimal]\n");
    EXPECT_EQ(a.task.joints, b.task.joints);
    expect_same_vector(a.state.human_min, b.state.human_min, "human_min");
    expect_same_vector(a.state.human_max, b.state.human_max, "human_max");
    expect_same_vector(a.options.torque_min, b.options.torque_min, "torque_min");
    expect_same_vector(a.options.torque_max, b.options.torque_max, "torque_max");
    EXPECT_EQ(report::to_json(analysis::run(a)), report::to_json(analysis::run(b)));
  }
  // The values themselves, so that both sides cannot be wrong alike.
  const Scenario joints_all = parse(pairs[0].short_form);
  EXPECT_EQ(joints_all.task.joints, (std::vector<int>{0, 1, 2, 3, 4, 5}));
  const Scenario human = parse(pairs[4].short_form);
  EXPECT_EQ(human.state.human_min, Eigen::Vector3d(-12, -12, -12));
  EXPECT_EQ(human.state.human_max, Eigen::Vector3d(15, 15, 15));
  const Scenario torque_30 = parse(pairs[5].short_form);
  EXPECT_EQ(torque_30.options.torque_min, Eigen::Vector3d(-30, -30, -30));
  EXPECT_EQ(torque_30.options.torque_max, Eigen::Vector3d(30, 30, 30));
  // And a limit reaches the report, so the equalities above are not of reports blind to it.
  const report::Report bound = analysis::run(parse(pairs[2].short_form));
  const report::Report loose = analysis::run(parse(kBase));
  EXPECT_NE(report::to_json(bound), report::to_json(loose));
}

}  // namespace
}  // namespace ftforce
