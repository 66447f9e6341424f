// tests/test_strategies.cpp — the paper's two strategies (robot_first, human_first):
// identities that must hold for any robot, pose, task and fault, agreement with the plain
// reference in support/cooperation.hpp, and the extreme but valid cases.
#include "support/cooperation.hpp"

#include "ftforce/paper.hpp"
#include "ftforce/robots.hpp"
#include "ftforce/solver.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <numbers>

namespace ftforce {
namespace {

using test::CooperationCase;

// The size of the forces in a case: every force compared is bounded by it, so rounding
// errors are a small multiple of eps times it (times the conditioning, which the random
// chains sometimes make large: near-singular poses are part of the test).
double scale_of(const Solver& solver, const Result& r) {
  return 1.0 + solver.torque().norm() * Eigen::MatrixXd(solver.task_pinv()).norm() + solver.task_force().norm() +
         r.jump_at_fault.norm() + solver.human_force().norm() + r.human_force.norm();
}

// Checks every property of one strategy on one case; returns false when the case was too
// ill-conditioned to compare (rank decisions within rounding of the tolerance).
void check_case(const CooperationCase& c, Strategy strategy, int& compared) {
  Solver solver(c.chain, c.task);
  ASSERT_EQ(solver.set_state(c.state), Status::Ok);
  Result r;
  const Status status = solver.solve(c.faults, strategy, r);
  ASSERT_GE(static_cast<int>(status), 0) << to_string(status);
  const int m = solver.task_size();
  const int nt = solver.task_joint_count();
  const double scale = scale_of(solver, r);
  const double tol = 1e-9 * scale;
  const double torque_tol = 1e-9 * (1.0 + solver.torque().norm() + r.torque_change.norm());
  const TaskMatrix& p = solver.task_pinv();

  // Pk from P, written out here: P with the locked columns zeroed.
  Eigen::MatrixXd pk = p;
  for (int k = 0; k < nt; ++k) {
    if ((r.locked >> k) & 1u) pk.col(k).setZero();
  }
  // Locked joints' torques are untouched, exactly.
  for (int k = 0; k < nt; ++k) {
    if ((r.locked >> k) & 1u) {
      EXPECT_EQ(r.torque[k], solver.torque()[k]);
      EXPECT_EQ(r.torque_change[k], 0.0);
    }
  }
  EXPECT_EQ(__builtin_popcount(r.locked), c.faults.size());
  // Manipulator force after compensation is Pk (tau + U).
  const Eigen::VectorXd tau_after = solver.torque() + r.torque_change;
  EXPECT_LE((pk * tau_after - Eigen::VectorXd(r.manipulator_force)).norm(), tol);
  // Conservation: mF~ + hF~ - dF = F.
  EXPECT_LE((r.manipulator_force + r.human_force - r.final_jump - solver.task_force()).norm(), tol);
  // The human stays within the limit.
  for (int i = 0; i < m; ++i) {
    EXPECT_GE(r.human_force[i], c.state.human_min[i] - tol);
    EXPECT_LE(r.human_force[i], c.state.human_max[i] + tol);
  }
  // Jump at fault is -P_k tau_k.
  EXPECT_LE((Eigen::VectorXd(r.jump_at_fault) - (pk - Eigen::MatrixXd(p)) * solver.torque()).norm(), tol);

  if (strategy == Strategy::RobotFirst) {
    // The robot's residual r = dF - dh is orthogonal to the range of Pk.
    const Eigen::VectorXd residual = r.final_jump - r.human_change;
    EXPECT_LE((pk.transpose() * residual).norm(), tol * std::max(pk.norm(), Eigen::MatrixXd(p).norm()));
    // Pk keeps the task's rank: the robot alone recovers, the human does nothing.
    if (r.rank_after == solver.rank()) {
      EXPECT_LE(r.final_jump_norm, tol);
      EXPECT_LE(r.human_change.norm(), tol);
    }
  } else {
    // The human alone can cancel the jump: the healthy torques do not change.
    const Eigen::VectorXd wanted = solver.human_force() - r.jump_at_fault;
    bool human_can = true;
    for (int i = 0; i < m; ++i) human_can = human_can && wanted[i] >= c.state.human_min[i] && wanted[i] <= c.state.human_max[i];
    if (human_can) {
      EXPECT_LE(r.torque_change.norm(), torque_tol);
      EXPECT_LE(r.final_jump_norm, tol);
    }
  }
  EXPECT_EQ(r.status, r.final_jump_norm <= 1e-9 * (1.0 + solver.task_force().norm() + r.jump_at_fault.norm())
                          ? Status::Ok
                          : Status::Degraded);

  // Agreement with the plain reference, where the rank decisions are unambiguous.
  const test::PlainResult plain = test::plain_strategy(c, strategy);
  // Where a kept singular value is small, both sides lose accuracy as 1/ratio: compare only
  // the well-conditioned cases, relative to the size of what is compared.
  if (plain.smallest_kept_ratio < 1e-3) return;
  ++compared;
  const double reference_tol = 1e-9 * (scale + plain.torque.norm());  // forces and torques
  ASSERT_EQ(plain.rank, solver.rank());
  ASSERT_EQ(plain.rank_after, r.rank_after);
  EXPECT_LE((plain.jump_at_fault - Eigen::VectorXd(r.jump_at_fault)).norm(), reference_tol);
  EXPECT_LE((plain.torque - Eigen::VectorXd(r.torque)).norm(), reference_tol);
  EXPECT_LE((plain.manipulator_force - Eigen::VectorXd(r.manipulator_force)).norm(), reference_tol);
  EXPECT_LE((plain.human_force - Eigen::VectorXd(r.human_force)).norm(), reference_tol);
  EXPECT_LE((plain.final_jump - Eigen::VectorXd(r.final_jump)).norm(), reference_tol);
}

TEST(Strategies, PropertiesAndPlainReferenceOnRandomCases) {
  SCOPED_TRACE(test::describe_seed(100000));
  test::Rng rng = test::make_rng("Strategies.Properties");
  const int count = test::cases(100000);
  int compared = 0;
  for (int i = 0; i < count; ++i) {
    const CooperationCase c = test::random_cooperation(rng);
    for (Strategy s : {Strategy::RobotFirst, Strategy::HumanFirst}) {
      check_case(c, s, compared);
      if (::testing::Test::HasFailure()) {
        ADD_FAILURE() << "case " << i << " strategy " << to_string(s) << " robot dof " << c.chain.dof()
                      << " faults " << c.faults.to_string();
        return;
      }
    }
  }
  // Nearly all cases are well conditioned enough to compare with the reference.
  EXPECT_GE(compared, count);  // two strategies per case: at least half of all checks
}

// --- Extreme but valid cases -------------------------------------------------------------

// The paper's Case II (PUMA 560, arm joints 1-3, tool frame), from the library's own table.
Cooperation paper_two_state() { return paper::case_two().state; }

ForceTask arm_task() { return paper::case_two().task; }

TEST(Strategies, EveryForceJointLockedLeavesItToTheHuman) {
  Solver solver(robots::puma560(), arm_task());
  ASSERT_EQ(solver.set_state(paper_two_state()), Status::Ok);
  for (Strategy s : {Strategy::RobotFirst, Strategy::HumanFirst}) {
    Result r;
    ASSERT_GE(static_cast<int>(solver.solve(FaultSet{0, 1, 2}, s, r)), 0);
    EXPECT_EQ(r.rank_after, 0);
    // Nothing left of the manipulator's force; the human gives what the limit allows.
    EXPECT_LE(r.manipulator_force.norm(), 1e-12);
    EXPECT_LE((Eigen::VectorXd(r.jump_at_fault) + Eigen::Vector3d(45, 70, 5)).norm(), 1e-9);
    const Eigen::Vector3d expected_human(20, 20, 10);  // 5 + 45 and 10 + 70 clipped at 20; 5 + 5
    EXPECT_LE((Eigen::VectorXd(r.human_force) - expected_human).norm(), 1e-9) << to_string(s);
    EXPECT_LE((Eigen::VectorXd(r.final_jump) - Eigen::Vector3d(-30, -60, 0)).norm(), 1e-9);
    EXPECT_EQ(r.status, Status::Degraded);
    EXPECT_EQ(r.human_saturated, 0b011u);
  }
}

TEST(Strategies, ZeroHumanLimitMeansTheHumanCannotHelp) {
  Solver solver(robots::puma560(), arm_task());
  Cooperation state = paper_two_state();
  state.human_force.setZero();
  state.human_min.setZero();
  state.human_max.setZero();
  ASSERT_EQ(solver.set_state(state), Status::Ok);
  Result robot, human;
  solver.solve(FaultSet{1}, Strategy::RobotFirst, robot);
  solver.solve(FaultSet{1}, Strategy::HumanFirst, human);
  for (const Result* r : {&robot, &human}) {
    EXPECT_LE(r->human_force.norm(), 1e-15);
    EXPECT_EQ(r->status, Status::Degraded);
  }
  // With the human out, both strategies reduce to the robot's least squares.
  EXPECT_LE((robot.final_jump - human.final_jump).norm(), 1e-9);
  EXPECT_LE((robot.torque - human.torque).norm(), 1e-9);
}

TEST(Strategies, ZeroTaskForceHasNoJump) {
  Solver solver(robots::puma560(), arm_task());
  Cooperation state = paper_two_state();
  state.manipulator_force.setZero();
  state.human_force.setZero();
  ASSERT_EQ(solver.set_state(state), Status::Ok);
  for (Strategy s : {Strategy::RobotFirst, Strategy::HumanFirst}) {
    Result r;
    EXPECT_EQ(solver.solve(FaultSet{1}, s, r), Status::Ok);
    EXPECT_EQ(r.final_jump_norm, 0.0);
    EXPECT_EQ(r.torque.norm(), 0.0);
  }
}

TEST(Strategies, InvalidInputsAreStatusesNotCrashes) {
  Solver solver(robots::puma560(), arm_task());
  Result r;
  EXPECT_EQ(solver.solve(FaultSet{1}, Strategy::RobotFirst, r), Status::NoState);
  Cooperation state = paper_two_state();
  state.q[2] = std::numeric_limits<double>::quiet_NaN();
  EXPECT_EQ(solver.set_state(state), Status::InvalidInput);
  state = paper_two_state();
  state.q.resize(5);
  EXPECT_EQ(solver.set_state(state), Status::InvalidInput);
  state = paper_two_state();
  state.human_min[0] = 30;  // min > max
  EXPECT_EQ(solver.set_state(state), Status::InvalidInput);
  state = paper_two_state();
  state.human_force[1] = 25;  // outside its own limit before the fault
  EXPECT_EQ(solver.set_state(state), Status::InfeasibleBeforeFault);
  ASSERT_EQ(solver.set_state(paper_two_state()), Status::Ok);
  EXPECT_EQ(solver.solve(FaultSet{4}, Strategy::RobotFirst, r), Status::InvalidInput);  // not a force joint
  EXPECT_EQ(solver.solve(FaultSet{9}, Strategy::RobotFirst, r), Status::InvalidInput);  // no such joint
  EXPECT_EQ(solver.solve(FaultSet{1}, static_cast<Strategy>(7), r), Status::InvalidInput);
  EXPECT_STREQ(to_string(Status::InfeasibleBeforeFault), "infeasible_before_fault");
}

// Fuzzing finding 4: finite inputs whose products overflow gave "ok" with an infinite jump.
// Such a state is refused; one a hundred orders of magnitude smaller still solves, finitely.
TEST(Strategies, FiniteInputsThatOverflowAreRefusedNotOk) {
  SolverOptions no_limits;  // the PUMA's motor limits would refuse forces of 1e100 N first
  no_limits.no_torque_limits = true;
  Solver solver(robots::puma560(), arm_task(), no_limits);
  Cooperation state = paper_two_state();
  state.manipulator_force *= 1e300;
  EXPECT_EQ(solver.set_state(state), Status::InvalidInput);
  Result r;
  EXPECT_EQ(solver.solve(FaultSet{1}, Strategy::RobotFirst, r), Status::NoState);

  state = paper_two_state();
  state.manipulator_force *= 1e100;
  state.human_force *= 1e100;
  state.human_min *= 1e100;
  state.human_max *= 1e100;
  ASSERT_EQ(solver.set_state(state), Status::Ok);
  for (const Strategy strategy : {Strategy::RobotFirst, Strategy::HumanFirst, Strategy::Optimal}) {
    const Status status = solver.solve(FaultSet{2}, strategy, r);
    EXPECT_GE(static_cast<int>(status), 0) << to_string(strategy) << ": " << to_string(status);
    EXPECT_TRUE(std::isfinite(r.final_jump_norm)) << to_string(strategy);
    EXPECT_TRUE(r.torque.allFinite() && r.human_force.allFinite()) << to_string(strategy);
    // The same problem scaled back must give the same jump, relative to the scale.
    Solver unit(robots::puma560(), arm_task(), no_limits);
    Result ru;
    ASSERT_EQ(unit.set_state(paper_two_state()), Status::Ok);
    ASSERT_GE(static_cast<int>(unit.solve(FaultSet{2}, strategy, ru)), 0);
    EXPECT_NEAR(r.final_jump_norm / 1e100, ru.final_jump_norm, 1e-9 * (1.0 + ru.final_jump_norm))
        << to_string(strategy);
  }

  // Links of 1e200 m with a 1e200 N force: J^T F overflows although every input is finite.
  DhRow link;
  link.a = 1e200;
  Solver giant(dh::standard("giant", {link, link}), []() {
    ForceTask t;
    t.joints = {0, 1};
    t.components = {Component::Fx, Component::Fy};
    return t;
  }());
  Cooperation g;
  g.q = JointVector::Constant(2, 0.3);
  g.manipulator_force = TaskVector::Constant(2, 1e200);
  g.human_force = TaskVector::Zero(2);
  g.human_min = TaskVector::Constant(2, -std::numeric_limits<double>::infinity());
  g.human_max = TaskVector::Constant(2, std::numeric_limits<double>::infinity());
  EXPECT_EQ(giant.set_state(g), Status::InvalidInput);
}

}  // namespace
}  // namespace ftforce
