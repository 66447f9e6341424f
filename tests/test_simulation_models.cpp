// test_simulation_models.cpp — the simulation's models in SI units against independent
// references: a known force on a point hold of stiffness k moves the tool F/k, a known moment
// on a weld of rotational stiffness k_r turns it M/k_r, a wall of normal stiffness k is pressed
// F/k (the tool's pose from ftforce's kinematics at the simulated q, not MuJoCo's); the
// summary's norms by unit recomputed from the series (JSON and CSV); the events (contact lost
// on a wall, the human at a limit, a motor at its torque limit, the tool moved); the default
// switch-on against the step on the Panda.
#include "ftforce/kinematics.hpp"
#include "ftforce/scenario.hpp"
#include "ftforce/simulation.hpp"
#include "ftforce/solver.hpp"

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <Eigen/Geometry>

#include <algorithm>
#include <cmath>
#include <sstream>
#include <string>
#include <vector>

namespace {

namespace sim = ftforce::sim;
using ftforce::Scenario;

#define REQUIRE_MUJOCO() \
  if (!sim::available()) GTEST_SKIP() << "built without MuJoCo (FTFORCE_WITH_MUJOCO=OFF)"

Scenario scenario_of(const std::string& yaml) { return ftforce::load_scenario_string(yaml, "test.yaml", ""); }

std::string text(const Eigen::VectorXd& x) {
  std::ostringstream out;
  out << "[" << x.transpose() << "]";
  return out.str();
}

// The step of the series last before time t.
const sim::Sample& at(const sim::Outcome& o, double t) {
  const auto it = std::lower_bound(o.samples.begin(), o.samples.end(), t,
                                   [](const sim::Sample& x, double v) { return x.t < v - 1e-12; });
  return *(it == o.samples.begin() ? it : it - 1);
}

const char* kPumaForceBase =
    "robot: puma560\nangle_unit: deg\nq: [25, 60, 10, 0, 10, 0]\n"
    "task: {frame: base, components: [fx, fy, fz], joints: [1, 2, 3]}\n"
    "manipulator: {force: [40, 60, -20]}\nhuman: {force: [10, 20, -5], limit: [30, 30, 30]}\nfaults: [[2]]\n";

TEST(SimulationModels, AKnownForceMovesAPointHoldOfStiffnessKByFOverK) {
  REQUIRE_MUJOCO();
  // Without gravity the hold carries F = [50, 80, -25] N (the motors' J^T F_m and the human's
  // hand); the tool settles F / k from where it started. Two stiffnesses, two damping ratios.
  for (const double k : {1.0e5, 4.0e5}) {
    for (const double zeta : {1.0, 0.5}) {
      std::ostringstream section;
      section << "simulation:\n  duration: 2.0\n  gravity: false\n  hold: {type: point, stiffness: " << k
              << ", damping_ratio: " << zeta << "}\n  fault: {joints: [2], at: 1.9}\n";
      const Scenario s = scenario_of(std::string(kPumaForceBase) + section.str());
      const sim::Outcome o = sim::simulate(s);
      ASSERT_LT((o.summary.force_before - Eigen::Vector3d(50, 80, -25)).norm(), 1e-2 * 95.0) << text(o.summary.force_before);
      const Eigen::Vector3d force = o.summary.force_before;  // what the hold carries
      const Eigen::Vector3d start = ftforce::tool_pose(s.chain, s.state.q).translation();
      const Eigen::VectorXd q = at(o, 1.9).q;
      const Eigen::Vector3d moved = ftforce::tool_pose(s.chain, q).translation() - start;
      const Eigen::Vector3d expected = force / k;
      EXPECT_LT((moved - expected).norm(), 0.02 * expected.norm())
          << "k " << k << " zeta " << zeta << ": moved " << text(moved) << " expected " << text(expected);
    }
  }
}

TEST(SimulationModels, AKnownMomentTurnsAWeldOfRotationalStiffnessByMOverK) {
  REQUIRE_MUJOCO();
  // A wrench task off the wrist singularity (q5 = 10 deg): the weld carries the commanded
  // force and moment; the tool moves F / k and turns M / k_r (about the tool point).
  for (const double kr : {200.0, 1000.0}) {
    std::ostringstream yaml;
    yaml << "robot: puma560\nangle_unit: deg\nq: [25, 60, 10, 0, 10, 0]\n"
            "task: {frame: base, components: [fx, fy, fz, mx, my, mz], joints: [1, 2, 3, 4, 5, 6]}\n"
            "manipulator: {force: [40, 60, -20, 2, -1, 1.5]}\n"
            "human: {force: [10, 20, -5, 0, 0, 0], limit: [30, 30, 30, 5, 5, 5]}\nfaults: [[2]]\n"
            "simulation:\n  duration: 2.0\n  gravity: false\n  hold: {type: weld, stiffness: 1.0e5, "
            "rotational_stiffness: "
         << kr << "}\n  fault: {joints: [2], at: 1.9}\n";
    const Scenario s = scenario_of(yaml.str());
    const sim::Outcome o = sim::simulate(s);
    Eigen::VectorXd commanded(6);
    commanded << 50, 80, -25, 2, -1, 1.5;
    ASSERT_LT((o.summary.force_before - commanded).norm(), 1e-2 * commanded.norm()) << text(o.summary.force_before);
    // What the hold carries at the settled pose (the arm moved F / k: its torques make a
    // slightly different wrench there, 10 % off in my): the spring's law is about that.
    const Eigen::VectorXd wrench = o.summary.force_before;
    const ftforce::Transform start = ftforce::tool_pose(s.chain, s.state.q);
    const ftforce::Transform now = ftforce::tool_pose(s.chain, at(o, 1.9).q);
    const Eigen::AngleAxisd turn(now.linear() * start.linear().transpose());
    const Eigen::Vector3d turned = turn.angle() * turn.axis();
    const Eigen::Vector3d expected = wrench.tail<3>() / kr;
    EXPECT_LT((turned - expected).norm(), 0.02 * expected.norm())
        << "k_r " << kr << ": turned " << text(turned) << " expected " << text(expected);
    const Eigen::Vector3d moved = now.translation() - start.translation();
    const Eigen::Vector3d expected_move = wrench.head<3>() / 1.0e5;
    EXPECT_LT((moved - expected_move).norm(), 0.02 * expected_move.norm()) << text(moved);
  }
}

TEST(SimulationModels, AWallOfStiffnessKIsPressedByFOverK) {
  REQUIRE_MUJOCO();
  // The tool pushes 70 N down on a table (normal +z): the contact gives way F / k (with F
  // what it carries).
  const Scenario s = scenario_of(
      "robot: puma560\nangle_unit: deg\nq: [25, 60, 10, 0, 10, 0]\n"
      "task: {frame: base, components: [fx, fy, fz], joints: [1, 2, 3]}\n"
      "manipulator: {force: [0, 0, -60]}\nhuman: {force: [0, 0, -10], limit: [20, 20, 20]}\nfaults: [[2]]\n"
      "simulation:\n  duration: 1.5\n  gravity: false\n  hold: {type: wall, normal: [0, 0, 1], stiffness: 2.0e5}\n"
      "  fault: {joints: [2], at: 1.4}\n");
  const sim::Outcome o = sim::simulate(s);
  ASSERT_LT((o.summary.force_before - Eigen::Vector3d(0, 0, -70)).norm(), 0.1) << text(o.summary.force_before);
  const double dz = ftforce::tool_pose(s.chain, at(o, 1.4).q).translation().z() -
                    ftforce::tool_pose(s.chain, s.state.q).translation().z();
  const double fz = o.summary.force_before[2];
  EXPECT_NEAR(dz, fz / 2.0e5, 0.02 * 70.0 / 2.0e5);
}

// The force and moment parts of a vector over `components` (names "fx" ... "mz").
double part_norm(const Eigen::VectorXd& v, const std::vector<std::string>& components, bool moment) {
  double sum = 0.0;
  for (std::size_t i = 0; i < components.size(); ++i) {
    if ((components[i][0] == 'm') == moment) sum += v[static_cast<Eigen::Index>(i)] * v[static_cast<Eigen::Index>(i)];
  }
  return std::sqrt(sum);
}

const char* kWrenchSection =
    "robot: puma560\nangle_unit: deg\nq: [25, 60, 10, 0, 10, 0]\n"
    "task: {frame: tool, components: [fx, fy, fz, mx, my, mz], joints: [1, 2, 3, 4, 5, 6]WEIGHTS}\n"
    "manipulator: {force: [45, 70, 5, 1, 2, 0.5]}\n"
    "human: {force: [5, 10, 5, 0, 0, 0], limit: [20, 20, 20, 5, 5, 5]}\nfaults: [[2]]\n"
    "simulation:\n  duration: 1.0\n  hold: {type: weld}\n  fault: {joints: [2], at: 0.3}\n";

std::string wrench_case(const std::string& weights) {
  std::string yaml = kWrenchSection;
  yaml.replace(yaml.find("WEIGHTS"), 7, weights);
  return yaml;
}

TEST(SimulationModels, TheSummaryKeepsNewtonsAndNewtonMetresApartInJsonAndCsv) {
  REQUIRE_MUJOCO();
  // A wrench task: the peaks and final norms by unit, recomputed here from the series; the
  // weighted peak with the task's weights; the CSV's rows say their unit and carry their
  // unit's numbers. No key of the old mixed norm.
  for (const std::string& weights : {std::string(), std::string(", weights: [1, 1, 1, 10, 10, 10]")}) {
    const Scenario s = scenario_of(wrench_case(weights));
    const sim::Outcome o = sim::simulate(s);
    const std::vector<std::string>& c = o.components;
    ASSERT_EQ(c.size(), 6u);
    const Eigen::VectorXd before = at(o, 0.3).force;
    double peak_force = 0.0, peak_moment = 0.0, peak_weighted = 0.0;
    Eigen::VectorXd w = Eigen::VectorXd::Ones(6);
    if (!weights.empty()) w << 1, 1, 1, 10, 10, 10;
    for (const sim::Sample& x : o.samples) {
      if (x.t < 0.3 - 1e-12) continue;
      const Eigen::VectorXd jump = x.force - before;
      peak_force = std::max(peak_force, part_norm(jump, c, false));
      peak_moment = std::max(peak_moment, part_norm(jump, c, true));
      peak_weighted = std::max(peak_weighted, jump.cwiseProduct(w).norm());
    }
    const nlohmann::json j = nlohmann::json::parse(sim::summary_json(o));
    EXPECT_FALSE(j.contains("peak_jump_norm"));
    EXPECT_DOUBLE_EQ(j["peak_force_jump"].get<double>(), peak_force);
    EXPECT_DOUBLE_EQ(j["peak_moment_jump"].get<double>(), peak_moment);
    EXPECT_GT(peak_moment, 0.1);
    const Eigen::VectorXd final_jump = o.samples.back().force - before;
    EXPECT_NEAR(j["final_force_jump_norm"].get<double>(), part_norm(final_jump, c, false), 1e-9);
    EXPECT_NEAR(j["final_moment_jump_norm"].get<double>(), part_norm(final_jump, c, true), 1e-9);
    EXPECT_TRUE(j.contains("settling_band_moment"));
    EXPECT_EQ(j["human_peak"].size(), 6u);
    if (weights.empty()) {
      EXPECT_FALSE(j.contains("peak_weighted_jump"));
    } else {
      EXPECT_DOUBLE_EQ(j["peak_weighted_jump"].get<double>(), peak_weighted);
    }
    // CSV: a unit column, and each row's peak is its unit's.
    const std::string csv = sim::summary_csv(o);
    std::istringstream lines(csv);
    std::string line;
    std::getline(lines, line);
    EXPECT_EQ(line.substr(0, 15), "component,unit,");
    for (int i = 0; i < 6; ++i) {
      std::getline(lines, line);
      std::vector<std::string> cells;
      std::istringstream row(line);
      for (std::string cell; std::getline(row, cell, ',');) cells.push_back(cell);
      ASSERT_EQ(cells.size(), 16u) << line;
      const bool moment = i >= 3;
      EXPECT_EQ(cells[1], moment ? "N m" : "N") << line;
      EXPECT_NEAR(std::stod(cells[9]), moment ? peak_moment : peak_force, 1e-6 * (1.0 + peak_force)) << line;
    }
  }
  // A force task has neither moment key.
  const nlohmann::json f = nlohmann::json::parse(sim::summary_json(sim::simulate(scenario_of(
      std::string(kPumaForceBase) + "simulation:\n  duration: 0.5\n  fault: {joints: [2], at: 0.3}\n"))));
  EXPECT_FALSE(f.contains("peak_moment_jump"));
  EXPECT_FALSE(f.contains("final_moment_jump_norm"));
  EXPECT_TRUE(f.contains("peak_force_jump"));
}

const sim::Event* find_event(const sim::Outcome& o, sim::EventKind kind) {
  for (const sim::Event& e : o.summary.events) {
    if (e.kind == kind) return &e;
  }
  return nullptr;
}

TEST(SimulationModels, AUr5eLosingItsWallReportsIt) {
  REQUIRE_MUJOCO();
  // The UR5e pushes 35 N down on a table (30 N from its motors, 5 N from the human); its elbow
  // fails, and the static jump lifts the tool by 66 N: more than the push. The contact is
  // lost at the fault, and the event says when.
  const Scenario s = scenario_of(
      "robot: ur5e\nangle_unit: deg\nq: [10, -69, 31, -110, -94, -1]\n"
      "task: {frame: base, components: [fx, fy, fz], joints: [1, 2, 3]}\n"
      "manipulator: {force: [0, 0, -30]}\nhuman: {force: [0, 0, -5], limit: [20, 20, 25]}\nfaults: [[3]]\n"
      "simulation:\n  duration: 1.0\n  hold: {type: wall, normal: [0, 0, 1], friction: 1.0}\n"
      "  fault: {joints: [3], at: 0.5}\n");
  const sim::Outcome o = sim::simulate(s);
  ASSERT_GT(o.summary.static_jump_at_fault[2], 35.0) << text(o.summary.static_jump_at_fault);
  const sim::Event* lost = find_event(o, sim::EventKind::ContactLost);
  ASSERT_NE(lost, nullptr);
  EXPECT_GE(lost->time, 0.5 - 1e-12);
  EXPECT_LT(lost->time, 0.51);
  // The force on the wall is then zero, not the static -35 + 66 N.
  EXPECT_LT(at(o, lost->time + 0.001).force.norm(), 1.0) << text(at(o, lost->time + 0.001).force);
  const nlohmann::json j = nlohmann::json::parse(sim::summary_json(o));
  bool listed = false;
  for (const auto& e : j["events"]) listed = listed || e["kind"] == "contact_lost";
  EXPECT_TRUE(listed);
  bool warned = false;
  for (const std::string& w : o.warnings) warned = warned || w.find("contact_lost") != std::string::npos;
  EXPECT_TRUE(warned);
  // Pushing with a fault that keeps it pressed (joint 2 here: dF0 lifts by less): no loss.
  Scenario pressed = s;
  pressed.simulation->fault.joints = ftforce::FaultSet{0};
  EXPECT_EQ(find_event(sim::simulate(pressed), sim::EventKind::ContactLost), nullptr);
}

TEST(SimulationModels, TheHumanAtALimitAMotorAtItsLimitAndAToolThatMovesAreEvents) {
  REQUIRE_MUJOCO();
  // Case II robot_first: the strategy asks the human for fx = 20 N, their limit; they reach
  // it after their reaction (0.2 s) and a few time constants (0.1 s).
  const auto case_two_with = [](const std::string& manipulator) {
    return "robot: puma560\nangle_unit: deg\nq: [25, 60, 10, 0, 0, 0]\n"
           "task: {frame: tool, components: [fx, fy, fz], joints: [1, 2, 3]}\n"
           "manipulator: {force: [45, 70, 5]" + manipulator + "}\nhuman: {force: [5, 10, 5], limit: [20, 20, 20]}\n"
           "faults: [[2]]\n";
  };
  const std::string case_two = case_two_with("");
  const sim::Outcome o = sim::simulate(scenario_of(case_two + "simulation:\n  duration: 2.0\n  fault: {joints: [2], at: 0.5}\n"));
  const sim::Event* human = find_event(o, sim::EventKind::HumanAtLimit);
  ASSERT_NE(human, nullptr);
  EXPECT_EQ(human->index, 0);
  EXPECT_GT(human->time, 0.7);
  EXPECT_NEAR(at(o, human->time + 0.001).human[0], 20.0, 0.03);
  EXPECT_NE(human->detail.find("fx"), std::string::npos) << human->detail;
  EXPECT_EQ(find_event(o, sim::EventKind::TorqueAtLimit), nullptr);
  EXPECT_EQ(find_event(o, sim::EventKind::ToolMoved), nullptr);
  // The same with motor limits of 13, 20, 20 N m: joint 1 needs 14.6 N m after the
  // compensation, its motor gives 40 N m, and the event names it.
  const sim::Outcome limited = sim::simulate(scenario_of(
      case_two_with(", torque_limit: [13, 20, 20]") +
      "simulation:\n  duration: 1.0\n  gravity: false\n  fault: {joints: [2], at: 0.5}\n"));
  const sim::Event* motor = find_event(limited, sim::EventKind::TorqueAtLimit);
  ASSERT_NE(motor, nullptr);
  EXPECT_GE(motor->time, 0.51 - 1e-12);
  for (const sim::Sample& x : limited.samples) EXPECT_LE(std::abs(x.torque[0]), 13.0 + 1e-9) << x.t;
  // A wall the tool slides on: the tool moves more than 1 cm.
  const sim::Outcome slide = sim::simulate(scenario_of(
      "robot: ur5e\nangle_unit: deg\nq: [10, -69, 31, -110, -94, -1]\n"
      "task: {frame: base, components: [fx, fy, fz], joints: [1, 2, 3]}\n"
      "manipulator: {force: [0, 0, -30]}\nhuman: {force: [0, 0, -5], limit: [20, 20, 25]}\nfaults: [[3]]\n"
      "simulation:\n  duration: 1.0\n  hold: {type: wall, normal: [0, 0, 1], friction: 1.0}\n"
      "  fault: {joints: [3], at: 0.5}\n  detection_delay: 0.1\n"));
  const sim::Event* moved = find_event(slide, sim::EventKind::ToolMoved);
  ASSERT_NE(moved, nullptr);
  EXPECT_GT(moved->time, 0.5);
}

TEST(SimulationModels, TheHumanFollowsTheirTargetWithTheTimeConstantAfterTheReaction) {
  REQUIRE_MUJOCO();
  // A stiff point hold barely moves: the human's force is their first-order loop alone,
  // h(t) = target + (h0 - target) exp(-(t - at - reaction) / tau), from the strategy's target.
  const Scenario s = scenario_of(
      std::string(kPumaForceBase) +
      "simulation:\n  duration: 1.2\n  fault: {joints: [2], at: 0.3}\n  strategy: human_first\n"
      "  human: {reaction_time: 0.15, time_constant: 0.08}\n");
  const sim::Outcome o = sim::simulate(s);
  ftforce::Solver solver(s.chain, s.task, s.options);
  ftforce::Result r;
  solver.solve(s.state, s.simulation->fault.joints, ftforce::Strategy::HumanFirst, r);
  const Eigen::VectorXd h0 = s.state.human_force;
  const Eigen::VectorXd target = r.human_force;
  ASSERT_GT((target - h0).norm(), 1.0);
  EXPECT_LT((at(o, 0.449).human - h0).norm(), 0.05) << "before the reaction";
  for (const double dt : {0.04, 0.08, 0.2}) {
    const Eigen::VectorXd expected = target + (h0 - target) * std::exp(-dt / 0.08);
    EXPECT_LT((at(o, 0.45 + dt).human - expected).norm(), 0.03 * (target - h0).norm())
        << dt << ": " << text(at(o, 0.45 + dt).human) << " expected " << text(expected);
  }
}

TEST(SimulationModels, TheDefaultSwitchOnKeepsThePandasPeakWithinTenPercentOfTheJump) {
  REQUIRE_MUJOCO();
  // examples/scenarios/panda_wrench.yaml, its only and worst fault (joint 4), a default
  // simulation (weld, 10 ms detection): the force the human feels peaks within 10 % of the
  // jump at the fault, and the end is the strategy's.
  Scenario wrench = ftforce::load_scenario_file(std::string(FTFORCE_SOURCE_DIR) + "/examples/scenarios/panda_wrench.yaml");
  wrench.simulation = sim::Settings{};
  wrench.simulation->fault.joints = ftforce::FaultSet{3};
  const sim::Outcome o = sim::simulate(wrench);
  const double jump = part_norm(o.summary.jump_at_fault, o.components, false);
  ASSERT_GT(jump, 20.0);
  EXPECT_LE(o.summary.peak_force_jump, 1.1 * jump) << "peak " << o.summary.peak_force_jump << " jump " << jump;
  EXPECT_LT((o.summary.final_jump - o.summary.static_final_jump).norm(), 0.02 * o.summary.static_jump_at_fault.norm());
  // The redundant Panda force task of RedundantTasksSettle...: a step of U into the stiff
  // hold gives a spike of more than twice the jump within the first 20 ms; the default ramp
  // keeps the switch-on within 10 % of it.
  const Scenario redundant = scenario_of(
      "robot: panda\nangle_unit: deg\nq: [0, -30, 0, -120, 0, 90, 45]\ntask: {frame: tool, components: [fx, fy, fz]}\n"
      "manipulator: {force: [10, 20, 30]}\nhuman: {force: [5, 5, 5], limit: [30, 30, 30]}\nfaults: [[4]]\n"
      "simulation:\n  duration: 0.8\n  fault: {joints: [4], at: 0.5}\n");
  const auto switch_on_peak = [](const sim::Outcome& run, double from, double to) {
    const Eigen::VectorXd before = at(run, 0.5).force;
    double peak = 0.0;
    for (const sim::Sample& x : run.samples) {
      if (x.t >= from - 1e-12 && x.t <= to + 1e-12) peak = std::max(peak, (x.force - before).norm());
    }
    return peak;
  };
  const double ramp = sim::Settings{}.controller.ramp;
  ASSERT_GT(ramp, 0.0);
  const sim::Outcome ramped = sim::simulate(redundant);
  Scenario stepped = redundant;
  stepped.simulation->controller.ramp = 0.0;
  const sim::Outcome step = sim::simulate(stepped);
  const double redundant_jump = ramped.summary.jump_at_fault.norm();
  EXPECT_LE(switch_on_peak(ramped, 0.51, 0.51 + ramp), 1.1 * redundant_jump);
  EXPECT_GT(switch_on_peak(step, 0.51, 0.51 + ramp), 2.0 * redundant_jump);
}

}  // namespace
