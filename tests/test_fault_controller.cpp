// test_fault_controller.cpp — ftforce::FaultController (ftforce/fault_controller.hpp), the
// control law `ftforce simulate` runs and a real loop could: its torques against the law
// recomputed here from an independent Solver and G(q) (before the detection, after it, the
// ramp, the failed joint, the joints outside the task), the null-space term adding no task
// force, its errors, and no heap call over 10^5 steps (counted by the replaced allocation
// functions of bench/counting_heap.hpp, defined in test_bvls.cpp). No MuJoCo needed.
#include "counting_heap.hpp"  // the counters only (the replacements live in test_bvls.cpp)

#include "ftforce/fault_controller.hpp"
#include "ftforce/kinematics.hpp"
#include "ftforce/scenario.hpp"

#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <memory>
#include <random>
#include <stdexcept>
#include <string>
#include <vector>

#if defined(__GLIBC__)
#include <malloc.h>
#endif

namespace ftforce {
namespace {

// A scenario's chain, task and state (the simulation section is not needed).
Scenario scenario_of(const std::string& yaml) { return load_scenario_string(yaml, "test.yaml", ""); }

const char* kCaseTwo =
    "robot: puma560\nangle_unit: deg\nq: [25, 60, 10, 0, 0, 0]\n"
    "task: {frame: tool, components: [fx, fy, fz], joints: [1, 2, 3]}\n"
    "manipulator: {force: [45, 70, 5]}\nhuman: {force: [5, 10, 5], limit: [20, 20, 20]}\nfaults: [[2]]\n";
const char* kPanda =
    "robot: panda\nangle_unit: deg\nq: [0, -30, 0, -120, 0, 90, 45]\ntask: {frame: tool, components: [fx, fy, fz]}\n"
    "manipulator: {force: [10, 20, 30]}\nhuman: {force: [5, 5, 5], limit: [30, 30, 30]}\nfaults: [[4]]\n";
const char* kUr5eWrench =
    "robot: ur5e\nangle_unit: deg\nq: [20, -110, 100, -80, -90, 10]\n"
    "task: {frame: base, components: [fx, fy, fz, mx, my, mz]}\n"
    "manipulator: {force: [5, -5, 30, 1, 0.5, 0]}\nhuman: {force: [2, 0, 10, 0, 0, 0], limit: [15, 15, 25, 2, 2, 2]}\n"
    "faults: [[3]]\n";

JointVector perturbed(const JointVector& q, std::mt19937_64& rng, double size) {
  std::normal_distribution<double> noise(0.0, size);
  JointVector out = q;
  for (Eigen::Index i = 0; i < out.size(); ++i) out[i] += noise(rng);
  return out;
}

TEST(FaultController, GivesGravityPlusTauBeforeAndTheSolversUAfterTheDetectionRampedIn) {
  const Scenario s = scenario_of(kCaseTwo);
  FaultControllerSettings settings;
  settings.ramp = 0.02;
  FaultController controller(s.chain, s.task, s.options, s.state, settings);
  ASSERT_FALSE(controller.redundant());
  ASSERT_FALSE(controller.null_space());

  // The law recomputed: tau from a Solver at the start, U from one at the measured pose.
  Solver reference(s.chain, s.task, s.options);
  ASSERT_GE(static_cast<int>(reference.set_state(s.state)), 0);
  const TaskJointVector tau = reference.torque();
  const FaultSet fault{1};
  std::mt19937_64 rng(7);
  ControlInput in;
  in.qd = JointVector::Zero(6);
  ControlOutput out;

  const auto expect_law = [&](double ramp, bool detected, const std::string& where) {
    const JointVector g = gravity_torque(s.chain, in.q);
    TaskJointVector u = TaskJointVector::Zero(3);
    TaskVector human = reference.human_force();
    if (detected) {
      Cooperation at = s.state;
      at.q = in.q;
      at.manipulator_force.resize(0);
      at.torque = tau;
      Result r;
      ASSERT_GE(static_cast<int>(reference.solve(at, fault, Strategy::RobotFirst, r)), 0);
      u = r.torque_change;
      human = r.human_force;
    }
    for (int j = 0; j < 3; ++j) {
      const double expected = g[j] + tau[j] + (detected && j != 1 ? ramp * u[j] : 0.0);
      EXPECT_NEAR(out.torque[j], expected, 1e-9 * (1.0 + std::abs(expected))) << where << " joint " << j + 1;
    }
    // The wrist is held at its start by the stiffness alone.
    for (int j = 3; j < 6; ++j) {
      const double expected = g[j] - settings.hold_stiffness * (in.q[j] - s.state.q[j]);
      EXPECT_NEAR(out.torque[j], expected, 1e-9 * (1.0 + std::abs(expected))) << where << " joint " << j + 1;
    }
    EXPECT_LT((out.gravity - g).norm(), 1e-12 * (1.0 + g.norm())) << where;
    EXPECT_LT((out.human_target - human).norm(), 1e-9) << where;
    EXPECT_NEAR(out.ramp, ramp, 1e-12) << where;
  };

  in.t = 0.1;
  in.q = perturbed(s.state.q, rng, 1e-3);
  ASSERT_EQ(controller.update(in, out), Status::Ok);
  EXPECT_FALSE(out.compensating);
  EXPECT_FALSE(out.solved);
  expect_law(0.0, false, "before the fault");

  ASSERT_EQ(controller.detect(fault, 0.5), Status::Ok);
  in.t = 0.49;  // detected for 0.5 s: not yet
  ASSERT_EQ(controller.update(in, out), Status::Ok);
  EXPECT_FALSE(out.compensating);
  expect_law(0.0, false, "before the detection time");

  for (const double t : {0.5, 0.51, 0.52, 0.6}) {
    in.t = t;
    in.q = perturbed(s.state.q, rng, 1e-3);
    const Status st = controller.update(in, out);
    EXPECT_GE(static_cast<int>(st), 0);
    EXPECT_TRUE(out.compensating);
    EXPECT_TRUE(out.solved);
    expect_law(std::min(1.0, (t - 0.5) / 0.02), true, "t = " + std::to_string(t));
  }
  EXPECT_EQ(controller.worst_status(), out.status);
}

TEST(FaultController, HoldsTheSolversAnswerBetweenItsCalls) {
  const Scenario s = scenario_of(kCaseTwo);
  FaultControllerSettings settings;
  settings.ramp = 0.0;
  settings.solve_every = 4;
  settings.gravity = false;
  FaultController controller(s.chain, s.task, s.options, s.state, settings);
  ASSERT_EQ(controller.detect(FaultSet{1}, 0.0), Status::Ok);
  ControlInput in;
  in.qd = JointVector::Zero(6);
  ControlOutput out;
  std::mt19937_64 rng(11);
  std::vector<double> torque;
  for (int k = 0; k < 12; ++k) {
    in.t = 0.001 * k;
    in.q = perturbed(s.state.q, rng, 1e-2);
    controller.update(in, out);
    EXPECT_EQ(out.solved, k % 4 == 0) << k;
    torque.push_back(out.torque[0]);
  }
  for (int k = 0; k < 12; ++k) {
    if (k % 4 != 0) {
      EXPECT_EQ(torque[static_cast<std::size_t>(k)], torque[static_cast<std::size_t>(k - 1)]) << k;
    }
  }
  EXPECT_NE(torque[4], torque[3]);
  EXPECT_NE(torque[8], torque[7]);
}

TEST(FaultController, TheNullSpaceTermAddsNoTaskForce) {
  // A redundant task (Panda, 7 joints, 3 components): the stabilisation's torques lie in the
  // null space of J_task, so P = pinv(J^T) maps them to no force, at any pose and velocity.
  const Scenario s = scenario_of(kPanda);
  FaultControllerSettings settings;
  settings.gravity = false;
  FaultController controller(s.chain, s.task, s.options, s.state, settings);
  ASSERT_TRUE(controller.redundant());
  ASSERT_TRUE(controller.null_space());
  Solver probe(s.chain, s.task, s.options);
  std::mt19937_64 rng(5);
  ControlInput in;
  ControlOutput out;
  for (int k = 0; k < 20; ++k) {
    in.t = 0.001 * k;
    in.q = perturbed(s.state.q, rng, 0.05);
    in.qd = perturbed(JointVector::Zero(7), rng, 0.5);
    ASSERT_EQ(controller.update(in, out), Status::Ok);
    const TaskJointVector stab = out.torque - controller.torque_before();
    ASSERT_GT(stab.norm(), 1.0) << "the term is not exercised";
    Cooperation at = s.state;
    at.q = in.q;
    ASSERT_GE(static_cast<int>(probe.set_state(at)), 0);
    EXPECT_LT((probe.task_pinv() * stab).norm(), 1e-9 * stab.norm()) << k;
  }
}

TEST(FaultController, RefusesWhatItCannotRun) {
  const Scenario s = scenario_of(kCaseTwo);
  FaultControllerSettings bad;
  bad.ramp = -1.0;
  EXPECT_THROW(FaultController(s.chain, s.task, s.options, s.state, bad), std::invalid_argument);
  bad = {};
  bad.solve_every = 0;
  EXPECT_THROW(FaultController(s.chain, s.task, s.options, s.state, bad), std::invalid_argument);
  bad = {};
  bad.null_damping = std::nan("");
  EXPECT_THROW(FaultController(s.chain, s.task, s.options, s.state, bad), std::invalid_argument);
  // planar3 has no inertials: G(q) cannot be computed.
  const Scenario planar = scenario_of(
      "robot: planar3\nangle_unit: deg\nq: [25, 90, 80]\ntask: {components: [fx, fy]}\nmanipulator: {force: [4, 7]}\n"
      "human: {force: [1, 1], limit: [20, 20]}\nfaults: [[2]]\ngravity: false\n");
  EXPECT_THROW(FaultController(planar.chain, planar.task, planar.options, planar.state, {}), std::invalid_argument);
  FaultControllerSettings weightless;
  weightless.gravity = false;
  FaultController ok(planar.chain, planar.task, planar.options, planar.state, weightless);

  FaultController controller(s.chain, s.task, s.options, s.state, {});
  EXPECT_EQ(controller.detect(FaultSet{4}, 0.1), Status::InvalidInput);  // joint 5 is not a task joint
  EXPECT_EQ(controller.detect(FaultSet{}, 0.1), Status::InvalidInput);
  EXPECT_EQ(controller.detect(FaultSet{1}, std::nan("")), Status::InvalidInput);
  EXPECT_FALSE(controller.detected());
  ControlInput in;
  ControlOutput out;
  in.q = s.state.q;
  in.qd = JointVector::Zero(5);  // wrong size
  EXPECT_EQ(controller.update(in, out), Status::InvalidInput);
  in.qd = JointVector::Zero(6);
  in.q[2] = std::nan("");
  EXPECT_EQ(controller.update(in, out), Status::InvalidInput);
}

TEST(FaultController, RunsTenToTheFiveStepsWithoutTheHeap) {
  // Four controllers (Case II with the weight share lost and optimal; the redundant Panda with
  // its null-space term; a UR5e wrench task solving every 4th step; Case II robot_first),
  // each detecting its fault early, then 25,000 steps each at poses and velocities that move,
  // with invalid inputs mixed in.
  struct Loop {
    Scenario scenario;
    FaultSet fault;
    FaultControllerSettings settings;
  };
  std::vector<Loop> loops;
  loops.push_back({scenario_of(kCaseTwo), FaultSet{1}, {}});
  loops.back().settings.strategy = Strategy::Optimal;
  loops.back().settings.weight_lost = true;
  loops.push_back({scenario_of(kPanda), FaultSet{3}, {}});
  loops.push_back({scenario_of(kUr5eWrench), FaultSet{2}, {}});
  loops.back().settings.solve_every = 4;
  loops.back().settings.strategy = Strategy::HumanFirst;
  loops.push_back({scenario_of(kCaseTwo), FaultSet{1}, {}});
  std::vector<std::unique_ptr<FaultController>> controllers;
  for (const Loop& l : loops) {
    controllers.push_back(std::make_unique<FaultController>(l.scenario.chain, l.scenario.task, l.scenario.options,
                                                            l.scenario.state, l.settings));
  }
  constexpr int kSteps = 25000;
  std::mt19937_64 rng(2024);
  std::vector<std::vector<ControlInput>> inputs(loops.size());
  for (std::size_t c = 0; c < loops.size(); ++c) {
    const JointVector& q0 = loops[c].scenario.state.q;
    for (int k = 0; k < 64; ++k) {
      ControlInput in;
      in.q = perturbed(q0, rng, 0.02);
      in.qd = perturbed(JointVector::Zero(q0.size()), rng, 0.2);
      if (k == 63) in.q[0] = std::nan("");  // one invalid step in 64
      inputs[c].push_back(in);
    }
  }
  ControlOutput out;
  std::array<long, 4> by_kind{};  // solved ok, solved > 0, not solved, invalid

  ftforce::heap::calls = 0;
  ftforce::heap::counting = true;
  {
    int* volatile p = new int(7);
    delete p;
  }
  ftforce::heap::counting = false;
  ASSERT_GE(ftforce::heap::calls.load(), 1) << "the counter does not see allocations";

#if defined(__GLIBC__)
  const struct mallinfo2 before = mallinfo2();
#endif
  ftforce::heap::calls = 0;
  ftforce::heap::counting = true;
  for (std::size_t c = 0; c < controllers.size(); ++c) {
    FaultController& controller = *controllers[c];
    (void)controller.detect(loops[c].fault, 0.01);
    for (int k = 0; k < kSteps; ++k) {
      ControlInput& in = inputs[c][static_cast<std::size_t>(k % 64)];
      in.t = 0.001 * k;
      const Status st = controller.update(in, out);
      if (st == Status::InvalidInput) {
        ++by_kind[3];
      } else if (!out.solved) {
        ++by_kind[2];
      } else {
        ++by_kind[st == Status::Ok ? 0 : 1];
      }
    }
    controller.reset();
  }
  ftforce::heap::counting = false;
  const long heap_calls = ftforce::heap::calls.load();
#if defined(__GLIBC__)
  const struct mallinfo2 after = mallinfo2();
  EXPECT_EQ(after.uordblks, before.uordblks);
  EXPECT_EQ(after.hblks, before.hblks);
#endif
  EXPECT_EQ(heap_calls, 0) << "heap calls in the control loop";
  EXPECT_EQ(by_kind[0] + by_kind[1] + by_kind[2] + by_kind[3], 4L * kSteps);
  // Real work: the Solver ran (answers ok and degraded), held steps, invalid inputs refused.
  EXPECT_GT(by_kind[0] + by_kind[1], 50000);
  EXPECT_GT(by_kind[2], 10000);
  EXPECT_GT(by_kind[3], 1000);
  EXPECT_TRUE(out.torque.allFinite());
}

}  // namespace
}  // namespace ftforce
