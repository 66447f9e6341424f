// test_simulation.cpp — the MuJoCo simulation of a fault (ftforce/simulation.hpp) against the
// static model it must reproduce (the Solver's dF0, -P_k (tau_k + G_k) and each strategy's
// final jump, computed here independently of the run), the redundant and brake cases it
// cannot reproduce (their measured agreement pinned), determinism, the scenario's
// `simulation:` section and `ftforce simulate`. Each run is 1-2 s of simulated time: a few
// milliseconds of wall time.
#include "support/cli.hpp"

#include "ftforce/analysis.hpp"
#include "ftforce/kinematics.hpp"
#include "ftforce/robots.hpp"
#include "ftforce/scenario.hpp"
#include "ftforce/simulation.hpp"
#include "ftforce/solver.hpp"

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <numbers>
#include <string>
#include <vector>

namespace {

using ftforce::Scenario;
namespace sim = ftforce::sim;

#define REQUIRE_MUJOCO() \
  if (!sim::available()) GTEST_SKIP() << "built without MuJoCo (FTFORCE_WITH_MUJOCO=OFF)"

// A PUMA 560 force scenario at `q` (deg) with the arm joints 1-3 producing [45, 70, 5] N,
// and its simulation section.
std::string puma_force(const std::string& q, const std::string& simulation) {
  return "robot: puma560\nangle_unit: deg\nq: " + q +
         "\ntask: {frame: tool, components: [fx, fy, fz], joints: [1, 2, 3]}\n"
         "manipulator: {force: [45, 70, 5]}\nhuman: {force: [5, 10, 5], limit: [20, 20, 20]}\n"
         "faults: [[2]]\nsimulation:\n" +
         simulation;
}

Scenario scenario_of(const std::string& yaml) { return ftforce::load_scenario_string(yaml, "test.yaml", ""); }

// The static model recomputed here: a Solver at the scenario's pose.
ftforce::Result static_result(const Scenario& s) {
  ftforce::Solver solver(s.chain, s.task, s.options);
  ftforce::Result r;
  solver.solve(s.state, s.simulation->fault.joints, s.simulation->strategy, r);
  return r;
}

Eigen::VectorXd v(const ftforce::TaskVector& x) { return Eigen::VectorXd(x); }

std::string text(const Eigen::VectorXd& x) {
  std::ostringstream out;
  out << "[" << x.transpose() << "]";
  return out.str();
}

TEST(Simulation, ForceBeforeTheFaultIsTheCommandedForceAtEveryPumaPose) {
  REQUIRE_MUJOCO();
  // Gravity on, compensated from ftforce's G(q): the hold sees exactly J^T-mapped F only when
  // the generated MJCF has the chain's kinematics and inertials (an independent check of the
  // model: a wrong frame, offset or centre of mass shows up as a force error). The hold is a
  // spring, so the arm settles a little off its start (F / k, 1 um at the default 1e8 N/m):
  // the reference is the force the motors' torques make at the pose it settled at,
  // P(q) tau + the human's force, recomputed here by a Solver; and the commanded force to 1e-2.
  for (const std::string q : {"[25, 60, 10, 0, 0, 0]", "[10, 30, -40, 20, 15, 0]", "[-30, 80, -20, 0, -20, 30]"}) {
    const Scenario s = scenario_of(puma_force(q, "  duration: 0.6\n  fault: {joints: [2], at: 0.5}\n"));
    const sim::Outcome o = sim::simulate(s);
    const Eigen::VectorXd expected = Eigen::Vector3d(50, 80, 10);
    EXPECT_LT((o.summary.force_before - expected).norm(), 1e-2) << q << ": " << text(o.summary.force_before);
    ftforce::Solver solver(s.chain, s.task, s.options);
    ASSERT_GE(static_cast<int>(solver.set_state(s.state)), 0);
    const ftforce::TaskJointVector tau = solver.torque();
    const sim::Sample& last = o.samples[o.samples.size() - 101];  // t = 0.499 s, the last before the fault
    ASSERT_NEAR(last.t, 0.499, 1e-9);
    ftforce::Cooperation at = s.state;
    at.q = last.q;
    at.manipulator_force.resize(0);
    at.torque = tau;
    ASSERT_GE(static_cast<int>(solver.set_state(at)), 0);
    const Eigen::VectorXd made = Eigen::VectorXd(solver.manipulator_force()) + last.human;
    EXPECT_LT((o.summary.force_before - made).norm(), 1e-3) << q << ": " << text(o.summary.force_before) << " vs " << text(made);
  }
}

struct Case {
  std::string q;
  int joint;  // 1-based
};

// A task torque loss of `joint` (1-based) at 0.3 s under a point hold, with a quick human
// (0.2 s reaction, 0.05 s time constant): 1.5 s are enough to settle.
std::string settling_section(int joint, const std::string& strategy) {
  return "  duration: 1.5\n  hold: {type: point}\n  fault: {joints: [" + std::to_string(joint) +
         "], at: 0.3, kind: task_torque_loss}\n  strategy: " + strategy +
         "\n  human: {reaction_time: 0.2, time_constant: 0.05}\n";
}

TEST(Simulation, PumaTaskTorqueLossJumpsByDF0AndSettlesAtEachStrategysFinalJump) {
  REQUIRE_MUJOCO();
  // The paper's Case II (q5 = 0: point hold), and other poses and faults of joints 1-3.
  const std::vector<Case> cases = {{"[25, 60, 10, 0, 0, 0]", 2}, {"[25, 60, 10, 0, 0, 0]", 1},
                                   {"[25, 60, 10, 0, 0, 0]", 3}, {"[10, 30, -40, 20, 15, 0]", 2},
                                   {"[-30, 80, -20, 0, -20, 30]", 3}};
  for (const Case& c : cases) {
    for (const std::string strategy : {"robot_first", "human_first", "optimal"}) {
      // Case II with joint 3 locked under optimal has a near-tie (the human's fy and joint 1
      // trade off): it settles because the Solver's tie tolerance keeps the controller's
      // target from flipping between fy = +20 and -20 N as the wrist moves by 1e-8 rad.
      const Scenario s = scenario_of(puma_force(c.q, settling_section(c.joint, strategy)));
      const ftforce::Result expected = static_result(s);
      const sim::Outcome o = sim::simulate(s);
      const double scale = expected.jump_at_fault.norm();
      ASSERT_GT(scale, 1.0);
      const std::string where = c.q + " joint " + std::to_string(c.joint) + " " + strategy;
      EXPECT_LT((o.summary.jump_at_fault - v(expected.jump_at_fault)).norm(), 0.02 * scale)
          << where << ": simulated " << text(o.summary.jump_at_fault) << " static " << text(v(expected.jump_at_fault));
      EXPECT_LT((o.summary.final_jump - v(expected.final_jump)).norm(), 0.02 * scale)
          << where << ": simulated " << text(o.summary.final_jump) << " static " << text(v(expected.final_jump));
      EXPECT_TRUE(std::isfinite(o.summary.settling_time)) << where;
    }
  }
}

TEST(Simulation, CaseTwoJointThreeSettlesOnlyWithTheTieTolerance) {
  REQUIRE_MUJOCO();
  // The near-tie above, with the exact lexicographic optimum (tie_tolerance 0): its target
  // flips between the ends of the tie as the wrist moves, and the force does not settle.
  Scenario s = scenario_of(puma_force("[25, 60, 10, 0, 0, 0]", settling_section(3, "optimal")));
  const ftforce::Result expected = static_result(s);
  const double scale = expected.jump_at_fault.norm();
  const sim::Outcome tied = sim::simulate(s);
  EXPECT_LT((tied.summary.final_jump - v(expected.final_jump)).norm(), 0.02 * scale);
  s.options.tie_tolerance = 0.0;
  const sim::Outcome exact = sim::simulate(s);
  EXPECT_GT((exact.summary.final_jump - v(expected.final_jump)).norm(), 0.1 * scale)
      << text(exact.summary.final_jump) << " vs " << text(v(expected.final_jump));
  // Issue 27 row 8: docs/simulation.md states the example file's numbers beside the test's.
  // simulate_case2.yaml (fault at 0.5 s, time constant 0.1 s, 2 s) with joint 3 under optimal:
  // it settles, ending within 1e-3 N of the static answer; without the tolerance over 10 N away.
  Scenario example = ftforce::load_scenario_file(std::string(FTFORCE_SOURCE_DIR) + "/examples/scenarios/simulate_case2.yaml");
  example.simulation->fault.joints = ftforce::FaultSet{2};
  example.simulation->strategy = ftforce::Strategy::Optimal;
  const ftforce::Result example_expected = static_result(example);
  const sim::Outcome example_tied = sim::simulate(example);
  EXPECT_LT((example_tied.summary.final_jump - v(example_expected.final_jump)).norm(), 1e-3);
  EXPECT_TRUE(std::isfinite(example_tied.summary.settling_time));
  example.options.tie_tolerance = 0.0;
  const sim::Outcome example_exact = sim::simulate(example);
  EXPECT_GT((example_exact.summary.final_jump - v(example_expected.final_jump)).norm(), 10.0);
}
}  // namespace

namespace {

// Case II with one setting changed: the fault kind, gravity, the strategy.
std::string case_two(const std::string& kind, bool gravity, const std::string& strategy = "robot_first") {
  return puma_force("[25, 60, 10, 0, 0, 0]", std::string("  duration: 1.0\n  gravity: ") + (gravity ? "true" : "false") +
                                                 "\n  fault: {joints: [2], at: 0.3, kind: " + kind +
                                                 "}\n  strategy: " + strategy + "\n");
}

TEST(Simulation, TorqueLossUnderGravityJumpsByMinusPkTimesTauPlusG) {
  REQUIRE_MUJOCO();
  const Scenario s = scenario_of(case_two("torque_loss", true));
  ftforce::Solver solver(s.chain, s.task, s.options);
  ftforce::Result r;
  solver.solve(s.state, ftforce::FaultSet{1}, ftforce::Strategy::RobotFirst, r);
  // -P_k (tau_k + G_k), from the Solver's P and ftforce's G(q) here.
  const ftforce::JointVector g = ftforce::gravity_torque(s.chain, s.state.q);
  const Eigen::VectorXd expected = -solver.task_pinv().col(1) * (solver.torque()[1] + g[1]);
  const sim::Outcome o = sim::simulate(s);
  EXPECT_LT((o.summary.jump_at_fault - expected).norm(), 0.02 * expected.norm())
      << text(o.summary.jump_at_fault) << " vs " << text(expected);
  EXPECT_LT((o.summary.static_jump_at_fault - expected).norm(), 1e-9 * expected.norm());
  // The weight share matters here: the paper's dF0 is 3x larger.
  EXPECT_GT((v(r.jump_at_fault) - expected).norm(), 0.5 * expected.norm());
  // The controller compensates G_k + tau_k: the end is its prediction.
  EXPECT_LT((o.summary.final_jump - o.summary.predicted_final_jump).norm(), 0.02 * expected.norm());
}

TEST(Simulation, WithoutGravityTorqueLossIsThePapersModel) {
  REQUIRE_MUJOCO();
  const Scenario s = scenario_of(case_two("torque_loss", false, "human_first"));
  const ftforce::Result r = static_result(s);
  const sim::Outcome o = sim::simulate(s);
  const double scale = r.jump_at_fault.norm();
  EXPECT_LT((o.summary.jump_at_fault - v(r.jump_at_fault)).norm(), 0.02 * scale);
  EXPECT_LT((o.summary.final_jump - v(r.final_jump)).norm(), 0.02 * scale);
}

TEST(Simulation, ABrakeTakesPartOfTheJump) {
  REQUIRE_MUJOCO();
  const Scenario s = scenario_of(case_two("brake", false));
  const ftforce::Result r = static_result(s);
  const sim::Outcome o = sim::simulate(s);
  const double jump = o.summary.jump_at_fault.norm();
  EXPECT_GT(jump, 0.0);
  EXPECT_LT(jump, r.jump_at_fault.norm());
  // Measured on this model with the default brake (1e6 N m/rad) and hold (1e8 N/m), in series:
  // 92 % of dF0, along dF0 (25 % with round two's brake and hold, about 1.5e7 N m/rad and
  // 4e7 N/m in SI). A stiffer brake takes more of the lost torque.
  EXPECT_NEAR(jump / r.jump_at_fault.norm(), 0.921, 0.02);
  EXPECT_GT(o.summary.jump_at_fault.normalized().dot(v(r.jump_at_fault).normalized()), 0.999);
  EXPECT_GT(o.summary.brake_peak, 1.0);
  Scenario stiff = scenario_of(case_two("brake", false) + "");
  stiff.simulation->fault.brake.stiffness = 1.0e8;
  const sim::Outcome o2 = sim::simulate(stiff);
  EXPECT_LT(o2.summary.jump_at_fault.norm(), jump);
}

TEST(Simulation, WeldAwayFromTheWristSingularityGivesTheWrenchAndDF0) {
  REQUIRE_MUJOCO();
  for (const std::string q5 : {"10", "-20"}) {
    const Scenario s = scenario_of(
        "robot: puma560\nangle_unit: deg\nq: [25, 60, 10, 0, " + q5 +
        ", 0]\ntask: {frame: tool, components: [fx, fy, fz, mx, my, mz], joints: [1, 2, 3, 4, 5, 6]}\n"
        "manipulator: {force: [45, 70, 5, 1, 2, 0.5]}\n"
        "human: {force: [5, 10, 5, 0, 0, 0], limit: [20, 20, 20, 5, 5, 5]}\nfaults: [[2]]\n"
        "simulation:\n  duration: 1.0\n  hold: {type: weld}\n  fault: {joints: [2], at: 0.3}\n");
    const ftforce::Result r = static_result(s);
    const sim::Outcome o = sim::simulate(s);
    Eigen::VectorXd before(6);
    before << 50, 80, 10, 1, 2, 0.5;
    EXPECT_LT((o.summary.force_before - before).norm(), 5e-3) << q5 << ": " << text(o.summary.force_before);
    const double scale = r.jump_at_fault.norm();
    EXPECT_LT((o.summary.jump_at_fault - v(r.jump_at_fault)).norm(), 0.02 * scale) << q5;
    EXPECT_LT((o.summary.final_jump - v(r.final_jump)).norm(), 0.02 * scale) << q5;
    // MuJoCo 2.2.2's own efc_force of the weld (anchored at the tool point, its rotation rows
    // scaled by torquescale t): the force rows are the hold's force on the arm (minus the
    // wrench on the hold), the rotation rows the hold's moment about the tool point times
    // -2 / t, along it (not about the world's origin, as an anchor at body2's origin gave).
    // ftforce reads the wrench from the generalized force instead (J^T w = -qfrc_hold),
    // which the commanded wrench above confirms.
    const Eigen::VectorXd& raw = o.summary.hold_efc_force;
    const Eigen::VectorXd& w = o.summary.hold_wrench_world;
    ASSERT_EQ(raw.size(), 6);
    EXPECT_LT((raw.head<3>() + w.head<3>()).norm(), 1e-6 * w.head<3>().norm()) << text(raw) << " " << text(w);
    const Eigen::Vector3d rot = raw.tail<3>(), moment = w.tail<3>();
    EXPECT_LT(rot.normalized().dot(-moment.normalized()), 1.0 + 1e-9);
    EXPECT_GT(rot.normalized().dot(-moment.normalized()), 1.0 - 1e-6) << text(raw) << " " << text(w);
  }
}

TEST(Simulation, AWeldAtTheCaseTwoWristSingularityDoesNotHoldTheForce) {
  REQUIRE_MUJOCO();
  // q5 = 0: joints 4 and 6 aligned; the joint torques no longer fix the weld's wrench. This
  // is why Case II uses the point hold.
  const Scenario s = scenario_of(
      "robot: puma560\nangle_unit: deg\nq: [25, 60, 10, 0, 0, 0]\n"
      "task: {frame: tool, components: [fx, fy, fz], joints: [1, 2, 3]}\n"
      "manipulator: {force: [45, 70, 5]}\nhuman: {force: [5, 10, 5], limit: [20, 20, 20]}\nfaults: [[2]]\n"
      "simulation:\n  duration: 0.5\n  hold: {type: weld}\n  fault: {joints: [2], at: 0.4}\n");
  const sim::Outcome o = sim::simulate(s);
  EXPECT_GT((o.summary.force_before - Eigen::Vector3d(50, 80, 10)).norm(), 1.0) << text(o.summary.force_before);
}

TEST(Simulation, RedundantTasksSettleWithTheNullSpaceControllerAndTheirAgreementIsPinned) {
  REQUIRE_MUJOCO();
  // Measured with the default null-space gains (500 N m/rad, 20 N m s/rad). A torque-free
  // joint of a redundant task forces J_k^T F = 0, which the paper's least-squares dF0 does
  // not: the jump differs from dF0 by these ratios, and the compensation computed from the
  // paper's model leaves most of it (docs/simulation.md).
  struct Redundant {
    std::string yaml;
    double jump_ratio;   // |simulated jump| / |dF0|
    double final_ratio;  // |simulated final jump| / |dF0|
  };
  const std::vector<Redundant> cases = {
      {"robot: planar3\nangle_unit: deg\nq: [25, 90, 80]\ntask: {frame: tool, components: [fx, fy, fz]}\n"
       "manipulator: {force: [45, 70, 0]}\nhuman: {force: [5, 10, 0], limit: {min: [-20, -20, 0], max: [20, 20, 0]}}\n"
       "faults: [[2]]\ngravity: false\nsimulation:\n  duration: 1.5\n  gravity: false\n  fault: {joints: [2], at: 0.5}\n",
       1.322, 1.317},
      {"robot: panda\nangle_unit: deg\nq: [0, -30, 0, -120, 0, 90, 45]\ntask: {frame: tool, components: [fx, fy, fz]}\n"
       "manipulator: {force: [10, 20, 30]}\nhuman: {force: [5, 5, 5], limit: [30, 30, 30]}\nfaults: [[4]]\n"
       "simulation:\n  duration: 1.5\n  fault: {joints: [4], at: 0.5}\n",
       1.097, 1.205},
  };
  for (const Redundant& c : cases) {
    const Scenario s = scenario_of(c.yaml);
    const ftforce::Result r = static_result(s);
    const sim::Outcome o = sim::simulate(s);
    EXPECT_TRUE(o.summary.redundant);
    EXPECT_TRUE(o.summary.null_space);
    ASSERT_TRUE(std::isfinite(o.summary.settling_time));
    EXPECT_LT(o.summary.settling_time, 0.5);
    const double scale = r.jump_at_fault.norm();
    EXPECT_NEAR(o.summary.jump_at_fault.norm() / scale, c.jump_ratio, 0.03) << s.chain.name();
    EXPECT_NEAR(o.summary.final_jump.norm() / scale, c.final_ratio, 0.03) << s.chain.name();
  }
}

TEST(Simulation, AWallHoldsAPushAndJumpsByDF0) {
  REQUIRE_MUJOCO();
  // The tool pushes down on a table (normal +z, friction 1); the jump's tangential part stays
  // inside the friction cone. MuJoCo's soft friction lets the contact creep a little: the
  // end is 2.9 % of |dF0| from the strategy's (measured), pinned below 5 %.
  const Scenario s = scenario_of(
      "robot: puma560\nangle_unit: deg\nq: [25, 60, 10, 0, 10, 0]\n"
      "task: {frame: base, components: [fx, fy, fz], joints: [1, 2, 3]}\n"
      "manipulator: {force: [0, 0, -60]}\nhuman: {force: [0, 0, -10], limit: [20, 20, 20]}\nfaults: [[2]]\n"
      "simulation:\n  duration: 1.0\n  hold: {type: wall, normal: [0, 0, 1], friction: 1.0}\n"
      "  fault: {joints: [2], at: 0.5}\n");
  const ftforce::Result r = static_result(s);
  const sim::Outcome o = sim::simulate(s);
  EXPECT_LT((o.summary.force_before - Eigen::Vector3d(0, 0, -70)).norm(), 1e-2) << text(o.summary.force_before);
  const double scale = r.jump_at_fault.norm();
  EXPECT_LT((o.summary.jump_at_fault - v(r.jump_at_fault)).norm(), 0.02 * scale);
  EXPECT_LT((o.summary.final_jump - v(r.final_jump)).norm(), 0.05 * scale);
}

TEST(Simulation, TheControllerRateHoldsTheSolversAnswerBetweenItsSteps) {
  REQUIRE_MUJOCO();
  // Without gravity the healthy joints' torque is tau + U: it changes only when the Solver
  // runs. At 250 Hz on a 1 ms step it is constant over blocks of 4 steps from the detection
  // on, and still settles at the strategy's final jump; at the default it moves every step.
  Scenario s = scenario_of(case_two("task_torque_loss", false));
  s.simulation->controller.gravity_compensation = false;
  s.simulation->controller.ramp = 0.0;  // a ramp would change the torque every step
  const ftforce::Result expected = static_result(s);
  const auto changes = [](const sim::Outcome& o, std::size_t from) {
    std::vector<std::size_t> at;
    for (std::size_t i = from + 1; i < o.samples.size(); ++i) {
      if (o.samples[i].torque[0] != o.samples[i - 1].torque[0]) at.push_back(i);
    }
    return at;
  };
  const sim::Outcome every = sim::simulate(s);
  s.simulation->controller.rate = 250.0;
  const sim::Outcome slow = sim::simulate(s);
  const auto detect = static_cast<std::size_t>(std::llround((s.simulation->fault.at + s.simulation->detection_delay) / s.simulation->timestep));
  const std::vector<std::size_t> fast_changes = changes(every, detect + 1);
  const std::vector<std::size_t> slow_changes = changes(slow, detect);
  ASSERT_GT(slow_changes.size(), 10u);
  for (const std::size_t i : slow_changes) EXPECT_EQ((i - detect) % 4, 0u) << i;
  EXPECT_GT(fast_changes.size(), 2 * slow_changes.size());
  const double scale = expected.jump_at_fault.norm();
  EXPECT_LT((slow.summary.final_jump - v(expected.final_jump)).norm(), 0.02 * scale);
  EXPECT_LT((slow.summary.final_jump - every.summary.final_jump).norm(), 0.02 * scale);
}

TEST(Simulation, IsDeterministic) {
  REQUIRE_MUJOCO();
  const Scenario s = scenario_of(case_two("brake", true, "optimal"));
  EXPECT_EQ(sim::to_csv(sim::simulate(s)), sim::to_csv(sim::simulate(s)));
}

TEST(Simulation, MujocoWritesNoLogFileAndErrorsAreExceptions) {
  REQUIRE_MUJOCO();
  namespace fs = std::filesystem;
  const fs::path dir = ftforce::test::scratch_dir("simulation_log");
  const fs::path previous = fs::current_path();
  fs::current_path(dir);
  // An unstable model (a hold far too stiff for a 10 ms step) makes MuJoCo warn (bad QACC)
  // and the run end with a SimulationError naming the instability.
  Scenario s = scenario_of(case_two("torque_loss", true));
  s.simulation->timestep = 0.01;
  s.simulation->hold.stiffness = 1e30;
  std::string message;
  try {
    const sim::Outcome o = sim::simulate(s);
    for (const std::string& w : o.warnings) message += w;
  } catch (const sim::SimulationError& e) {
    message = e.what();
  }
  fs::current_path(previous);
  EXPECT_TRUE(fs::is_empty(dir)) << "MuJoCo wrote into the working folder";
  fs::remove_all(dir);
  EXPECT_FALSE(message.empty());
  EXPECT_EQ(message.find('\n'), std::string::npos);
}

// ---- the scenario's section ----------------------------------------------------------------

TEST(SimulationScenario, EveryBadKeyOrValueIsOneLineNamingIt) {
  const std::string base = puma_force("[25, 60, 10, 0, 0, 0]", "");
  struct Bad {
    std::string section;
    std::string fragment;
  };
  const std::vector<Bad> bad = {
      {"  fault: {joints: [2]}\n  durration: 1\n", "simulation.durration: unknown key"},
      {"  duration: -1\n  fault: {joints: [2], at: 0}\n", "simulation.duration: must be > 0 s"},
      {"  timestep: 0\n  fault: {joints: [2]}\n", "simulation.timestep: must be > 0 s"},
      {"  timestep: 0.1\n  fault: {joints: [2]}\n", "simulation.timestep: must be <= 0.01 s"},
      {"  gravity: maybe\n  fault: {joints: [2]}\n", "simulation.gravity: expected true or false"},
      {"  hold: {type: glue}\n  fault: {joints: [2]}\n", "simulation.hold.type: unknown hold type 'glue'"},
      {"  hold: {type: point, stiffness: 0}\n  fault: {joints: [2]}\n", "simulation.hold.stiffness: must be > 0"},
      {"  hold: {type: wall}\n  fault: {joints: [2]}\n", "simulation.hold.normal: missing required key"},
      {"  hold: {type: point, normal: [0, 0, 1]}\n  fault: {joints: [2]}\n", "only a wall hold has a normal"},
      {"  duration: 1\n", "simulation.fault: missing required key"},
      {"  fault: {joints: [5]}\n", "simulation.fault.joints[0]: joint 5 does not produce the task force"},
      {"  fault: {joints: [2, 2]}\n", "joint 2 is named twice"},
      {"  fault: {joints: []}\n", "simulation.fault.joints: the list is empty"},
      {"  fault: {joints: [1, 2, 3]}\n", "every task joint fails"},
      {"  fault: {joints: [2], kind: snap}\n", "simulation.fault.kind: unknown fault kind 'snap'"},
      {"  fault: {joints: [2], at: 3}\n", "simulation.fault.at: the fault at 3 s must come before the end"},
      {"  fault: {joints: [2], at: 0}\n", "simulation.fault.at: must be > 0 s"},
      {"  fault: {joints: [2], brake: {stiffness: 1}}\n", "only kind: brake has a brake"},
      {"  fault: {joints: [2]}\n  detection_delay: -0.1\n", "simulation.detection_delay: must be >= 0 s"},
      {"  fault: {joints: [2]}\n  strategy: robot\n", "simulation.strategy: unknown strategy 'robot'"},
      {"  fault: {joints: [2]}\n  human: {reaction: 0.2}\n", "simulation.human.reaction: unknown key"},
      {"  fault: {joints: [2]}\n  human: {time_constant: -1}\n", "simulation.human.time_constant: must be >= 0 s"},
      {"  fault: {joints: [2]}\n  controller: {ramp: fast}\n", "simulation.controller.ramp: expected a number"},
      {"  fault: {joints: [2]}\n  controller: {rate: 0}\n", "simulation.controller.rate: must be > 0 Hz"},
      {"  fault: {joints: [2]}\n  controller: {rate: 2000}\n", "simulation.controller.rate: 2000 Hz is faster than the physics"},
      {"  fault: {joints: [2]}\n  controller: {rate: 300}\n", "is not a whole number of timesteps (0.001 s)"},
      {"  fault: {joints: [2]}\n  controller: {gravity_compensation: 1.5}\n", "expected true or false"},
  };
  for (const Bad& b : bad) {
    try {
      (void)scenario_of(base + b.section);
      ADD_FAILURE() << "accepted: " << b.section;
    } catch (const ftforce::ScenarioError& e) {
      const std::string what = e.what();
      EXPECT_NE(what.find(b.fragment), std::string::npos) << what;
      EXPECT_EQ(what.find('\n'), std::string::npos) << what;
      EXPECT_GT(e.line(), 0) << what;
    }
  }
  // A moment task needs a weld.
  try {
    (void)scenario_of(
        "robot: puma560\nangle_unit: rad\nq: [0, 1, 0, 0, 0.5, 0]\ntask: {components: [fx, mz]}\nmanipulator: {force: [1, 1]}\n"
        "human: {force: [0, 0], limit: [1, 1]}\nfaults: [[2]]\nsimulation:\n  hold: {type: point}\n  fault: {joints: [2]}\n");
    ADD_FAILURE() << "a point hold for a moment task was accepted";
  } catch (const ftforce::ScenarioError& e) {
    EXPECT_NE(std::string(e.what()).find("transmits no moment"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("simulation.hold"), std::string::npos) << e.what();
  }
}

TEST(SimulationScenario, SolveIgnoresTheSection) {
  const std::string plain = puma_force("[25, 60, 10, 0, 0, 0]", "");
  const Scenario with = scenario_of(plain + "  fault: {joints: [2], kind: brake}\n  strategy: optimal\n");
  const Scenario without = scenario_of(plain.substr(0, plain.size() - std::string("simulation:\n").size()));
  ASSERT_TRUE(with.simulation.has_value());
  EXPECT_FALSE(without.simulation.has_value());
  EXPECT_EQ(ftforce::report::to_json(ftforce::analysis::run(with)).size(),
            ftforce::report::to_json(ftforce::analysis::run(without)).size());
}

TEST(SimulationCli, SummaryJsonHasTheIssuesKeysAndMatchesTheLibrary) {
  REQUIRE_MUJOCO();
  const std::string example = std::string(FTFORCE_SOURCE_DIR) + "/examples/scenarios/simulate_case2.yaml";
  const ftforce::test::CliRun run = ftforce::test::run_cli({"simulate", example, "--summary", "--format", "json"});
  ASSERT_EQ(run.status, 0) << run.err;
  const nlohmann::json j = nlohmann::json::parse(run.out);
  for (const char* key : {"jump_at_fault", "static_jump_at_fault", "paper_jump_at_fault", "final_jump",
                          "static_final_jump", "peak_force_jump", "final_force_jump_norm", "settling_time",
                          "human_peak", "events"}) {
    EXPECT_TRUE(j.contains(key)) << key;
  }
  const sim::Outcome o = sim::simulate(ftforce::load_scenario_file(example));
  for (int i = 0; i < 3; ++i) EXPECT_DOUBLE_EQ(j["jump_at_fault"][static_cast<std::size_t>(i)].get<double>(), o.summary.jump_at_fault[i]);
  const ftforce::test::CliRun csv = ftforce::test::run_cli({"simulate", example});
  ASSERT_EQ(csv.status, 0) << csv.err;
  EXPECT_EQ(ftforce::test::count_lines(csv.out), 1 + static_cast<int>(o.samples.size()));
  EXPECT_EQ(csv.out.substr(0, csv.out.find('\n')),
            "t,f_fx,f_fy,f_fz,h_fx,h_fy,h_fz,tau_1,tau_2,tau_3,tau_4,tau_5,tau_6,q_1,q_2,q_3,q_4,q_5,q_6,lock_1,lock_2,"
            "lock_3,lock_4,lock_5,lock_6");
}

TEST(SimulationCli, AScenarioWithoutTheSectionIsAUsageError) {
  const std::string example = std::string(FTFORCE_SOURCE_DIR) + "/examples/scenarios/paper_case2.yaml";
  ftforce::test::expect_cli_error({"simulate", example}, {"simulation: missing section"});
}

}  // namespace
