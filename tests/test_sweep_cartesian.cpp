// test_sweep_cartesian.cpp — Cartesian sweeps (src/sweep.cpp's Cartesian poses): a path of
// TCP poses (`--path` with x,y,z[,qx,qy,qz,qw] columns) and a grid of TCP positions
// (`--cartesian-grid`).
// Room: ik's tests of the sweep's Cartesian rows; reads sweep, scenario, kinematics.
//   - a UR5e pushing along a straight line: every row's q reaches its pose by forward
//     kinematics within 1e-9 (orientation from the scenario when the columns are absent), the
//     joint path is continuous (every step under --max-step, none flagged), a pose out of reach
//     is a row with the status unreachable and no answers; a tiny --max-step flags the steps;
//   - the rows' answers equal those of the joint-space path of the q found (the same solve);
//   - a Panda grid of TCP positions: the last axis varies fastest, every q reaches its
//     position at the scenario's orientation;
//   - bad options are one-line errors naming the option.
#include "ftforce/kinematics.hpp"
#include "ftforce/scenario.hpp"
#include "ftforce/sweep.hpp"

#include <gtest/gtest.h>

#include <Eigen/Geometry>

#include <cmath>
#include <cstdio>
#include <numbers>
#include <sstream>
#include <string>
#include <vector>

namespace ftforce {
namespace {

std::string number(double v) {
  char text[40];
  std::snprintf(text, sizeof text, "%.17g", v);
  return text;
}

std::vector<std::string> split(const std::string& line) {
  std::vector<std::string> cells;
  std::stringstream in(line);
  std::string cell;
  while (std::getline(in, cell, ',')) cells.push_back(cell);
  if (!line.empty() && line.back() == ',') cells.emplace_back();
  return cells;
}

struct Table {
  std::vector<std::string> columns;
  std::vector<std::vector<std::string>> rows;
  [[nodiscard]] std::size_t at(const std::string& name) const {
    for (std::size_t c = 0; c < columns.size(); ++c) {
      if (columns[c] == name) return c;
    }
    ADD_FAILURE() << "no column " << name;
    return 0;
  }
};

Table csv(const std::string& text) {
  Table t;
  std::stringstream in(text);
  std::string line;
  std::getline(in, line);
  t.columns = split(line);
  while (std::getline(in, line)) {
    t.rows.push_back(split(line));
    EXPECT_EQ(t.rows.back().size(), t.columns.size()) << line;
  }
  return t;
}

// The UR5e pushing down with the human (the task of examples/scenarios/ur5e_urdf_push.yaml)
// at a pose given by q, in rad.
const std::string kUr5e =
    "robot: ur5e\nangle_unit: rad\n"
    "q: [0.35, -1.9, 1.75, -1.4, -1.5708, 0.17]\n"
    "task: {frame: tool, components: [fx, fy, fz], joints: [1, 2, 3, 4, 5, 6]}\n"
    "manipulator: {force: [5, -5, 30]}\n"
    "human: {force: [2, 0, 10], limit: [15, 15, 25]}\n"
    "faults: [[3], [2], [5]]\n";

std::string run(const Scenario& s, const sweep::PoseSpec& spec, bool per_fault = false,
                std::vector<std::string>* warnings = nullptr) {
  const sweep::Plan plan(s, spec, per_fault);
  analysis::SweepOptions options;
  options.threads = 2;
  return sweep::run_text(plan, 0, plan.size(), sweep::Format::Csv, options, warnings);
}

// "q1".. (appended: GCC 12 warns, -Wrestrict, a false positive, on "q" + std::to_string(j)).
std::string q_name(int j) {
  std::string name = "q";
  name += std::to_string(j + 1);
  return name;
}

Eigen::VectorXd row_q(const Table& t, std::size_t r, int n) {
  Eigen::VectorXd q(n);
  for (int j = 0; j < n; ++j) q[j] = std::stod(t.rows[r][t.at(q_name(j))]);
  return q;
}

TEST(SweepCartesian, Ur5eLineRowsReachTheirPosesAlongAContinuousJointPath) {
  const Scenario s = load_scenario_string(kUr5e, "push.yaml", ".");
  const Transform start = tool_pose(s.chain, s.state.q);
  // 41 poses along 0.3 m of the base's y axis, then one far out of reach.
  std::string path = "t,x,y,z\n";
  std::vector<Eigen::Vector3d> points;
  for (int k = 0; k <= 40; ++k) {
    points.push_back(start.translation() + Eigen::Vector3d(0, -0.15 + 0.3 * k / 40.0, 0));
  }
  points.emplace_back(3.0, 0.0, 0.5);
  for (std::size_t k = 0; k < points.size(); ++k) {
    path += number(0.1 * static_cast<double>(k)) + "," + number(points[k].x()) + "," + number(points[k].y()) + "," +
            number(points[k].z()) + "\n";
  }
  sweep::PoseSpec spec;
  spec.path = "line.csv";
  spec.has_path_text = true;
  spec.path_text = path;
  std::vector<std::string> warnings;
  const Table t = csv(run(s, spec, false, &warnings));
  ASSERT_EQ(t.rows.size(), points.size());
  const std::vector<std::string> lead = {"pose", "t", "x", "y", "z", "q1", "q2", "q3", "q4", "q5", "q6",
                                         "joint_step", "over_max_step", "rank", "status"};
  for (std::size_t c = 0; c < lead.size(); ++c) EXPECT_EQ(t.columns.at(c), lead[c]);
  for (std::size_t r = 0; r + 1 < t.rows.size(); ++r) {
    SCOPED_TRACE("row " + std::to_string(r));
    const Transform reached = tool_pose(s.chain, row_q(t, r, 6));
    EXPECT_LT((reached.translation() - points[r]).norm(), 1e-9);
    EXPECT_LT(Eigen::AngleAxisd(reached.linear().transpose() * start.linear()).angle(), 1e-9);
    EXPECT_NE(t.rows[r][t.at("status")], "unreachable");
    if (r > 0) {
      EXPECT_LT(std::stod(t.rows[r][t.at("joint_step")]), 2.0 * std::numbers::pi / 180.0);
      EXPECT_EQ(t.rows[r][t.at("over_max_step")], "0");
    } else {
      EXPECT_EQ(t.rows[r][t.at("joint_step")], "");
    }
  }
  const std::vector<std::string>& far = t.rows.back();
  EXPECT_EQ(far[t.at("status")], "unreachable");
  EXPECT_EQ(far[t.at("x")], "3");
  EXPECT_EQ(far[t.at("rank")], "");
  EXPECT_EQ(far[t.at("optimal_worst_final_jump")], "");
  EXPECT_EQ(far[t.at("joint_step")], "");
  ASSERT_EQ(warnings.size(), 1u);
  EXPECT_NE(warnings[0].find("1 of 42 Cartesian poses not reached"), std::string::npos) << warnings[0];

  // Per fault: every status cell says unreachable for that pose.
  const Table per = csv(run(s, spec, true));
  ASSERT_EQ(per.rows.size(), 3 * points.size());
  for (std::size_t r = per.rows.size() - 3; r < per.rows.size(); ++r) {
    EXPECT_EQ(per.rows[r][per.at("optimal_status")], "unreachable");
    EXPECT_EQ(per.rows[r][per.at("robot_first_status")], "unreachable");
    EXPECT_EQ(per.rows[r][per.at("jump_at_fault_norm")], "");
  }
  EXPECT_EQ(per.rows[per.rows.size() - 3][per.at("locked")], "3");

  // A step limit below the path's steps flags them all but the first row's.
  spec.max_step = "1e-6";
  const Table flagged = csv(run(s, spec));
  for (std::size_t r = 1; r + 1 < flagged.rows.size(); ++r) EXPECT_EQ(flagged.rows[r][flagged.at("over_max_step")], "1");
}

TEST(SweepCartesian, RowsAnswerAsTheJointPathOfTheQFound) {
  const Scenario s = load_scenario_string(kUr5e, "push.yaml", ".");
  const Transform start = tool_pose(s.chain, s.state.q);
  const Eigen::Quaterniond o(start.linear());
  std::string path = "x,y,z,qx,qy,qz,qw\n";
  for (int k = 0; k < 8; ++k) {
    const Eigen::Vector3d p = start.translation() + Eigen::Vector3d(0.02 * k, 0, -0.01 * k);
    path += number(p.x()) + "," + number(p.y()) + "," + number(p.z()) + "," + number(o.x()) + "," + number(o.y()) +
            "," + number(o.z()) + "," + number(o.w()) + "\n";
  }
  sweep::PoseSpec cartesian;
  cartesian.path = "line.csv";
  cartesian.has_path_text = true;
  cartesian.path_text = path;
  const Table a = csv(run(s, cartesian));
  ASSERT_EQ(a.rows.size(), 8u);
  EXPECT_EQ(a.columns.at(4), "qx");
  std::string joints = "q1,q2,q3,q4,q5,q6\n";
  for (std::size_t r = 0; r < a.rows.size(); ++r) {
    for (int j = 0; j < 6; ++j) joints += (j ? "," : "") + a.rows[r][a.at(q_name(j))];
    joints += "\n";
  }
  sweep::PoseSpec by_q;
  by_q.path = "q.csv";
  by_q.has_path_text = true;
  by_q.path_text = joints;
  const Table b = csv(run(s, by_q));
  ASSERT_EQ(b.rows.size(), a.rows.size());
  const std::size_t offset = a.at("rank") - b.at("rank");
  for (std::size_t r = 0; r < a.rows.size(); ++r) {
    for (std::size_t c = b.at("rank"); c < b.columns.size(); ++c) {
      EXPECT_EQ(a.columns[c + offset], b.columns[c]);
      EXPECT_EQ(a.rows[r][c + offset], b.rows[r][c]) << "row " << r << " " << b.columns[c];
    }
  }
}

TEST(SweepCartesian, PandaGridOfTcpPositionsAtTheScenariosOrientation) {
  const Scenario s = load_scenario_string(
      "robot: panda\nangle_unit: deg\nq: [0, -20, 0, -120, 0, 100, 45]\n"
      "task: {frame: tool, components: [fx, fy, fz]}\n"
      "manipulator: {force: [0, 0, 10]}\nhuman: {force: [0, 0, 5], limit: [20, 20, 20]}\nfaults: all\n",
      "panda.yaml", ".");
  const Transform start = tool_pose(s.chain, s.state.q);
  sweep::PoseSpec spec;
  spec.cartesian_grid = "x:0.35:0.55:3,y:-0.2:0.2:5";
  const Table t = csv(run(s, spec));
  ASSERT_EQ(t.rows.size(), 15u);
  EXPECT_EQ(t.columns.at(1), "x");
  EXPECT_EQ(t.columns.at(4), "q1");
  int reached = 0;
  for (std::size_t r = 0; r < t.rows.size(); ++r) {
    SCOPED_TRACE("row " + std::to_string(r));
    const Eigen::Vector3d target(0.35 + 0.1 * static_cast<double>(r / 5), -0.2 + 0.1 * static_cast<double>(r % 5),
                                 start.translation().z());
    EXPECT_NEAR(std::stod(t.rows[r][1]), target.x(), 1e-15);
    EXPECT_NEAR(std::stod(t.rows[r][2]), target.y(), 1e-15);
    EXPECT_EQ(std::stod(t.rows[r][3]), start.translation().z());
    if (t.rows[r][t.at("status")] == "unreachable") continue;
    ++reached;
    Eigen::VectorXd q = row_q(t, r, 7) * (std::numbers::pi / 180.0);
    const Transform at = tool_pose(s.chain, q);
    // The row's q is printed in degrees to 17 digits: the round trip costs ~1e-15 rad.
    EXPECT_LT((at.translation() - target).norm(), 1e-9);
    EXPECT_LT(Eigen::AngleAxisd(at.linear().transpose() * start.linear()).angle(), 1e-9);
  }
  EXPECT_EQ(reached, 15);  // all within the Panda's reach at this orientation
}

TEST(SweepCartesian, BadOptionsAreOneLineErrorsNamingTheOption) {
  const Scenario s = load_scenario_string(kUr5e, "push.yaml", ".");
  const auto error = [&](sweep::PoseSpec spec) -> std::string {
    try {
      const sweep::Plan plan(s, spec, false);
    } catch (const std::invalid_argument& e) {
      return e.what();
    }
    return "accepted";
  };
  sweep::PoseSpec spec;
  spec.cartesian_grid = "x:0:1:3,w:0:1:2";
  EXPECT_EQ(error(spec), "--cartesian-grid entry 2: the axis 'w' is not x, y or z");
  spec.cartesian_grid = "x:0:1:3,x:0:1:2";
  EXPECT_EQ(error(spec), "--cartesian-grid entry 2: the axis x is given twice");
  spec.cartesian_grid = "x:0:1:1000,y:0:1:1000,z:0:1:2";
  EXPECT_NE(error(spec).find("--cartesian-grid: more than 1000000 poses"), std::string::npos);
  spec.cartesian_grid = "x:0:1";
  EXPECT_NE(error(spec).find("is not AXIS:FROM:TO:COUNT"), std::string::npos);
  spec.cartesian_grid = "x:0:nan:3";
  EXPECT_NE(error(spec).find("--cartesian-grid entry 1 TO 'nan'"), std::string::npos) << error(spec);
  spec.grid = "1:0:1:3";
  EXPECT_NE(error(spec).find("give exactly one of"), std::string::npos);
  sweep::PoseSpec step;
  step.grid = "1:0:1:3";
  step.max_step = "5";
  EXPECT_EQ(error(step), "--max-step needs a Cartesian --path (x,y,z columns)");
  sweep::PoseSpec bad_path;
  bad_path.path = "p.csv";
  bad_path.has_path_text = true;
  bad_path.path_text = "x,y,z\n0.3,0.1\n";
  EXPECT_NE(error(bad_path).find("--path 'p.csv':2: 2 values, the header has 3"), std::string::npos) << error(bad_path);
  bad_path.path_text = "x,y,z\n0.3,0.1,0.2\n";
  bad_path.max_step = "-1";
  EXPECT_EQ(error(bad_path), "--max-step '-1' must be > 0");
}

}  // namespace
}  // namespace ftforce
