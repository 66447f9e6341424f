// tests/test_optimal.cpp — Strategy::Optimal: never worse than the paper's strategies,
// KKT certificate of Eq. (32) under the human's and the motors' limits, bounds, and the
// lexicographic choice against brute-force enumeration of active sets on small problems.
#include "counting_heap.hpp"  // the counters only (the replacements live in test_bvls.cpp)
#include "support/brute_force.hpp"
#include "support/cooperation.hpp"

#include "ftforce/paper.hpp"
#include "ftforce/robots.hpp"
#include "ftforce/solver.hpp"

#include <gtest/gtest.h>

#include <Eigen/Dense>

#include <cmath>
#include <cstdio>
#include <limits>
#include <numbers>

namespace ftforce {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

// Random torque limits around the pre-fault torque: sometimes none, sometimes tight, sometimes
// an equal pair (the joint cannot change at all). Exact ties only (tie_tolerance 0): the
// certificates and the brute force below are of the exact lexicographic optimum; the default
// tolerance is compared with it in NeverWorseThanThePaperAndCertifiedOnRandomCases.
SolverOptions random_limits(test::Rng& rng, const Solver& probe, Prefer prefer) {
  SolverOptions o;
  o.prefer = prefer;
  o.tie_tolerance = 0.0;
  const int nt = probe.task_joint_count();
  o.torque_min.resize(nt);
  o.torque_max.resize(nt);
  for (int k = 0; k < nt; ++k) {
    const double tau = probe.torque()[k];
    const double u = test::detail::uniform(rng, 0.0, 1.0);
    if (u < 0.25) {
      o.torque_min[k] = -kInf;
      o.torque_max[k] = kInf;
    } else if (u < 0.35) {
      o.torque_min[k] = o.torque_max[k] = tau;
    } else {
      o.torque_min[k] = tau - test::detail::uniform(rng, 0.0, 15.0);
      o.torque_max[k] = tau + test::detail::uniform(rng, 0.0, 15.0);
    }
  }
  return o;
}

// The tie tolerance in force units, as the Solver applies it: tie_tolerance (1 + |F| + |dF0|).
double tie_of(const Solver& s, const Result& r) {
  return s.options().tie_tolerance * (1.0 + s.weighted_norm(s.task_force()) + r.jump_at_fault_norm);
}

struct Certificate {
  double stationarity = 0;    // |gradient| on free variables
  double sign = 0;            // wrong-sign gradient on variables at a bound
  double bounds = 0;          // bound violation
};

// KKT of min ||[Pk I] x + dF0||^2 over x = [U; dh]: gradient g = [Pk^T dF; dF] (dF the final
// jump), zero on free variables, >= 0 at a lower bound, <= 0 at an upper one.
Certificate certify(const Solver& s, const Result& r) {
  Certificate c;
  const int nt = s.task_joint_count();
  const int m = s.task_size();
  const Eigen::MatrixXd p = s.task_pinv();
  const Eigen::VectorXd jump = r.final_jump;
  auto check = [&](double value, double lo, double hi, double gradient) {
    const double tol_b = 1e-9 * (1.0 + std::abs(value));
    c.bounds = std::max({c.bounds, lo - value, value - hi});
    const bool at_lo = std::isfinite(lo) && value - lo <= tol_b;
    const bool at_hi = std::isfinite(hi) && hi - value <= tol_b;
    if (at_lo && at_hi) return;  // equal bounds: any sign
    if (at_lo) {
      c.sign = std::max(c.sign, -gradient);
    } else if (at_hi) {
      c.sign = std::max(c.sign, gradient);
    } else {
      c.stationarity = std::max(c.stationarity, std::abs(gradient));
    }
  };
  for (int k = 0; k < nt; ++k) {
    if ((r.locked >> k) & 1u) continue;
    const double motor = s.gravity_torque()[k] + r.torque[k];
    check(motor, s.torque_min()[k], s.torque_max()[k], p.col(k).dot(jump));
  }
  // Human bounds come from the state: recover them from a fresh read of the case.
  (void)m;
  return c;
}

TEST(Optimal, NeverWorseThanThePaperAndCertifiedOnRandomCases) {
  SCOPED_TRACE(test::describe_seed(100000));
  test::Rng rng = test::make_rng("Optimal.Random");
  const int count = test::cases(100000);
  int improved = 0;
  int near_ties = 0;
  int differ = 0;
  for (int i = 0; i < count; ++i) {
    const test::CooperationCase c = test::random_cooperation(rng);
    const Prefer prefer = test::detail::chance(rng, 0.5) ? Prefer::Robot : Prefer::Human;
    Solver probe(c.chain, c.task);
    ASSERT_EQ(probe.set_state(c.state), Status::Ok);
    const SolverOptions options = random_limits(rng, probe, prefer);
    Solver solver(c.chain, c.task, options);
    ASSERT_EQ(solver.set_state(c.state), Status::Ok);
    Result opt, robot, human;
    ASSERT_GE(static_cast<int>(solver.solve(c.faults, Strategy::Optimal, opt)), 0) << "case " << i;
    ASSERT_NE(opt.status, Status::IterationLimit) << "case " << i;
    solver.solve(c.faults, Strategy::RobotFirst, robot);
    solver.solve(c.faults, Strategy::HumanFirst, human);
    const double scale = 1.0 + solver.task_force().norm() + opt.jump_at_fault.norm() +
                         solver.torque().norm() * Eigen::MatrixXd(solver.task_pinv()).norm();
    const double tol = 1e-9 * scale;
    // Never worse than a paper strategy whose answer the motors can give.
    if (robot.torque_violation == 0) {
      EXPECT_LE(opt.final_jump_norm, robot.final_jump_norm + tol) << "case " << i;
    }
    if (human.torque_violation == 0) {
      EXPECT_LE(opt.final_jump_norm, human.final_jump_norm + tol) << "case " << i;
    }
    if (opt.final_jump_norm + 1e-6 < std::min(robot.final_jump_norm, human.final_jump_norm)) ++improved;
    // All bounds hold: the motors within theirs, the human within the limit.
    EXPECT_EQ(opt.torque_violation, 0u) << "case " << i;
    for (int k = 0; k < solver.task_size(); ++k) {
      EXPECT_GE(opt.human_force[k], c.state.human_min[k] - tol);
      EXPECT_LE(opt.human_force[k], c.state.human_max[k] + tol);
      // KKT on the human's variables: gradient dF_k.
      const double g = opt.final_jump[k];
      const double v = opt.human_force[k];
      const double lo = c.state.human_min[k], hi = c.state.human_max[k];
      const double tb = 1e-9 * (1.0 + std::abs(v));
      const bool at_lo = v - lo <= tb, at_hi = hi - v <= tb;
      if (at_lo && at_hi) continue;
      if (at_lo) {
        EXPECT_GE(g, -tol) << "case " << i;
      } else if (at_hi) {
        EXPECT_LE(g, tol) << "case " << i;
      } else {
        EXPECT_LE(std::abs(g), tol) << "case " << i;
      }
    }
    const Certificate cert = certify(solver, opt);
    EXPECT_LE(cert.stationarity, tol * (1.0 + Eigen::MatrixXd(solver.task_pinv()).norm())) << "case " << i;
    EXPECT_LE(cert.sign, tol * (1.0 + Eigen::MatrixXd(solver.task_pinv()).norm())) << "case " << i;
    EXPECT_LE(cert.bounds, 1e-9 * (1.0 + solver.torque().norm())) << "case " << i;
    // Locked joints stay locked, and the identities of the other strategies hold too.
    for (int k = 0; k < solver.task_joint_count(); ++k) {
      if ((opt.locked >> k) & 1u) {
        EXPECT_EQ(opt.torque_change[k], 0.0);
      }
    }
    EXPECT_LE((opt.manipulator_force + opt.human_force - opt.final_jump - solver.task_force()).norm(), tol);
    // The default tie tolerance against the exact optimum just certified: its jump at most
    // the tolerance larger (never smaller), its first objective (the human's change when the
    // robot gives way first, else the torques') never larger, every bound still held.
    SolverOptions tied_options = options;
    tied_options.tie_tolerance = SolverOptions{}.tie_tolerance;
    Solver tied_solver(c.chain, c.task, tied_options);
    Result tied;
    ASSERT_GE(static_cast<int>(tied_solver.solve(c.state, c.faults, Strategy::Optimal, tied)), 0) << "case " << i;
    const double tie = tie_of(tied_solver, tied);
    EXPECT_LE(tied.final_jump_norm, opt.final_jump_norm + tie + tol) << "case " << i;
    EXPECT_GE(tied.final_jump_norm, opt.final_jump_norm - tol) << "case " << i;
    const auto first_objective = [&](const Result& r) {
      return prefer == Prefer::Robot ? r.human_change.norm() : r.torque_change.norm();
    };
    EXPECT_LE(first_objective(tied), first_objective(opt) + tol) << "case " << i;
    EXPECT_EQ(tied.torque_violation, 0u) << "case " << i;
    for (int k = 0; k < solver.task_size(); ++k) {
      EXPECT_GE(tied.human_force[k], c.state.human_min[k] - tol);
      EXPECT_LE(tied.human_force[k], c.state.human_max[k] + tol);
    }
    if ((tied.human_force - opt.human_force).norm() > tol) ++near_ties;
    if ((tied.human_force - opt.human_force).norm() > 0 || (tied.torque - opt.torque).norm() > 0) ++differ;
    if (::testing::Test::HasFailure()) return;
  }
  // The optimum beats both sequential strategies in a good share of the cases.
  EXPECT_GT(improved, count / 100);
  // Near-ties are rare in random cases: the tolerance changes few answers.
  EXPECT_LT(near_ties, count / 100) << near_ties << " of " << count;
  std::printf("[          ] %d of %d random cases broke a near-tie differently (%d differ at all)\n", near_ties, count, differ);
}

// --- Brute force on small problems ------------------------------------------------------

// equality_ls and brute_force: tests/support/brute_force.hpp.

TEST(Optimal, LexicographicChoiceEqualsBruteForceOnSmallProblems) {
  using test::brute_force;
  SCOPED_TRACE(test::describe_seed(300));
  test::Rng rng = test::make_rng("Optimal.BruteForce");
  const int count = test::cases(300);
  test::CooperationOptions small;
  small.max_joints = 4;
  int checked = 0;
  for (int i = 0; i < count * 20 && checked < count; ++i) {
    const test::CooperationCase c = test::random_cooperation(rng, small);
    const int m = static_cast<int>(c.task.components.size());
    const int h = static_cast<int>(resolve_task(c.chain, c.task).joints.size()) - c.faults.size();
    if (h + m > 8) continue;
    const Prefer prefer = test::detail::chance(rng, 0.5) ? Prefer::Robot : Prefer::Human;
    Solver probe(c.chain, c.task);
    ASSERT_EQ(probe.set_state(c.state), Status::Ok);
    Solver solver(c.chain, c.task, random_limits(rng, probe, prefer));
    ASSERT_EQ(solver.set_state(c.state), Status::Ok);
    Result opt;
    ASSERT_GE(static_cast<int>(solver.solve(c.faults, Strategy::Optimal, opt)), 0);
    ++checked;
    // The problem written out: x = [U (healthy, task order); dh].
    const int nt = solver.task_joint_count();
    const Eigen::MatrixXd p = solver.task_pinv();
    std::vector<int> healthy;
    for (int k = 0; k < nt; ++k) {
      if (!((opt.locked >> k) & 1u)) healthy.push_back(k);
    }
    const int n = h + m;
    Eigen::MatrixXd a = Eigen::MatrixXd::Zero(m, n);
    Eigen::VectorXd lo(n), hi(n), x(n);
    for (int k = 0; k < h; ++k) {
      const int j = healthy[static_cast<std::size_t>(k)];
      a.col(k) = p.col(j);
      const double motor = solver.gravity_torque()[j] + solver.torque()[j];
      lo[k] = solver.torque_min()[j] - motor;
      hi[k] = solver.torque_max()[j] - motor;
      x[k] = opt.torque_change[j];
    }
    a.rightCols(m).setIdentity();
    // The solver's rule: a joint whose column of Pk is rounding noise of P (norm <= 1e-13
    // s_max(P)) keeps its torque. Without it, noise times a huge torque box is a "solution".
    const double noise = 1e-13 * Eigen::JacobiSVD<Eigen::MatrixXd>(p).singularValues()(0);
    for (int k = 0; k < h; ++k) {
      if (a.col(k).norm() <= noise) lo[k] = hi[k] = 0.0;
    }
    for (int i2 = 0; i2 < m; ++i2) {
      lo[h + i2] = c.state.human_min[i2] - c.state.human_force[i2];
      hi[h + i2] = c.state.human_max[i2] - c.state.human_force[i2];
      x[h + i2] = opt.human_change[i2];
    }
    const Eigen::VectorXd d = -Eigen::VectorXd(opt.jump_at_fault);
    const double scale = 1.0 + d.squaredNorm() + x.squaredNorm();
    // Stage 1: the minimum jump.
    const double best1 = brute_force(a, d, Eigen::MatrixXd(0, n), Eigen::VectorXd(0), lo, hi);
    EXPECT_NEAR(opt.final_jump.squaredNorm(), best1, 1e-9 * scale) << "case " << i;
    // Stage 2: among minimal jumps, the least human change (prefer robot) or torque change.
    const Eigen::VectorXd f = a * x;
    Eigen::MatrixXd select_human = Eigen::MatrixXd::Zero(m, n);
    select_human.rightCols(m).setIdentity();
    Eigen::MatrixXd select_robot = Eigen::MatrixXd::Zero(h, n);
    select_robot.leftCols(h).setIdentity();
    const Eigen::MatrixXd& first = prefer == Prefer::Robot ? select_human : select_robot;
    const Eigen::MatrixXd& second = prefer == Prefer::Robot ? select_robot : select_human;
    const double best2 = brute_force(first, Eigen::VectorXd::Zero(first.rows()), a, f, lo, hi);
    EXPECT_NEAR((first * x).squaredNorm(), best2, 1e-9 * scale) << "case " << i << " prefer " << to_string(prefer);
    // Stage 3: with the first block fixed, the least change of the other.
    Eigen::VectorXd lo3 = lo, hi3 = hi;
    for (int j = 0; j < n; ++j) {
      const bool in_first = prefer == Prefer::Robot ? j >= h : j < h;
      if (in_first) lo3[j] = hi3[j] = x[j];
    }
    const double best3 = brute_force(second, Eigen::VectorXd::Zero(second.rows()), a, f, lo3, hi3);
    EXPECT_NEAR((second * x).squaredNorm(), best3, 1e-9 * scale) << "case " << i;
    if (::testing::Test::HasFailure()) return;
  }
  EXPECT_EQ(checked, count);
}

// --- Degenerate cases ---------------------------------------------------------------------

// The paper's Case II (PUMA 560, arm joints 1-3, tool frame), from the library's own table.
Cooperation case_two_state() { return paper::case_two().state; }

ForceTask arm() { return paper::case_two().task; }

TEST(Optimal, EveryForceJointLockedIsTheClippedHuman) {
  Solver solver(robots::puma560(), arm());
  ASSERT_EQ(solver.set_state(case_two_state()), Status::Ok);
  Result r;
  ASSERT_EQ(solver.solve(FaultSet{0, 1, 2}, Strategy::Optimal, r), Status::Degraded);
  EXPECT_LE((Eigen::Vector3d(r.human_force) - Eigen::Vector3d(20, 20, 10)).norm(), 1e-9);
  EXPECT_EQ(r.human_active, 0b011u);
  EXPECT_EQ(r.human_saturated, 0b011u);
}

TEST(Optimal, ANearTieIsBrokenByTheHumansLeastChangeOnBothSidesOfIt) {
  // Case II with joint 3 locked: the least jump (28.558 N) is a segment along which the
  // human's fy and joint 1 trade off, exactly at the paper's pose. Rotating the tool by
  // 1e-10..1e-7 rad (q4) tilts it: the exact lexicographic optimum (tie_tolerance 0) jumps to
  // one end (fy = -20 or +20 N, depending on the side), the default keeps the human's
  // least change (fy = 10 N, no change) with a jump within its tolerance of the least.
  SolverOptions exact_options;
  exact_options.tie_tolerance = 0.0;
  Solver exact(robots::puma560(), arm(), exact_options);
  Solver tied(robots::puma560(), arm());
  Cooperation state = case_two_state();
  ASSERT_EQ(tied.set_state(state), Status::Ok);
  state.torque = tied.torque();  // the loop holds the torques, as a controller would
  state.manipulator_force.resize(0);
  const FaultSet joint3{2};
  for (const double q4 : {1e-12, -1e-12, 1e-10, -1e-10, 1e-8, -1e-8, 1e-7, -1e-7}) {
    Cooperation moved = state;
    moved.q[3] = q4;
    Result e, t;
    ASSERT_EQ(exact.solve(moved, joint3, Strategy::Optimal, e), Status::Degraded);
    ASSERT_EQ(tied.solve(moved, joint3, Strategy::Optimal, t), Status::Degraded);
    // (At 1e-12 rad the exact stages see an exact tie: below bvls's rank tolerance.)
    if (std::abs(q4) >= 1e-10) {
      EXPECT_NEAR(std::abs(e.human_force[1]), 20.0, 1e-6) << q4;
    }
    EXPECT_NEAR(t.human_force[1], 10.0, 1e-9) << q4;
    const double tie = tie_of(tied, t);
    EXPECT_GE(t.final_jump_norm, e.final_jump_norm - 1e-12) << q4;
    EXPECT_LE(t.final_jump_norm, e.final_jump_norm + tie) << q4;
    EXPECT_GT(t.final_jump_norm, 28.55) << q4;
  }
  // Every joint moved at random by about 2e-8 rad, the jitter of a held wrist in the
  // simulation: the same answer each time, never a larger human change than the exact one.
  // The tie's own work is on the real-time path: no heap call in the tied solves.
  test::Rng rng = test::make_rng("Optimal.NearTie");
  for (int i = 0; i < 500; ++i) {
    Cooperation moved = state;
    for (int j = 0; j < 6; ++j) moved.q[j] += test::detail::uniform(rng, -4e-8, 4e-8);
    Result e, t;
    exact.solve(moved, joint3, Strategy::Optimal, e);
    ftforce::heap::calls = 0;
    ftforce::heap::counting = true;
    tied.solve(moved, joint3, Strategy::Optimal, t);
    ftforce::heap::counting = false;
    EXPECT_EQ(ftforce::heap::calls.load(), 0) << i;
    const double tie = tie_of(tied, t);
    EXPECT_NEAR(t.human_force[1], 10.0, 1e-9) << i;
    EXPECT_LE(t.human_change.norm(), e.human_change.norm() + 1e-9) << i;
    EXPECT_LE(t.final_jump_norm, e.final_jump_norm + tie) << i;
    EXPECT_GE(t.final_jump_norm, e.final_jump_norm - 1e-12) << i;
  }
  // Beyond the tolerance the tilt is a real preference: at 1e-5 rad the end is 3e-4 N
  // better (> 1.6e-5 N), and both answer the exact optimum.
  Cooperation moved = state;
  moved.q[3] = 1e-5;
  Result e, t;
  exact.solve(moved, joint3, Strategy::Optimal, e);
  tied.solve(moved, joint3, Strategy::Optimal, t);
  EXPECT_NEAR(std::abs(e.human_force[1]), 20.0, 1e-6);
  EXPECT_LE((t.human_force - e.human_force).norm(), 1e-9);
  EXPECT_NEAR(t.final_jump_norm, e.final_jump_norm, 1e-12);
}

TEST(Optimal, ZeroHumanLimitIsTheRobotsLeastSquares) {
  Solver solver(robots::puma560(), arm());
  Cooperation state = case_two_state();
  state.human_force.setZero();
  state.human_min.setZero();
  state.human_max.setZero();
  ASSERT_EQ(solver.set_state(state), Status::Ok);
  Result opt, robot;
  solver.solve(FaultSet{1}, Strategy::Optimal, opt);
  solver.solve(FaultSet{1}, Strategy::RobotFirst, robot);
  EXPECT_LE((opt.final_jump - robot.final_jump).norm(), 1e-9);
  EXPECT_LE(opt.human_force.norm(), 1e-15);
}

TEST(Optimal, EqualTorqueBoundsFreezeAJoint) {
  SolverOptions options;
  options.torque_min.resize(3);
  options.torque_max.resize(3);
  Solver probe(robots::puma560(), arm());
  ASSERT_EQ(probe.set_state(case_two_state()), Status::Ok);
  options.gravity = false;  // bound tau + U itself, so tau is exactly at both bounds
  options.torque_min << -kInf, -kInf, probe.torque()[2];
  options.torque_max << kInf, kInf, probe.torque()[2];
  Solver solver(robots::puma560(), arm(), options);
  ASSERT_EQ(solver.set_state(case_two_state()), Status::Ok);
  EXPECT_FALSE(solver.motor_torque_bounded());
  Result r;
  ASSERT_GE(static_cast<int>(solver.solve(FaultSet{1}, Strategy::Optimal, r)), 0);
  EXPECT_EQ(r.torque_change[2], 0.0);
  EXPECT_EQ(r.torque_active & 0b100u, 0b100u);
}

TEST(Optimal, PreFaultTorqueOutsideItsLimitIsInfeasible) {
  SolverOptions options;
  options.torque_min = TaskJointVector::Constant(3, -15.0);
  options.torque_max = TaskJointVector::Constant(3, 15.0);  // joint 3 holds -19.33 N m
  Solver solver(robots::puma560().with_gravity(Eigen::Vector3d::Zero()), arm(), options);
  ASSERT_EQ(solver.set_state(case_two_state()), Status::Ok);
  Result r;
  EXPECT_EQ(solver.solve(FaultSet{1}, Strategy::Optimal, r), Status::InfeasibleBeforeFault);
  EXPECT_EQ(r.torque_violation, 0b100u);
  // The paper's strategies ignore limits and still answer; robot_first's torques
  // [-14.64, locked, -12.41] happen to fit within +-15 N m after compensation.
  EXPECT_EQ(solver.solve(FaultSet{1}, Strategy::RobotFirst, r), Status::Degraded);
  EXPECT_EQ(r.torque_violation, 0u);
  // Within +-14.5 N m joint 1's -14.64 N m does not: reported, not clipped.
  options.torque_min = TaskJointVector::Constant(3, -14.5);
  options.torque_max = TaskJointVector::Constant(3, 14.5);
  Solver tighter(robots::puma560().with_gravity(Eigen::Vector3d::Zero()), arm(), options);
  ASSERT_EQ(tighter.set_state(case_two_state()), Status::Ok);
  tighter.solve(FaultSet{1}, Strategy::RobotFirst, r);
  EXPECT_EQ(r.torque_violation, 0b001u);
  EXPECT_NEAR(r.torque[0], -14.64, 0.01);
}

TEST(Optimal, MinGreaterThanMaxIsRejectedAtConstruction) {
  SolverOptions options;
  options.torque_min = TaskJointVector::Constant(3, 5.0);
  options.torque_max = TaskJointVector::Constant(3, -5.0);
  EXPECT_THROW(Solver(robots::puma560(), arm(), options), std::invalid_argument);
  options.torque_min = TaskJointVector::Constant(2, -5.0);  // wrong size
  options.torque_max = TaskJointVector::Constant(2, 5.0);
  EXPECT_THROW(Solver(robots::puma560(), arm(), options), std::invalid_argument);
}

TEST(Optimal, RankDeficientPkStillReachesTheOptimum) {
  // Case I: planar arm, task fx fy fz, rank 2 of 3 before and after the fault.
  Solver solver(robots::planar3(), ForceTask{});
  Cooperation s;
  const double deg = std::numbers::pi / 180.0;
  s.q.resize(3);
  s.q << 25 * deg, 90 * deg, 80 * deg;
  s.manipulator_force = TaskVector::Constant(3, 0.0);
  s.manipulator_force << 45, 70, 0;
  s.human_force = TaskVector::Constant(3, 0.0);
  s.human_force << 5, 10, 0;
  s.human_min = TaskVector::Constant(3, -20);
  s.human_max = TaskVector::Constant(3, 20);
  s.human_min[2] = s.human_max[2] = 0.0;
  ASSERT_EQ(solver.set_state(s), Status::Ok);
  for (FaultSet f : {FaultSet{0}, FaultSet{1}, FaultSet{2}, FaultSet{0, 1}, FaultSet{1, 2}}) {
    Result r;
    ASSERT_GE(static_cast<int>(solver.solve(f, Strategy::Optimal, r)), 0);
    Result robot;
    solver.solve(f, Strategy::RobotFirst, robot);
    EXPECT_LE(r.final_jump_norm, robot.final_jump_norm + 1e-9) << f.to_string();
  }
}

TEST(Optimal, WarmStartGivesTheSameAnswer) {
  Solver warm(robots::puma560(), arm());
  Cooperation s = case_two_state();
  for (int i = 0; i < 200; ++i) {
    s.q[0] += 0.01;
    s.q[1] += 0.005;
    ASSERT_EQ(warm.set_state(s), Status::Ok);
    Solver cold(robots::puma560(), arm());
    ASSERT_EQ(cold.set_state(s), Status::Ok);
    Result a, b;
    warm.solve(FaultSet{1}, Strategy::Optimal, a);
    cold.solve(FaultSet{1}, Strategy::Optimal, b);
    EXPECT_LE((a.torque - b.torque).norm(), 1e-9);
    EXPECT_LE((a.human_force - b.human_force).norm(), 1e-9);
  }
}

}  // namespace
}  // namespace ftforce
