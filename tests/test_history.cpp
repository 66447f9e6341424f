// tests/test_history.cpp — the optimum does not depend on what the Solver solved before
// (issue 29 item 1): warm starts may speed a solve up, never change its answer. Each case
// solves one state with a fresh Solver and with a Solver that first solved a varied history
// (far poses, poses within 1e-8..1e-2 rad of the same one, near-singular poses, other fault
// sets, tight limits that hold bounds), on planar 3, PUMA 560, Panda and UR5e, and compares
// the answers and their optimality certificates. Room: core (solver, bvls).
#include "counting_heap.hpp"  // the counters only (the replacements live in test_bvls.cpp)
#include "support/random.hpp"

#include "ftforce/robots.hpp"
#include "ftforce/solver.hpp"

#include <gtest/gtest.h>

#include <Eigen/Dense>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <numbers>
#include <string>
#include <vector>

namespace ftforce {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

using test::detail::chance;
using test::detail::uniform;

// The Panda, every joint, the tool-frame wrench: issue 29's loop.
ForceTask panda_wrench(bool weighted) {
  ForceTask task;
  task.components = ForceTask::wrench();
  if (weighted) task.weights = {1, 1, 1, 10, 10, 10};
  return task;
}

Cooperation panda_state(const Eigen::VectorXd& q) {
  Cooperation s;
  s.q = q;
  s.manipulator_force.resize(6);
  s.manipulator_force << 20, -10, 30, 2, -1, 0.5;
  s.human_force.resize(6);
  s.human_force << 5, 5, -5, 0.5, -0.5, 0.2;
  s.human_min = TaskVector::Constant(6, -30.0);
  s.human_max = TaskVector::Constant(6, 30.0);
  for (int i = 3; i < 6; ++i) {
    s.human_min[i] = -3.0;
    s.human_max[i] = 3.0;
  }
  return s;
}

// Issue 29's case: joint 4 locked at q4 = -1e-6 (near the elbow singularity). A fresh Solver
// recovers the jump; on today's code the same Solver after one solve at another pose ended
// degraded, 6.6 N short (with the model's torque limits holding the wrist joints).
TEST(History, PandaNearTheElbowSingularityAfterAnotherPoseIsTheFreshAnswer) {
  Eigen::VectorXd near(7), other(7);
  near << 0, 0, 0, -1e-6, 0, 0, 0;
  other << 0.10, -0.40, 0.15, -2.10, 0.10, 1.90, 0.80;
  const FaultSet joint4{3};
  for (const bool weighted : {false, true}) {
    SCOPED_TRACE(weighted ? "weights 1 1 1 10 10 10" : "no weights");
    Solver fresh(robots::panda(), panda_wrench(weighted));
    Result cold;
    ASSERT_EQ(fresh.solve(panda_state(near), joint4, Strategy::Optimal, cold), Status::Ok);
    Solver used(robots::panda(), panda_wrench(weighted));
    Result before, warm;
    ASSERT_GE(static_cast<int>(used.solve(panda_state(other), joint4, Strategy::Optimal, before)), 0);
    ftforce::heap::calls = 0;
    ftforce::heap::counting = true;
    const Status status = used.solve(panda_state(near), joint4, Strategy::Optimal, warm);
    ftforce::heap::counting = false;
    EXPECT_EQ(ftforce::heap::calls.load(), 0);  // the fallback is on the real-time path too
    EXPECT_EQ(status, Status::Ok);
    EXPECT_LE(warm.final_jump_norm, 1e-9 * (1.0 + warm.jump_at_fault_norm));
    EXPECT_LE((warm.torque - cold.torque).norm(), 1e-6 * (1.0 + cold.torque.norm()));
    EXPECT_LE((warm.human_force - cold.human_force).norm(), 1e-6 * (1.0 + cold.human_force.norm()));
  }
}

// --- Random histories ---------------------------------------------------------------------

struct Robot {
  const char* name;
  Chain chain;
  ForceTask task;
};

std::vector<Robot> robots_under_test() {
  std::vector<Robot> out;
  ForceTask planar;  // fx fy fz in the tool frame: rank 2 of 3, as the paper's Case I
  out.push_back({"planar3", robots::planar3(), planar});
  ForceTask puma_arm;  // the paper's Case II: forces on joints 1-3
  puma_arm.joints = {0, 1, 2};
  out.push_back({"puma560 arm", robots::puma560(), puma_arm});
  ForceTask wrench;
  wrench.components = ForceTask::wrench();
  out.push_back({"puma560 wrench", robots::puma560(), wrench});
  out.push_back({"panda wrench", robots::panda(), panda_wrench(false)});
  out.push_back({"panda weighted", robots::panda(), panda_wrench(true)});
  out.push_back({"ur5e wrench", robots::ur5e(), wrench});
  return out;
}

// A pose: uniform in the joint ranges, or with some joints within 1e-10..1e-2 of 0 or +-pi/2
// (the arms' elbow and wrist singularities sit there).
Eigen::VectorXd random_q(const Chain& chain, test::Rng& rng) {
  Eigen::VectorXd q = test::random_pose(chain, rng);
  if (chance(rng, 0.4)) {
    for (int j = 0; j < chain.dof(); ++j) {
      if (!chance(rng, 0.5)) continue;
      const double base = chance(rng, 0.7) ? 0.0 : (chance(rng, 0.5) ? 1.0 : -1.0) * std::numbers::pi / 2;
      const double offset = (chance(rng, 0.5) ? 1.0 : -1.0) * std::pow(10.0, uniform(rng, -10.0, -2.0));
      q[j] = base + (chance(rng, 0.2) ? 0.0 : offset);
    }
  }
  return q;
}

// Forces, torques and human limits; `tight` limits hold the human near its force so that
// bounds are active.
Cooperation random_state(const Eigen::VectorXd& q, int m, test::Rng& rng) {
  Cooperation s;
  s.q = q;
  s.manipulator_force.resize(m);
  s.human_force.resize(m);
  s.human_min.resize(m);
  s.human_max.resize(m);
  const bool tight = chance(rng, 0.3);
  for (int i = 0; i < m; ++i) {
    const double unit = i < 3 ? 1.0 : 0.1;  // N, and N m for the moments
    s.manipulator_force[i] = uniform(rng, -40.0, 40.0) * unit;
    const double width = (tight ? uniform(rng, 0.0, 3.0) : uniform(rng, 0.0, 40.0)) * unit;
    if (chance(rng, 0.1)) {
      s.human_min[i] = s.human_max[i] = s.human_force[i] = 0.0;  // this component: no help
      continue;
    }
    s.human_force[i] = uniform(rng, -10.0, 10.0) * unit;
    s.human_min[i] = s.human_force[i] - uniform(rng, 0.0, width);
    s.human_max[i] = s.human_force[i] + uniform(rng, 0.0, width);
  }
  return s;
}

FaultSet random_faults(const std::vector<int>& joints, test::Rng& rng) {
  std::vector<int> pool = joints;
  std::shuffle(pool.begin(), pool.end(), rng);
  const int count = chance(rng, 0.7) || pool.size() < 3 ? 1 : 2;
  FaultSet f;
  for (int k = 0; k < count; ++k) f.add(pool[static_cast<std::size_t>(k)]);
  return f;
}

// Options: the model's torque limits, none, or random ones around a pose's torques (narrow,
// so that the optimum holds joints at them); either tie-break. The default tie tolerance:
// exact ties (0) make the answer jump between the ends of a near-tie with rounding
// (docs/architecture.md), so a path's last bits may choose either end.
SolverOptions random_options(const Robot& robot, const Cooperation& at, test::Rng& rng) {
  SolverOptions o;
  o.prefer = chance(rng, 0.5) ? Prefer::Robot : Prefer::Human;
  const double u = uniform(rng, 0.0, 1.0);
  if (u < 0.2) {
    o.no_torque_limits = true;
  } else if (u < 0.6) {
    Solver probe(robot.chain, robot.task, o);
    if (probe.set_state(at) != Status::Ok) return o;
    const int nt = probe.task_joint_count();
    o.torque_min.resize(nt);
    o.torque_max.resize(nt);
    for (int k = 0; k < nt; ++k) {
      const double motor = probe.gravity_torque()[k] + probe.torque()[k];
      const double width = chance(rng, 0.5) ? uniform(rng, 0.0, 2.0) : uniform(rng, 0.0, 20.0);
      o.torque_min[k] = chance(rng, 0.15) ? -kInf : motor - uniform(rng, 0.0, width);
      o.torque_max[k] = chance(rng, 0.15) ? kInf : motor + uniform(rng, 0.0, width);
    }
  }
  return o;
}

// KKT of stage 1, min ||W ([Pk I] x + dF0)|| over x = [U; dh] in its box: the gradient
// [Pk^T W^2 dF; W^2 dF] is zero on free variables, >= 0 at a lower bound, <= 0 at an upper.
// Returns the worst violation over the tolerance it is judged against (<= 1 passes).
double kkt_violation(const Solver& s, const Cooperation& state, const Result& r) {
  const Eigen::MatrixXd p = s.task_pinv();
  Eigen::VectorXd wj = r.final_jump;
  for (int i = 0; i < s.task_size(); ++i) wj[i] *= s.weights()[i] * s.weights()[i];
  const double scale = 1.0 + s.weighted_norm(s.task_force()) + r.jump_at_fault_norm + s.torque().norm() * p.norm();
  const double tol = 1e-9 * scale * (1.0 + p.norm()) * s.weights().maxCoeff();
  double worst = 0.0;
  const auto check = [&](double value, double lo, double hi, double gradient) {
    const double tb = 1e-9 * (1.0 + std::abs(value));
    worst = std::max({worst, (lo - value) / tb, (value - hi) / tb});
    const bool at_lo = std::isfinite(lo) && value - lo <= tb;
    const bool at_hi = std::isfinite(hi) && hi - value <= tb;
    if (at_lo && at_hi) return;
    if (at_lo) {
      worst = std::max(worst, -gradient / tol);
    } else if (at_hi) {
      worst = std::max(worst, gradient / tol);
    } else {
      worst = std::max(worst, std::abs(gradient) / tol);
    }
  };
  for (int k = 0; k < s.task_joint_count(); ++k) {
    if ((r.locked >> k) & 1u) continue;
    if (r.torque_change[k] == 0.0 && p.col(k).norm() <= 1e-10 * p.norm()) continue;  // powerless, kept
    const double motor = s.gravity_torque()[k] + r.torque[k];
    check(motor, s.torque_min()[k], s.torque_max()[k], p.col(k).dot(wj));
  }
  for (int i = 0; i < s.task_size(); ++i) check(r.human_force[i], state.human_min[i], state.human_max[i], wj[i]);
  return worst;
}

struct Worst {
  double effort = 0.0;  // |x_warm - x_cold| / (1 + |x_cold|), x = [tau + U; hF + dh]
  double jump = 0.0;    // (|dF_warm| - |dF_cold|) over the tie tolerance plus rounding
};

TEST(History, EveryAnswerEqualsAFreshSolversAfterARandomHistory) {
  SCOPED_TRACE(test::describe_seed(4000));
  test::Rng rng = test::make_rng("History.Random");
  const std::vector<Robot> robots = robots_under_test();
  const int per_robot = test::cases(4000);
  const Strategy strategies[] = {Strategy::Optimal, Strategy::RobotFirst, Strategy::HumanFirst};
  for (const Robot& robot : robots) {
    SCOPED_TRACE(robot.name);
    const ForceTask resolved = resolve_task(robot.chain, robot.task);
    const int m = static_cast<int>(resolved.components.size());
    Worst worst;
    int compared = 0, ill_posed = 0, other_end = 0, fell_back = 0;
    for (int i = 0; i < per_robot; ++i) {
      const Eigen::VectorXd q = random_q(robot.chain, rng);
      const Cooperation target = random_state(q, m, rng);
      const FaultSet faults = random_faults(resolved.joints, rng);
      const SolverOptions options = random_options(robot, target, rng);
      Solver fresh(robot.chain, robot.task, options);
      Solver used(robot.chain, robot.task, options);
      // The history: 1..6 solves of other states, mostly of the same fault set (whose working
      // set the optimum keeps), some at poses within 1e-8..1e-2 of the target's.
      const int steps = std::uniform_int_distribution<int>(1, 6)(rng);
      for (int t = 0; t < steps; ++t) {
        Eigen::VectorXd qh = random_q(robot.chain, rng);
        if (chance(rng, 0.4)) {
          qh = q;
          const double size = std::pow(10.0, uniform(rng, -8.0, -2.0));
          for (int j = 0; j < qh.size(); ++j) qh[j] += uniform(rng, -size, size);
        }
        const Cooperation before = chance(rng, 0.3) ? Cooperation{qh, {}, target.manipulator_force, target.human_force,
                                                                   target.human_min, target.human_max}
                                                     : random_state(qh, m, rng);
        const FaultSet hf = chance(rng, 0.75) ? faults : random_faults(resolved.joints, rng);
        const Strategy hs = chance(rng, 0.8) ? Strategy::Optimal : strategies[t % 3];
        Result ignored;
        used.solve(before, hf, hs, ignored);
      }
      for (const Strategy strategy : strategies) {
        Result cold, warm;
        const Status sc = fresh.solve(target, faults, strategy, cold);
        const Status sw = used.solve(target, faults, strategy, warm);
        // The same status; ok and degraded may differ only where the jumps are within the
        // tie tolerance of each other and straddle the jump tolerance (checked below).
        const bool answered = static_cast<int>(sc) >= 0 && static_cast<int>(sw) >= 0;
        if (!(answered && (sc == Status::Ok || sc == Status::Degraded) && (sw == Status::Ok || sw == Status::Degraded))) {
          ASSERT_EQ(sw, sc) << "case " << i << " " << to_string(strategy);
        }
        if (!answered) break;
        const double x_scale = 1.0 + cold.torque.norm() + cold.human_force.norm();
        const double effort = std::max((warm.torque - cold.torque).norm(), (warm.human_force - cold.human_force).norm()) / x_scale;
        const double tie = options.tie_tolerance * (1.0 + used.weighted_norm(used.task_force()) + cold.jump_at_fault_norm);
        const double rounding = 1e-9 * (1.0 + used.weighted_norm(used.task_force()) + cold.jump_at_fault_norm);
        // Well posed: Pk's condition within 1e6 (the fast paths' bound, docs/architecture.md).
        // Beyond it the efforts are fixed only to ~1e-16 kappa of the jumps, which can reach
        // 1e8 N there: the jumps are compared, with ten times the tolerance.
        const double condition = fresh.reduced_condition_number();
        const bool well_posed = std::isfinite(condition) && condition <= 1e6;
        ++(well_posed ? compared : ill_posed);
        const double jump_tol = (well_posed ? 1.0 : 10.0) * (tie + rounding);
        worst.jump = std::max(worst.jump, std::abs(warm.final_jump_norm - cold.final_jump_norm) / jump_tol);
        EXPECT_LE(std::abs(warm.final_jump_norm - cold.final_jump_norm), jump_tol)
            << "case " << i << " " << to_string(strategy) << " cold " << cold.final_jump_norm << " warm "
            << warm.final_jump_norm << " at fault " << cold.jump_at_fault_norm << " condition " << condition;
        if (!well_posed) continue;
        // The same answer: the jump within the tie tolerance, the efforts within 1e-5. Not
        // yet everywhere: near a tie (stage 1's answers within the tie tolerance form a set)
        // whether the relaxed later stages are tried depends on stage 1's working set, so a
        // rare answer is the other end of the near-tie; counted, and bounded below.
        if (effort > 1e-5 && std::abs(warm.final_jump_norm - cold.final_jump_norm) <= tie) {
          ++other_end;
          continue;
        }
        worst.effort = std::max(worst.effort, effort);
        EXPECT_LE(effort, 1e-5) << "case " << i << " " << to_string(strategy) << "\n torque cold "
                                << cold.torque.transpose() << "\n torque warm " << warm.torque.transpose()
                                << "\n human cold " << cold.human_force.transpose() << "\n human warm "
                                << warm.human_force.transpose() << "\n jumps " << cold.final_jump_norm << " "
                                << warm.final_jump_norm << " status " << to_string(sc) << " prefer "
                                << to_string(options.prefer);
        if (strategy == Strategy::Optimal) {
          // Never worse than doing nothing (U = 0 and no human change are always in the box),
          // and, where it is not the fresh answer to 1e-6, certified as well as that one.
          EXPECT_LE(warm.final_jump_norm, warm.jump_at_fault_norm + rounding) << "case " << i;
          EXPECT_EQ(warm.torque_violation, 0u) << "case " << i;
          if (effort > 1e-6) {
            EXPECT_LE(kkt_violation(used, target, warm), std::max(1.0, kkt_violation(fresh, target, cold))) << "case " << i;
          }
          if (warm.iterations > cold.iterations) ++fell_back;
        }
      }
      if (::testing::Test::HasFailure()) return;
    }
    std::printf("[          ] %s: %d answers compared (and %d jumps of ill-posed states); worst effort "
                "difference %.2e (relative), worst jump difference %.2f of its tolerance; %d at the other "
                "end of a near-tie; %d warm solves took more iterations than the fresh ones\n",
                robot.name, compared, ill_posed, worst.effort, worst.jump, other_end, fell_back);
    EXPECT_LE(other_end, compared / 2000 + 1);
  }
}

}  // namespace
}  // namespace ftforce
