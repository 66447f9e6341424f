// test_cli.cpp — the `ftforce` command-line tool, run as a process (FTFORCE_CLI).
// Results are compared with the library recomputed here; the error contract is checked for
// every kind of bad input: exit status 2, exactly one line on stderr naming the offending
// value, nothing on stdout.
#include "support/cli.hpp"

#include "ftforce/chain.hpp"
#include "ftforce/kinematics.hpp"
#include "ftforce/robots.hpp"

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <numbers>
#include <sstream>
#include <string>
#include <vector>

namespace {

namespace fs = std::filesystem;
using nlohmann::json;

using ftforce::test::CliRun;
using ftforce::test::count_lines;
using ftforce::test::read_file;
using ftforce::test::run_cli;
using ftforce::test::scratch_dir;

using ftforce::test::describe;

// Exit 2, one line on stderr that starts "ftforce: error:" and contains `fragment`, empty stdout.
void expect_usage_error(const std::vector<std::string>& args, const std::string& fragment) {
  ftforce::test::expect_cli_error(args, {fragment});
}

json parse_json(const CliRun& run) {
  try {
    return json::parse(run.out);
  } catch (const json::exception& e) {
    ADD_FAILURE() << "stdout is not JSON: " << e.what() << "\n" << run.out;
    return json();
  }
}

// Library values vs the CLI's JSON, to 1e-12 (the JSON carries full double precision).
void expect_kinematics_json(const json& j, const ftforce::Chain& chain, const Eigen::VectorXd& q,
                            ftforce::Frame frame) {
  constexpr double tol = 1e-12;
  ASSERT_TRUE(j.is_object()) << j;
  EXPECT_EQ(j.at("robot").get<std::string>(), chain.name());
  EXPECT_EQ(j.at("dof").get<int>(), chain.dof());
  EXPECT_EQ(j.at("frame").get<std::string>(), ftforce::to_string(frame));
  ASSERT_EQ(j.at("q").size(), static_cast<std::size_t>(chain.dof()));
  for (int i = 0; i < chain.dof(); ++i) EXPECT_NEAR(j["q"][i].get<double>(), q[i], tol) << "q " << i;

  const ftforce::Transform pose = ftforce::tool_pose(chain, q);
  const json& position = j.at("tool_pose").at("position");
  const json& rotation = j.at("tool_pose").at("rotation");
  ASSERT_EQ(position.size(), 3u);
  ASSERT_EQ(rotation.size(), 3u);
  for (int r = 0; r < 3; ++r) {
    EXPECT_NEAR(position[r].get<double>(), pose.translation()[r], tol);
    ASSERT_EQ(rotation[r].size(), 3u);
    for (int c = 0; c < 3; ++c) EXPECT_NEAR(rotation[r][c].get<double>(), pose.linear()(r, c), tol);
  }

  const ftforce::Jacobian jac = ftforce::jacobian(chain, q, frame);
  const json& jj = j.at("jacobian");
  ASSERT_EQ(jj.size(), 6u);
  for (int r = 0; r < 6; ++r) {
    ASSERT_EQ(jj[r].size(), static_cast<std::size_t>(chain.dof()));
    for (int c = 0; c < chain.dof(); ++c) EXPECT_NEAR(jj[r][c].get<double>(), jac(r, c), tol) << r << "," << c;
  }

  const json& g = j.at("gravity_torque");
  if (chain.has_inertials()) {
    const ftforce::JointVector tau = ftforce::gravity_torque(chain, q);
    ASSERT_EQ(g.size(), static_cast<std::size_t>(chain.dof())) << g;
    for (int i = 0; i < chain.dof(); ++i) EXPECT_NEAR(g[i].get<double>(), tau[i], tol) << "gravity " << i;
  } else {
    EXPECT_TRUE(g.is_null()) << g;
  }
}

TEST(Cli, KinematicsJsonEqualsTheLibraryForEveryRobotAndFrame) {
  const std::vector<std::string> q_text = {"0.3,-0.7,1.1", "0.1,-0.5,0.9,0.2,-1.3,2.0", "-1.0,-1.2,1.5,0.4,1.1,-0.3",
                                           "0.2,-0.4,0.3,-2.0,0.5,1.8,-0.9", "0.5,0.6,-0.7,-1.0,0.9,-1.1,1.2"};
  const std::vector<std::vector<double>> q_values = {{0.3, -0.7, 1.1},
                                                     {0.1, -0.5, 0.9, 0.2, -1.3, 2.0},
                                                     {-1.0, -1.2, 1.5, 0.4, 1.1, -0.3},
                                                     {0.2, -0.4, 0.3, -2.0, 0.5, 1.8, -0.9},
                                                     {0.5, 0.6, -0.7, -1.0, 0.9, -1.1, 1.2}};
  const auto& names = ftforce::robots::names();
  ASSERT_EQ(names.size(), q_text.size());
  for (std::size_t k = 0; k < names.size(); ++k) {
    const ftforce::Chain chain = ftforce::robots::by_name(names[k]);
    const Eigen::VectorXd q = Eigen::Map<const Eigen::VectorXd>(q_values[k].data(), chain.dof());
    for (const ftforce::Frame frame : {ftforce::Frame::Base, ftforce::Frame::Tool}) {
      const std::vector<std::string> args = {"kinematics", "--robot", names[k], "--q", q_text[k],
                                             "--frame", ftforce::to_string(frame), "--format", "json"};
      const CliRun run = run_cli(args);
      ASSERT_EQ(run.status, 0) << describe(args, run);
      EXPECT_TRUE(run.err.empty()) << describe(args, run);
      expect_kinematics_json(parse_json(run), chain, q, frame);
    }
  }
}

TEST(Cli, KinematicsDefaultsToTheToolFrame) {
  const CliRun run = run_cli({"kinematics", "--robot", "planar3", "--q", "0.1,0.2,0.3", "--format", "json"});
  ASSERT_EQ(run.status, 0) << run.err;
  EXPECT_EQ(parse_json(run).at("frame").get<std::string>(), "tool");
}

// --deg converts revolute joints; the JSON q is in rad. The paper's PUMA pose (Table 6).
TEST(Cli, DegreesAreConvertedToRadians) {
  const std::vector<std::string> args = {"kinematics", "--robot", "puma560", "--q", "25,60,10,0,0,0",
                                         "--deg",      "--format", "json"};
  const CliRun run = run_cli(args);
  ASSERT_EQ(run.status, 0) << describe(args, run);
  const json j = parse_json(run);
  const double deg = std::numbers::pi / 180.0;
  Eigen::VectorXd q(6);
  q << 25 * deg, 60 * deg, 10 * deg, 0, 0, 0;
  EXPECT_NEAR(j.at("q")[0].get<double>(), 0.436332312998582, 1e-12);
  expect_kinematics_json(j, ftforce::robots::puma560(), q, ftforce::Frame::Tool);
  // Same numbers as passing radians.
  const CliRun rad = run_cli({"kinematics", "--robot", "puma560", "--q", "0.4363323129985824,1.0471975511965976,"
                           "0.17453292519943295,0,0,0", "--format", "json"});
  ASSERT_EQ(rad.status, 0) << rad.err;
  const json jr = parse_json(rad);
  for (int r = 0; r < 6; ++r) {
    for (int c = 0; c < 6; ++c) {
      EXPECT_NEAR(jr["jacobian"][r][c].get<double>(), j["jacobian"][r][c].get<double>(), 1e-12);
    }
  }
}

// Negative values, '+' signs, exponents and spaces are all numbers.
TEST(Cli, JointValuesAcceptUsualNumberSyntax) {
  const CliRun run = run_cli({"kinematics", "--robot", "planar3", "--q", "-0.5, +1e-1 ,2.5E0", "--format", "json"});
  ASSERT_EQ(run.status, 0) << run.err;
  const json j = parse_json(run);
  EXPECT_EQ(j.at("q")[0].get<double>(), -0.5);
  EXPECT_EQ(j.at("q")[1].get<double>(), 0.1);
  EXPECT_EQ(j.at("q")[2].get<double>(), 2.5);
  const CliRun eq = run_cli({"kinematics", "--robot", "planar3", "--q=-0.5,0.1,2.5", "--format", "json"});
  ASSERT_EQ(eq.status, 0) << eq.err;
  EXPECT_EQ(parse_json(eq).at("q"), j.at("q"));
}

TEST(Cli, KinematicsTableLabelsUnits) {
  const CliRun run = run_cli({"kinematics", "--robot", "puma560", "--q", "25,60,10,0,0,0", "--deg"});
  ASSERT_EQ(run.status, 0) << run.err;
  EXPECT_TRUE(run.err.empty());
  for (const char* label : {"puma560", "[rad]", "[m]", "[N m]", "Jacobian", "tool frame", "0.436332"}) {
    EXPECT_NE(run.out.find(label), std::string::npos) << label << "\n" << run.out;
  }
  const CliRun none = run_cli({"kinematics", "--robot", "iiwa14", "--q", "0,0,0,0,0,0,0", "--frame", "base"});
  ASSERT_EQ(none.status, 0) << none.err;
  EXPECT_NE(none.out.find("no link inertials"), std::string::npos) << none.out;
  EXPECT_NE(none.out.find("base frame"), std::string::npos) << none.out;
}

TEST(Cli, RobotsListsEveryBuiltInRobot) {
  const CliRun run = run_cli({"robots", "--format", "json"});
  ASSERT_EQ(run.status, 0) << run.err;
  const json j = parse_json(run);
  const json& list = j.at("robots");
  ASSERT_EQ(list.size(), ftforce::robots::names().size());
  ASSERT_EQ(list.size(), 5u);
  for (std::size_t i = 0; i < list.size(); ++i) {
    const ftforce::Chain chain = ftforce::robots::by_name(ftforce::robots::names()[i]);
    const json& r = list[i];
    EXPECT_EQ(r.at("name").get<std::string>(), chain.name());
    EXPECT_EQ(r.at("dof").get<int>(), chain.dof());
    EXPECT_EQ(r.at("has_inertials").get<bool>(), chain.has_inertials());
    EXPECT_EQ(r.at("has_torque_limits").get<bool>(), chain.has_torque_limits());
    EXPECT_EQ(r.at("description").get<std::string>(), chain.description());
  }
  // The conventions as DH.md states them.
  EXPECT_EQ(list[0].at("convention"), "standard");  // planar3
  EXPECT_EQ(list[1].at("convention"), "standard");  // puma560
  EXPECT_EQ(list[2].at("convention"), "standard");  // ur5e
  EXPECT_EQ(list[3].at("convention"), "modified");  // panda
  EXPECT_EQ(list[4].at("convention"), "modified");  // iiwa14

  const CliRun table = run_cli({"robots"});
  ASSERT_EQ(table.status, 0) << table.err;
  // The first block: header + 5 robots; then each robot's joints, then the bundled URDF files.
  EXPECT_EQ(count_lines(table.out.substr(0, table.out.find("\n\n") + 1)), 6) << table.out;
  for (const std::string& name : ftforce::robots::names()) EXPECT_NE(table.out.find(name), std::string::npos);
}

TEST(Cli, OutputFileHoldsTheSameJsonAsStdout) {
  const fs::path dir = scratch_dir("output");
  const fs::path file = dir / "kin.json";
  const std::vector<std::string> base = {"kinematics", "--robot", "ur5e", "--q", "0.1,0.2,0.3,0.4,0.5,0.6",
                                         "--format", "json"};
  const CliRun to_stdout = run_cli(base);
  ASSERT_EQ(to_stdout.status, 0) << to_stdout.err;
  std::vector<std::string> args = base;
  args.insert(args.end(), {"--output", file.string()});
  std::ofstream(file) << "old contents";  // replaced, not appended to
  const CliRun to_file = run_cli(args);
  ASSERT_EQ(to_file.status, 0) << describe(args, to_file);
  EXPECT_TRUE(to_file.out.empty()) << to_file.out;
  EXPECT_TRUE(to_file.err.empty()) << to_file.err;
  EXPECT_EQ(read_file(file), to_stdout.out);
  // Nothing but the output is left in the folder (the temporary file was renamed).
  int entries = 0;
  for (const auto& entry : fs::directory_iterator(dir)) {
    ++entries;
    EXPECT_EQ(entry.path().filename(), "kin.json");
  }
  EXPECT_EQ(entries, 1);
  // The robots subcommand shares the helper.
  const CliRun robots = run_cli({"robots", "--format", "json", "--output", (dir / "robots.json").string()});
  ASSERT_EQ(robots.status, 0) << robots.err;
  EXPECT_EQ(read_file(dir / "robots.json"), run_cli({"robots", "--format", "json"}).out);
  fs::remove_all(dir);
}

TEST(Cli, OutputIntoAMissingFolderOrOntoAFolderIsAnError) {
  const fs::path dir = scratch_dir("missing");
  const std::string path = (dir / "no_such_folder" / "kin.json").string();
  expect_usage_error({"kinematics", "--robot", "planar3", "--q", "1,2,3", "--output", path}, path);
  // A folder is not a file name; the folder is left as it was.
  expect_usage_error({"kinematics", "--robot", "planar3", "--q", "1,2,3", "--output", dir.string()}, dir.string());
  EXPECT_TRUE(fs::is_empty(dir));
  fs::remove_all(dir);
}

TEST(Cli, HelpPrintsUsageAndExitsZero) {
  for (const std::vector<std::string>& args :
       {std::vector<std::string>{"--help"}, std::vector<std::string>{"kinematics", "--help"}}) {
    const CliRun run = run_cli(args);
    EXPECT_EQ(run.status, 0) << describe(args, run);
    EXPECT_NE(run.out.find("Usage"), std::string::npos) << describe(args, run);
    EXPECT_TRUE(run.err.empty()) << describe(args, run);
  }
  EXPECT_NE(run_cli({"kinematics", "--help"}).out.find("--q"), std::string::npos);
}

// --- the error contract ------------------------------------------------------------------------

const std::vector<std::string> kPuma = {"kinematics", "--robot", "puma560"};

std::vector<std::string> puma_with(std::vector<std::string> extra) {
  std::vector<std::string> args = kPuma;
  args.insert(args.end(), extra.begin(), extra.end());
  return args;
}

TEST(CliErrors, WrongNumberOfJointValues) {
  expect_usage_error(puma_with({"--q", "1,2,3,4,5"}), "--q has 5 values; robot 'puma560' has 6 joints");
  expect_usage_error(puma_with({"--q", "1,2,3,4,5,6,7"}), "--q has 7 values");
  expect_usage_error(puma_with({"--q", ""}), "--q is empty");
}

TEST(CliErrors, NotANumberInJointValues) {
  expect_usage_error(puma_with({"--q", "1,2,nan,4,5,6"}), "'nan'");
  expect_usage_error(puma_with({"--q", "1,2,3,inf,5,6"}), "'inf'");
  expect_usage_error(puma_with({"--q", "1,2,abc,4,5,6"}), "'abc'");
  expect_usage_error(puma_with({"--q", "1,2,3,4,5,1.5x"}), "'1.5x'");
  expect_usage_error(puma_with({"--q", "1,,3,4,5,6"}), "--q value 2 is empty");
  expect_usage_error(puma_with({"--q", "1,2,3,4,5,1e999"}), "'1e999'");
}

TEST(CliErrors, UnknownRobot) {
  expect_usage_error({"kinematics", "--robot", "r2d2", "--q", "1,2,3"}, "r2d2");
}

TEST(CliErrors, UnknownFrameOrFormat) {
  expect_usage_error(puma_with({"--q", "0,0,0,0,0,0", "--frame", "world"}), "world");
  expect_usage_error(puma_with({"--q", "0,0,0,0,0,0", "--format", "xml"}), "xml");
  expect_usage_error({"robots", "--format", "yaml"}, "yaml");
}

TEST(CliErrors, MissingRequiredOption) {
  expect_usage_error({"kinematics", "--q", "0,0,0"}, "--robot");
  expect_usage_error({"kinematics", "--robot", "puma560"}, "--q");
  expect_usage_error(puma_with({"--q"}), "--q");
}

TEST(CliErrors, UnknownSubcommandOrOption) {
  expect_usage_error({"frobnicate"}, "frobnicate");
  expect_usage_error({"frobnicate", "--robot", "puma560"}, "frobnicate");
  expect_usage_error({}, "subcommand");
  expect_usage_error({"--bogus"}, "--bogus");
  expect_usage_error(puma_with({"--q", "0,0,0,0,0,0", "--bogus"}), "--bogus");
  expect_usage_error(puma_with({"--q", "0,0,0,0,0,0", "stray"}), "stray");
}

// --urdf in place of --robot: the UR5e file from its `base` link to `tool0` is the built-in
// ur5e (kinematics to 1e-8: the file's angles have ten digits).
TEST(Cli, KinematicsFromUrdfEqualsTheBuiltInRobot) {
  const std::string file = std::string(FTFORCE_SOURCE_DIR) + "/robots/ur-noetic_ur5e.urdf";
  const std::vector<std::string> q = {"--q", "0.3,-1.2,1.5,-0.4,1.1,0.2", "--format", "json", "--frame", "base"};
  std::vector<std::string> from_urdf = {"kinematics", "--urdf", file, "--base", "base", "--tip", "tool0"};
  std::vector<std::string> built_in = {"kinematics", "--robot", "ur5e"};
  from_urdf.insert(from_urdf.end(), q.begin(), q.end());
  built_in.insert(built_in.end(), q.begin(), q.end());
  const CliRun a = run_cli(from_urdf);
  const CliRun b = run_cli(built_in);
  ASSERT_EQ(a.status, 0) << describe(from_urdf, a);
  ASSERT_EQ(b.status, 0) << describe(built_in, b);
  const json ja = parse_json(a), jb = parse_json(b);
  for (int r = 0; r < 3; ++r) {
    EXPECT_NEAR(ja["tool_pose"]["position"][r].get<double>(), jb["tool_pose"]["position"][r].get<double>(), 1e-8);
  }
  for (int r = 0; r < 6; ++r) {
    for (int c = 0; c < 6; ++c) EXPECT_NEAR(ja["jacobian"][r][c].get<double>(), jb["jacobian"][r][c].get<double>(), 1e-8);
  }
}

TEST(CliErrors, UrdfOptionsAreCheckedLikeEveryOther) {
  const std::string file = std::string(FTFORCE_SOURCE_DIR) + "/robots/ur-noetic_ur5e.urdf";
  expect_usage_error({"kinematics", "--urdf", "/nonexistent/arm.urdf", "--q", "0,0,0,0,0,0"}, "/nonexistent/arm.urdf");
  expect_usage_error({"kinematics", "--urdf", file, "--tip", "no_such_link", "--q", "0,0,0,0,0,0"}, "no_such_link");
  expect_usage_error({"kinematics", "--urdf", file, "--robot", "ur5e", "--q", "0,0,0,0,0,0"}, "--robot");
  expect_usage_error({"kinematics", "--q", "0,0,0,0,0,0"}, "--robot NAME or --urdf PATH");
}

}  // namespace
