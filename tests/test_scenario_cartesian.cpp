// test_scenario_cartesian.cpp — the scenario's Cartesian sections (src/scenario_cartesian.cpp):
// `tool:` and `pose:` with `q_seed`.
// Room: ik's tests of the scenario reader; reads scenario, analysis, report, kinematics.
//   - a scenario by pose (quaternion or rpy) reaches its pose by forward kinematics within
//     1e-9 and gives the same solve, byte for byte, as the scenario by the q it found;
//   - position only with `keep`: the kept joints stay at their q_seed values, the position
//     is reached;
//   - `tool:` moves the task frame to the TCP (flange pose times the rpy offset, against a
//     rotation written out by hand) and adds the payload's gravity torque, equal to central
//     finite differences of the payload's potential energy;
//   - every bad tool or pose (and an unreachable one) is one ScenarioError naming the
//     file, the line and the key.
#include "ftforce/analysis.hpp"
#include "ftforce/kinematics.hpp"
#include "ftforce/report.hpp"
#include "ftforce/robots.hpp"
#include "ftforce/scenario.hpp"

#include <gtest/gtest.h>

#include <Eigen/Geometry>

#include <cmath>
#include <cstdio>
#include <numbers>
#include <string>
#include <vector>

namespace ftforce {
namespace {

constexpr double kDeg = std::numbers::pi / 180.0;

std::string number(double v) {
  char text[40];
  std::snprintf(text, sizeof text, "%.17g", v);
  return text;
}

std::string list(const Eigen::VectorXd& v, double factor = 1.0) {
  std::string out = "[";
  for (int i = 0; i < v.size(); ++i) out += (i > 0 ? ", " : "") + number(v[i] * factor);
  return out + "]";
}

// The UR5e pushing (examples/scenarios/ur5e_urdf_push.yaml's task) with `where` in place of
// the pose: `where` takes lines 3.. (so lines below shift with it).
std::string ur5e(const std::string& where, const std::string& unit = "deg") {
  return "robot: ur5e\n"
         "angle_unit: " + unit + "\n" + where +
         "task: {frame: tool, components: [fx, fy, fz], joints: [1, 2, 3, 4, 5, 6]}\n"
         "manipulator: {force: [5, -5, 30]}\n"
         "human: {force: [2, 0, 10], limit: [15, 15, 25]}\n"
         "faults: [[3], [2]]\n";
}

double angle_between(const Eigen::Matrix3d& a, const Eigen::Matrix3d& b) {
  return Eigen::AngleAxisd(a.transpose() * b).angle();
}

const Eigen::VectorXd kUr5eQ = (Eigen::VectorXd(6) << 20, -110, 100, -80, -90, 10).finished() * kDeg;

TEST(ScenarioPose, SolvesAsTheScenarioByTheQItFound) {
  const std::string tool = "tool: {offset: {xyz: [0, 0, 0.12], rpy: [0, 0, 30]}, payload: {mass: 1.5, com: [0, 0.02, -0.04]}}\n";
  const Chain tcp = load_scenario_string(ur5e(tool + "q: [20, -110, 100, -80, -90, 10]\n"), "q.yaml", ".").chain;
  const Transform target = tool_pose(tcp, kUr5eQ);
  const Eigen::Quaterniond quaternion(target.linear());
  const Eigen::Vector3d ypr = target.linear().eulerAngles(2, 1, 0);  // R = Rz(y) Ry(p) Rx(r)
  const std::string position = "  position: " + list(target.translation()) + "\n";
  const std::string by_quaternion =
      "pose:\n" + position + "  orientation: {quaternion: [" + number(quaternion.x()) + ", " + number(quaternion.y()) +
      ", " + number(quaternion.z()) + ", " + number(quaternion.w()) + "]}\n";
  const std::string by_rpy = "pose:\n" + position + "  orientation: {rpy: [" + number(ypr[2] / kDeg) + ", " +
                             number(ypr[1] / kDeg) + ", " + number(ypr[0] / kDeg) + "]}\n";
  for (const std::string& pose : {by_quaternion, by_rpy}) {
    SCOPED_TRACE(pose);
    const Scenario s = load_scenario_string(ur5e(tool + pose), "case.yaml", ".");
    ASSERT_TRUE(s.pose.has_value());
    EXPECT_EQ(s.pose->ik.status, IkStatus::Ok);
    EXPECT_FALSE(s.pose->has_seed);
    const Transform reached = tool_pose(s.chain, s.state.q);
    EXPECT_LT((reached.translation() - target.translation()).norm(), 1e-9);
    EXPECT_LT(angle_between(reached.linear(), target.linear()), 1e-9);
    for (int i = 0; i < s.chain.dof(); ++i) {
      EXPECT_GE(s.state.q[i], s.chain.joint(i).q_min);
      EXPECT_LE(s.state.q[i], s.chain.joint(i).q_max);
    }
    ASSERT_EQ(s.notes.size(), 1u);
    EXPECT_NE(s.notes[0].find("pose: inverse kinematics gave q = ["), std::string::npos) << s.notes[0];
    EXPECT_NE(s.notes[0].find("] deg"), std::string::npos) << s.notes[0];

    // The same file with the q it found, written in rad to 17 digits: the same bits in, so
    // the same report out (the solve knows nothing of where q came from).
    // (The tool's rpy, 30 deg, written in rad too: the reader multiplies by pi / 180 as here.)
    const std::string tool_rad = "tool: {offset: {xyz: [0, 0, 0.12], rpy: [0, 0, " + number(30 * kDeg) +
                                 "]}, payload: {mass: 1.5, com: [0, 0.02, -0.04]}}\n";
    const Scenario by_q = load_scenario_string(ur5e(tool_rad + "q: " + list(s.state.q) + "\n", "rad"), "case.yaml", ".");
    ASSERT_TRUE(tool_pose(by_q.chain, s.state.q).isApprox(reached, 0.0));
    ASSERT_EQ(by_q.state.q, s.state.q);
    EXPECT_TRUE(by_q.notes.empty());
    const std::string a = report::to_json(analysis::run(s));
    const std::string b = report::to_json(analysis::run(by_q));
    EXPECT_EQ(a, b);
    EXPECT_NE(a.find("\"status\""), std::string::npos);
  }
}

TEST(ScenarioPose, PositionOnlyKeepsTheKeptJointsAtTheirSeed) {
  const Chain panda = robots::panda();
  const Eigen::VectorXd q = (Eigen::VectorXd(7) << 0.3, -0.4, 0.2, -2.0, 0.1, 1.8, 0.6).finished();
  const Eigen::Vector3d target = tool_pose(panda, q).translation();
  const Eigen::VectorXd seed = (Eigen::VectorXd(7) << 0.35, 0.0, 0.0, -1.5, 0.0, 1.5, -0.7).finished();
  const std::string text = "robot: panda\nangle_unit: rad\n"
                           "pose: {position: " + list(target) + ", keep: [1, panda_joint7]}\n"
                           "q_seed: " + list(seed) + "\n"
                           "task: {frame: tool, components: [fx, fy, fz]}\n"
                           "manipulator: {force: [0, 0, 10]}\n"
                           "human: {force: [0, 0, 5], limit: [20, 20, 20]}\n"
                           "faults: all\n";
  const Scenario s = load_scenario_string(text, "case.yaml", ".");
  ASSERT_TRUE(s.pose.has_value());
  EXPECT_TRUE(s.pose->position_only);
  EXPECT_TRUE(s.pose->has_seed);
  EXPECT_TRUE(s.pose->keep.contains(0));
  EXPECT_TRUE(s.pose->keep.contains(6));
  EXPECT_EQ(s.pose->keep.size(), 2);
  EXPECT_EQ(s.state.q[0], seed[0]);
  EXPECT_EQ(s.state.q[6], seed[6]);
  EXPECT_LT((tool_pose(s.chain, s.state.q).translation() - target).norm(), 1e-9);
  EXPECT_TRUE(std::isnan(s.pose->ik.orientation_error));
  EXPECT_NE(s.notes.at(0).find("from the position"), std::string::npos) << s.notes[0];
}

// The payload's potential energy alone, -m g . c, with c its centre of mass in the base frame.
double payload_energy(const Chain& tcp, double mass, const Eigen::Vector3d& com, const Eigen::VectorXd& q) {
  return -mass * tcp.gravity().dot(tool_pose(tcp, q) * com);
}

TEST(ScenarioTool, MovesTheTaskFrameAndAddsThePayloadsGravityTorque) {
  const std::string bare_text = "robot: panda\nangle_unit: deg\nq: [10, -20, 15, -120, 5, 100, 30]\n"
                                "task: {frame: tool, components: [fx, fy, fz]}\n"
                                "manipulator: {force: [0, 0, 10]}\n"
                                "human: {force: [0, 0, 5], limit: [20, 20, 20]}\n"
                                "faults: all\n";
  const std::string tool = "tool:\n  offset: {xyz: [0.01, -0.02, 0.1], rpy: [0, 90, 0]}\n"
                           "  payload: {mass: 2, com: [0.03, 0, 0.05]}\n";
  const Scenario bare = load_scenario_string(bare_text, "bare.yaml", ".");
  const Scenario s = load_scenario_string(bare_text + tool, "tool.yaml", ".");
  ASSERT_TRUE(s.tool.has_value());
  EXPECT_EQ(s.tool->mass, 2.0);
  const Eigen::VectorXd& q = s.state.q;

  // rpy [0, 90, 0] deg is Ry(90 deg): x -> -z, z -> x.
  Eigen::Matrix3d ry;
  ry << 0, 0, 1, 0, 1, 0, -1, 0, 0;
  const Transform flange = tool_pose(bare.chain, q);
  const Transform tcp = tool_pose(s.chain, q);
  EXPECT_LT((tcp.translation() - flange * Eigen::Vector3d(0.01, -0.02, 0.1)).norm(), 1e-12);
  EXPECT_LT((tcp.linear() - flange.linear() * ry).norm(), 1e-12);

  // G with the payload minus G without = the gradient of the payload's potential energy.
  const JointVector added = gravity_torque(s.chain, q) - gravity_torque(bare.chain, q);
  const double h = 1e-6;
  for (int i = 0; i < s.chain.dof(); ++i) {
    Eigen::VectorXd plus = q, minus = q;
    plus[i] += h;
    minus[i] -= h;
    const Eigen::Vector3d com(0.03, 0, 0.05);
    const double numeric = (payload_energy(s.chain, 2.0, com, plus) - payload_energy(s.chain, 2.0, com, minus)) / (2 * h);
    EXPECT_NEAR(added[i], numeric, 1e-6 * (1 + std::abs(numeric))) << "joint " << i + 1;
  }
  EXPECT_GT(added.norm(), 1.0);  // 2 kg at the hand is felt

  // The solve sees it: the report's gravity torque is the chain's.
  const report::Report r = analysis::run(s);
  ASSERT_EQ(r.gravity_torque.size(), 7);
  for (int i = 0; i < 7; ++i) EXPECT_NEAR(r.gravity_torque[i], gravity_torque(s.chain, q)[i], 1e-12);
}

struct Refusal {
  std::string text;
  int line;
  std::string key;
  std::string problem;  // a piece of the problem
};

TEST(ScenarioCartesian, RefusalsNameTheFileTheLineAndTheKey) {
  const std::string reach = "pose:\n  position: [0.3, 0.2, 0.4]\n";
  const std::vector<Refusal> cases = {
      {ur5e(reach + "q: [0, 0, 0, 0, 0, 0]\n"), 5, "q", "give q or pose, not both"},
      {ur5e("q: [0, -90, 90, 0, 0, 0]\nq_seed: [0, 0, 0, 0, 0, 0]\n"), 4, "q_seed", "pose:, which is not given"},
      {ur5e(""), 0, "q", "missing required key"},
      {ur5e("pose:\n  position: [5, 0, 0]\n"), 3, "pose", "beyond the arm's reach"},
      {ur5e("pose:\n  position: [0.3, 0.2, 0.4]\n  orientation: {quaternion: [0, 0, 0, 2]}\n"), 5,
       "pose.orientation.quaternion", "not a unit quaternion"},
      {ur5e("pose:\n  position: [0.3, 0.2, 0.4]\n  orientation: {quaternion: [0, 0, 0, 1], rpy: [0, 0, 0]}\n"), 5,
       "pose.orientation.rpy", "quaternion or rpy, not both"},
      {ur5e("pose:\n  position: [0.3, 0.2, 0.4]\n  orientation: {}\n"), 5, "pose.orientation", "needs quaternion"},
      {ur5e("pose:\n  position: [0.3, 0.2]\n"), 4, "pose.position", "needs 3 values"},
      {ur5e("pose:\n  orientation: {rpy: [0, 0, 0]}\n"), 3, "pose.position", "missing required key"},
      {ur5e("pose:\n  position: [0.3, 0.2, .nan]\n"), 4, "pose.position[2]", ""},
      {ur5e(reach + "  keep: [wrist_9]\n"), 5, "pose.keep[0]", "no joint 'wrist_9'"},
      {ur5e(reach + "  keep: [1, 2, 3, 4, 5, 6]\n"), 5, "pose.keep", "nothing is left"},
      {ur5e(reach + "  keep: [2, 2]\n"), 5, "pose.keep[1]", "given twice"},
      {ur5e(reach + "  kep: [2]\n"), 5, "pose.kep", "did you mean 'keep'"},
      {ur5e(reach + "q_seed: [0, 0, 0]\n"), 5, "q_seed", "needs 6 values"},
      {ur5e("tool: {ofset: {xyz: [0, 0, 0.1]}}\nq: [0, -90, 90, 0, 0, 0]\n"), 3, "tool.ofset", "did you mean 'offset'"},
      {ur5e("tool: {offset: {xyz: [0, 0, 0.1], rpy: [0, 0]}}\nq: [0, -90, 90, 0, 0, 0]\n"), 3, "tool.offset.rpy",
       "needs 3 values"},
      {ur5e("tool: {payload: {mass: -1}}\nq: [0, -90, 90, 0, 0, 0]\n"), 3, "tool.payload.mass", "must be >= 0"},
      {ur5e("tool: {payload: {com: [0, 0, 0]}}\nq: [0, -90, 90, 0, 0, 0]\n"), 3, "tool.payload.mass",
       "missing required key"},
      {ur5e("tool: [0, 0, 0.1]\nq: [0, -90, 90, 0, 0, 0]\n"), 3, "tool", "expected a map {offset"},
  };
  for (const Refusal& c : cases) {
    SCOPED_TRACE(c.text);
    try {
      (void)load_scenario_string(c.text, "case.yaml", ".");
      ADD_FAILURE() << "accepted";
    } catch (const ScenarioError& e) {
      EXPECT_EQ(e.source(), "case.yaml");
      EXPECT_EQ(e.line(), c.line) << e.what();
      EXPECT_EQ(e.key(), c.key) << e.what();
      EXPECT_NE(e.problem().find(c.problem), std::string::npos) << e.what();
      const std::string prefix = "case.yaml" + (c.line > 0 ? ":" + std::to_string(c.line) : std::string{}) + ": " + c.key + ": ";
      EXPECT_EQ(std::string(e.what()).rfind(prefix, 0), 0u) << e.what();
    }
  }
}

// A payload on a model without link masses: the error says why at the mass's line.
TEST(ScenarioTool, PayloadNeedsLinkMasses) {
  const std::string text = "robot:\n  name: bare\n  convention: standard\n  joints:\n"
                           "    - {type: revolute, a: 0.4, alpha: 0, d: 0, offset: 0}\n"
                           "    - {type: revolute, a: 0.3, alpha: 0, d: 0, offset: 0}\n"
                           "angle_unit: deg\nq: [10, 20]\n"
                           "tool:\n  payload: {mass: 1}\n"
                           "task: {frame: base, components: [fx, fy]}\n"
                           "manipulator: {force: [1, 0]}\nhuman: {force: [0, 0], limit: [5, 5]}\nfaults: all\n";
  try {
    (void)load_scenario_string(text, "case.yaml", ".");
    ADD_FAILURE() << "accepted";
  } catch (const ScenarioError& e) {
    EXPECT_EQ(e.line(), 10) << e.what();
    EXPECT_EQ(e.key(), "tool.payload.mass") << e.what();
    EXPECT_NE(e.problem().find("link masses"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace ftforce
