// test_ik_cli.cpp — `ftforce ik` as a user runs it (cmd_ik.cpp, cartesian.hpp). Room: ik's
// tests; runs the CLI binary (support/cli.hpp) on files in a scratch folder, reads its output
// back and checks every answer by forward kinematics.
//   - CSV: the documented header, one row per input pose in order, each `ok` row's q reaching
//     its target within 1e-9 (--deg: the same q in degrees); a pose beyond reach is a row
//     not_reached with empty q cells, exit 3, named on stderr;
//   - JSON: the same answers, the targets echoed; table: one line per pose and a count;
//   - the same bytes for 1 and 2 threads (attempts-only budget); --tool and --position-only;
//   - bad input: one line, exit 2, naming the option.
#include "ftforce/cartesian.hpp"
#include "ftforce/kinematics.hpp"
#include "ftforce/robots.hpp"
#include "support/cli.hpp"
#include "support/random.hpp"

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <numbers>
#include <sstream>
#include <string>
#include <vector>

namespace {

using ftforce::Chain;
using ftforce::Transform;
using ftforce::test::run_cli;

std::vector<std::string> split(const std::string& line) {
  std::vector<std::string> cells;
  std::stringstream in(line);
  std::string cell;
  while (std::getline(in, cell, ',')) cells.push_back(cell);
  if (!line.empty() && line.back() == ',') cells.emplace_back();
  return cells;
}

std::vector<std::string> lines_of(const std::string& text) {
  std::vector<std::string> out;
  std::stringstream in(text);
  std::string line;
  while (std::getline(in, line)) out.push_back(line);
  return out;
}

std::string pose_row(const Transform& t) {
  const Eigen::Quaterniond q(t.linear());
  std::ostringstream out;
  out.precision(17);
  out << t.translation().x() << "," << t.translation().y() << "," << t.translation().z() << "," << q.x() << ","
      << q.y() << "," << q.z() << "," << q.w();
  return out.str();
}

// A CSV of `count` reachable poses of `chain` and one beyond reach (the last row).
std::vector<Transform> write_targets(const Chain& chain, const std::filesystem::path& file, int count) {
  auto rng = ftforce::test::make_rng("IkCli.targets." + chain.name());
  std::vector<Transform> targets;
  std::ofstream out(file);
  out << "x,y,z,qx,qy,qz,qw\n";
  for (int k = 0; k < count; ++k) {
    targets.push_back(ftforce::tool_pose(chain, ftforce::test::random_pose(chain, rng)));
    out << pose_row(targets.back()) << "\n";
  }
  Transform far = Transform::Identity();
  far.translation() = Eigen::Vector3d(5.0, 0.0, 0.0);
  targets.push_back(far);
  out << pose_row(far) << "\n";
  return targets;
}

double pose_error(const Transform& a, const Transform& b) {
  return std::max((a.translation() - b.translation()).norm(),
                  Eigen::AngleAxisd(Eigen::Matrix3d(a.linear().transpose() * b.linear())).angle());
}

TEST(IkCli, CsvRowsReachTheirPosesAndAMissIsARowAndExit3) {
  const Chain chain = ftforce::robots::panda();
  const std::filesystem::path dir = ftforce::test::scratch_dir("ik_cli_csv");
  const std::vector<Transform> targets = write_targets(chain, dir / "targets.csv", 20);
  const std::vector<std::string> args = {"ik", "--robot", "panda", "--poses", (dir / "targets.csv").string(),
                                         "--format", "csv", "--time-budget", "0", "--attempts", "300"};
  const ftforce::test::CliRun run = run_cli(args);
  ASSERT_EQ(run.status, 3) << ftforce::test::describe(args, run);
  EXPECT_NE(run.err.find("pose 20: not_reached"), std::string::npos) << run.err;
  EXPECT_NE(run.err.find("beyond the arm's reach"), std::string::npos) << run.err;
  const std::vector<std::string> lines = lines_of(run.out);
  ASSERT_EQ(lines.size(), targets.size() + 1);
  EXPECT_EQ(lines[0], "pose,status,q1,q2,q3,q4,q5,q6,q7,position_error,orientation_error,iterations");
  for (std::size_t k = 0; k < targets.size(); ++k) {
    const std::vector<std::string> cells = split(lines[k + 1]);
    ASSERT_EQ(cells.size(), 12u) << lines[k + 1];
    EXPECT_EQ(cells[0], std::to_string(k));
    if (k + 1 == targets.size()) {
      EXPECT_EQ(cells[1], "not_reached");
      for (int j = 2; j < 9; ++j) EXPECT_TRUE(cells[static_cast<std::size_t>(j)].empty()) << lines[k + 1];
      EXPECT_GT(std::stod(cells[9]), 3.0);  // the best it could do is still metres away
      continue;
    }
    ASSERT_EQ(cells[1], "ok") << lines[k + 1];
    Eigen::VectorXd q(7);
    for (int j = 0; j < 7; ++j) q[j] = std::stod(cells[static_cast<std::size_t>(j + 2)]);
    EXPECT_LE(pose_error(ftforce::tool_pose(chain, q), targets[k]), 1e-9) << lines[k + 1];
    EXPECT_LE(std::stod(cells[9]), 1e-9);
    EXPECT_LE(std::stod(cells[10]), 1e-9);
  }
  // --deg: the same answers in degrees; --threads 1 and 2: the same bytes.
  std::vector<std::string> deg = args;
  deg.push_back("--deg");
  const ftforce::test::CliRun in_degrees = run_cli(deg);
  const std::vector<std::string> deg_lines = lines_of(in_degrees.out);
  ASSERT_EQ(deg_lines.size(), lines.size());
  for (std::size_t k = 1; k + 1 < lines.size(); ++k) {
    const std::vector<std::string> a = split(lines[k]), b = split(deg_lines[k]);
    for (int j = 2; j < 9; ++j) {
      EXPECT_NEAR(std::stod(b[static_cast<std::size_t>(j)]),
                  std::stod(a[static_cast<std::size_t>(j)]) * 180.0 / std::numbers::pi, 1e-9);
    }
  }
  for (const std::string threads : {"1", "2"}) {
    std::vector<std::string> with = args;
    with.insert(with.end(), {"--threads", threads});
    EXPECT_EQ(run_cli(with).out, run.out) << "--threads " << threads;
  }
  std::filesystem::remove_all(dir);
}

TEST(IkCli, JsonAndTableCarryTheSameAnswers) {
  const Chain chain = ftforce::robots::ur5e();
  const std::filesystem::path dir = ftforce::test::scratch_dir("ik_cli_json");
  const std::vector<Transform> targets = write_targets(chain, dir / "targets.csv", 5);
  const std::vector<std::string> args = {"ik", "--robot", "ur5e", "--poses", (dir / "targets.csv").string(),
                                         "--time-budget", "0", "--attempts", "300"};
  std::vector<std::string> json_args = args;
  json_args.insert(json_args.end(), {"--format", "json", "--output", (dir / "out.json").string()});
  const ftforce::test::CliRun run = run_cli(json_args);
  ASSERT_EQ(run.status, 3) << run.err;
  EXPECT_TRUE(run.out.empty());
  const nlohmann::json doc = nlohmann::json::parse(ftforce::test::read_file(dir / "out.json"));
  EXPECT_EQ(doc["robot"], "ur5e");
  EXPECT_EQ(doc["mode"], "pose");
  EXPECT_EQ(doc["count"], targets.size());
  EXPECT_EQ(doc["reached"], targets.size() - 1);
  ASSERT_EQ(doc["results"].size(), targets.size());
  for (std::size_t k = 0; k < targets.size(); ++k) {
    const nlohmann::json& r = doc["results"][k];
    EXPECT_EQ(r["pose"], k);
    const std::vector<double> p = r["target"]["position"];
    EXPECT_LT((Eigen::Vector3d(p[0], p[1], p[2]) - targets[k].translation()).norm(), 1e-15);
    if (k + 1 == targets.size()) {
      EXPECT_EQ(r["status"], "not_reached");
      EXPECT_TRUE(r["q"].is_null());
      continue;
    }
    EXPECT_EQ(r["status"], "ok");
    const std::vector<double> q = r["q"];
    EXPECT_LE(pose_error(ftforce::tool_pose(chain, Eigen::Map<const Eigen::VectorXd>(q.data(), 6)), targets[k]), 1e-9);
  }
  const ftforce::test::CliRun table = run_cli(args);
  EXPECT_EQ(table.status, 3);
  EXPECT_NE(table.out.find("5 of 6 poses reached"), std::string::npos) << table.out;
  EXPECT_EQ(ftforce::test::count_lines(table.out), 7 + 6 + 2) << table.out;  // 7 header lines, 6 rows, a blank, the count
  std::filesystem::remove_all(dir);
}

TEST(IkCli, ToolAndPositionOnly) {
  const Chain flange = ftforce::robots::panda();
  ftforce::Tool hand;
  hand.offset = ftforce::xyz_rpy(Eigen::Vector3d(0, 0, 0.103), Eigen::Vector3d(0, 0, -std::numbers::pi / 4));
  const Chain chain = flange.with_tool(hand);
  Eigen::VectorXd q0(7);
  q0 << 0.1, -0.4, 0.2, -2.0, 0.3, 1.8, 0.5;
  const Transform target = ftforce::tool_pose(chain, q0);
  const ftforce::test::CliRun run = run_cli({"ik", "--robot", "panda", "--tool", "0,0,0.103,0,0,-45", "--deg",
                                             "--pose", pose_row(target), "--format", "csv"});
  ASSERT_EQ(run.status, 0) << run.err;
  const std::vector<std::string> cells = split(lines_of(run.out).at(1));
  Eigen::VectorXd q(7);
  for (int j = 0; j < 7; ++j) q[j] = std::stod(cells[static_cast<std::size_t>(j + 2)]) * std::numbers::pi / 180.0;
  EXPECT_LE(pose_error(ftforce::tool_pose(chain, q), target), 1e-9) << run.out;

  // Position only: x,y,z in, the orientation column empty out.
  std::ostringstream position;
  position.precision(17);
  position << target.translation().x() << "," << target.translation().y() << "," << target.translation().z();
  const ftforce::test::CliRun free = run_cli({"ik", "--robot", "panda", "--pose", position.str(), "--position-only",
                                              "--format", "csv"});
  ASSERT_EQ(free.status, 0) << free.err;
  const std::vector<std::string> row = split(lines_of(free.out).at(1));
  ASSERT_EQ(row.size(), 12u);
  EXPECT_EQ(row[1], "ok");
  EXPECT_TRUE(row[10].empty());
  for (int j = 0; j < 7; ++j) q[j] = std::stod(row[static_cast<std::size_t>(j + 2)]);
  EXPECT_LE((ftforce::tool_pose(flange, q).translation() - target.translation()).norm(), 1e-9);
}

TEST(IkCli, BadInputIsOneLineNamingTheOption) {
  using ftforce::test::expect_cli_error;
  const std::filesystem::path dir = ftforce::test::scratch_dir("ik_cli_bad");
  const auto file = [&](const std::string& name, const std::string& text) {
    std::ofstream(dir / name) << text;
    return (dir / name).string();
  };
  const std::vector<std::string> robot = {"ik", "--robot", "ur5e"};
  const auto with = [&](std::vector<std::string> more) {
    std::vector<std::string> args = robot;
    args.insert(args.end(), more.begin(), more.end());
    return args;
  };
  expect_cli_error(robot, {"give exactly one of --pose, --poses"});
  expect_cli_error({"ik", "--pose", "0,0,0,0,0,0,1"}, {"--robot"});
  expect_cli_error(with({"--pose", "0.4,0.2,0.3,1,0,0"}), {"--pose", "6 values"});
  expect_cli_error(with({"--pose", "0.4,0.2,.nan,1,0,0,0"}), {"--pose z", "not a finite number"});
  expect_cli_error(with({"--pose", "0.4,0.2,abc,1,0,0,0"}), {"--pose z", "'abc'"});
  expect_cli_error(with({"--pose", "0.4,0.2,0.3,0,0,0,0"}), {"not a unit quaternion", "norm 0"});
  expect_cli_error(with({"--pose", "0.4,0.2,0.3,2,0,0,0"}), {"not a unit quaternion", "norm 2"});
  expect_cli_error(with({"--pose", "0.4,0.2,0.3,1,0,0,0", "--tolerance", "0"}), {"--tolerance", "> 0"});
  expect_cli_error(with({"--pose", "0.4,0.2,0.3,1,0,0,0", "--time-budget", "0"}), {"--attempts"});
  expect_cli_error(with({"--pose", "0.4,0.2,0.3,1,0,0,0", "--seed-q", "1,2"}), {"--seed-q", "6 joints"});
  expect_cli_error(with({"--pose", "0.4,0.2,0.3,1,0,0,0", "--seed", "-1"}), {"--seed", "whole number"});
  expect_cli_error(with({"--pose", "0.4,0.2,0.3,1,0,0,0", "--tool", "1,2"}), {"--tool", "2 values"});
  expect_cli_error(with({"--pose", "0.4,0.2,0.3,1,0,0,0", "--threads", "0"}), {"--threads"});
  expect_cli_error(with({"--poses", (dir / "missing.csv").string()}), {"--poses", "missing.csv"});
  expect_cli_error(with({"--poses", dir.string()}), {"--poses", "is a directory"});
  expect_cli_error(with({"--poses", file("empty.csv", "")}), {"--poses", "empty"});
  expect_cli_error(with({"--poses", file("header.csv", "x,y,q\n1,2,3\n")}), {"--poses", ":1:", "header"});
  expect_cli_error(with({"--poses", file("short.csv", "x,y,z,qx,qy,qz,qw\n0.4,0.2,0.3,1,0,0\n")}),
                   {"--poses", ":2:", "6 values"});
  expect_cli_error(with({"--poses", file("nan.csv", "x,y,z,qx,qy,qz,qw\n\n0.4,0.2,0.3,1,0,0,.nan\n")}),
                   {"--poses", ":3:", "qw"});
  expect_cli_error(with({"--poses", file("three.csv", "x,y,z\n0.4,0.2,0.3\n")}), {"--poses", "qx,qy,qz,qw"});
  expect_cli_error(with({"--poses", file("seven.csv", "x,y,z,qx,qy,qz,qw\n0.4,0.2,0.3,1,0,0,0\n"), "--position-only"}),
                   {"--poses", "--position-only"});
  expect_cli_error(with({"--poses", file("none.csv", "x,y,z,qx,qy,qz,qw\n")}), {"--poses", "no poses"});
  std::filesystem::remove_all(dir);
}

}  // namespace
