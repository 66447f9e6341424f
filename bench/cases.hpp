// bench/cases.hpp — the benchmark inputs, shared by bench/bench_solve.cpp and the test that
// checks ftforce against the baseline on exactly these inputs (tests/test_realtime.cpp).
//
// Each case is one robot and force task, a fixed list of (fault set, strategy) calls made
// after every set_state, and a fixed, seeded list of random states (pose within the joint
// limits, manipulator force, human force within its limit). A benchmark iteration is one
// set_state followed by every call of the case, on the next state of the list.
//
// The DH tables are typed in from docs/robots.md (as tests/test_kdl.cpp does), so the
// baseline builds its KDL chain from the published numbers and not from ftforce's model.
#pragma once

#include "ftforce/chain.hpp"
#include "ftforce/fault.hpp"
#include "ftforce/robots.hpp"
#include "ftforce/solver.hpp"
#include "ftforce/task.hpp"

#include <cmath>
#include <cstdint>
#include <numbers>
#include <random>
#include <stdexcept>
#include <string>
#include <vector>

namespace ftforce::bench {

/// One solve made after each set_state.
struct Call {
  FaultSet faults;
  Strategy strategy;
};

/// A published DH table (rows as DhRow documents for `convention`) and the tool transform
/// after the last DH frame.
struct DhTable {
  DhConvention convention = DhConvention::Standard;
  std::vector<DhRow> rows;
  Transform tool = Transform::Identity();
};

struct Case {
  std::string name;          ///< the <case> of solve/<case>/ftforce and solve/<case>/baseline
  Chain chain;               ///< ftforce's built-in model
  DhTable dh;                ///< the same robot as a DH table, for the baseline's KDL chain
  ForceTask task;
  SolverOptions options;
  std::vector<Call> calls;   ///< made in this order after every set_state
  std::vector<Cooperation> states;
};

inline constexpr int kDefaultStates = 1024;
inline constexpr std::uint64_t kSeed = 20240611;

namespace detail {

inline DhRow revolute(double a, double alpha, double d) { return DhRow{JointType::Revolute, a, alpha, d, 0.0, 0.0}; }

inline DhTable puma560_dh() {
  const double h = std::numbers::pi / 2;
  return {DhConvention::Standard,
          {revolute(0, h, 0), revolute(0.4318, 0, 0), revolute(0.0203, -h, 0.15005), revolute(0, h, 0.4318),
           revolute(0, -h, 0), revolute(0, 0, 0)},
          Transform::Identity()};
}

inline DhTable panda_dh() {
  const double h = std::numbers::pi / 2;
  return {DhConvention::Modified,
          {revolute(0, 0, 0.333), revolute(0, -h, 0), revolute(0, h, 0.316), revolute(0.0825, h, 0),
           revolute(-0.0825, -h, 0.384), revolute(0, h, 0), revolute(0.088, h, 0)},
          Transform(Eigen::Translation3d(0.0, 0.0, 0.107))};  // the flange row
}

inline DhTable iiwa14_dh() {
  const double h = std::numbers::pi / 2;
  return {DhConvention::Modified,
          {revolute(0, 0, 0.36), revolute(0, -h, 0), revolute(0, h, 0.42), revolute(0, h, 0), revolute(0, -h, 0.4),
           revolute(0, -h, 0), revolute(0, h, 0.126)},
          Transform::Identity()};
}

inline double uniform(std::mt19937_64& rng, double lo, double hi) {
  // Written out (not std::uniform_real_distribution) so the inputs are the same with any
  // standard library.
  const double u = static_cast<double>(rng() >> 11) * 0x1.0p-53;
  return lo + (hi - lo) * u;
}

/// Random states for `c`: q uniform within the joint limits (shrunk by 2 % at each end),
/// the manipulator's force uniform in [-force, force] (N) and [-moment, moment] (N m) per
/// component, the human's limit symmetric [-limit, limit] per component and its force
/// uniform within. States the solver rejects (a pre-fault torque beyond its limit, which
/// the optimal strategy reports as infeasible) are drawn again, so every call does work.
inline std::vector<Cooperation> random_states(const Case& c, int count, std::uint64_t seed, double force,
                                              double moment, double human_force_limit, double human_moment_limit) {
  std::mt19937_64 rng(seed);
  Solver probe(c.chain, c.task, c.options);
  const ForceTask task = resolve_task(c.chain, c.task);
  const int n = c.chain.dof();
  const int m = static_cast<int>(task.components.size());
  std::vector<Cooperation> states;
  states.reserve(static_cast<std::size_t>(count));
  int attempts = 0;
  while (static_cast<int>(states.size()) < count) {
    if (++attempts > 100 * count) throw std::runtime_error("bench: cannot draw feasible states for " + c.name);
    Cooperation s;
    s.q.resize(n);
    for (int i = 0; i < n; ++i) {
      const Joint& j = c.chain.joint(i);
      const double lo = std::isfinite(j.q_min) ? j.q_min : -std::numbers::pi;
      const double hi = std::isfinite(j.q_max) ? j.q_max : std::numbers::pi;
      const double margin = 0.02 * (hi - lo);
      s.q[i] = uniform(rng, lo + margin, hi - margin);
    }
    s.manipulator_force.resize(m);
    s.human_force.resize(m);
    s.human_min.resize(m);
    s.human_max.resize(m);
    for (int i = 0; i < m; ++i) {
      const bool is_force = static_cast<int>(task.components[static_cast<std::size_t>(i)]) < 3;
      const double f = is_force ? force : moment;
      const double l = is_force ? human_force_limit : human_moment_limit;
      s.manipulator_force[i] = uniform(rng, -f, f);
      s.human_min[i] = -l;
      s.human_max[i] = l;
      s.human_force[i] = uniform(rng, -l, l);
    }
    if (probe.set_state(s) != Status::Ok || probe.prefault_torque_violation() != 0) continue;
    states.push_back(std::move(s));
  }
  return states;
}

inline ForceTask task_of(std::vector<Component> components, std::vector<int> joints) {
  ForceTask t;
  t.frame = Frame::Tool;
  t.components = std::move(components);
  t.joints = std::move(joints);
  return t;
}

}  // namespace detail

/// The names of the cases, in benchmark order.
inline const std::vector<std::string>& case_names() {
  static const std::vector<std::string> names = {"puma560_arm", "panda_wrench", "panda_all_single", "iiwa14_pairs"};
  return names;
}

/// Builds case `name` with `states` seeded random states.
///   puma560_arm      forces fx fy fz, joints 1-3, tool frame, joint 2 locked: robot_first, human_first
///   panda_wrench     6-D wrench, joints 1-7, tool frame, joint 4 locked: robot_first, human_first, optimal
///   panda_all_single as panda_wrench for each single locked joint 1..7 in turn (21 solves)
///   iiwa14_pairs     forces, joints 1-7, tool frame, each of the 21 pairs locked: optimal
/// Torque limits are the models' (Panda 87/12 N m on the motor torque G + tau + U; iiwa14
/// 320..40 N m on tau + U, it has no inertials; PUMA none).
inline Case make_case(const std::string& name, int states = kDefaultStates, std::uint64_t seed = kSeed) {
  using C = Component;
  const std::vector<C> forces{C::Fx, C::Fy, C::Fz};
  const std::vector<C> wrench{C::Fx, C::Fy, C::Fz, C::Mx, C::My, C::Mz};
  const std::vector<int> all7{0, 1, 2, 3, 4, 5, 6};
  const std::vector<Strategy> three{Strategy::RobotFirst, Strategy::HumanFirst, Strategy::Optimal};
  if (name == "puma560_arm") {
    Case c{name, robots::puma560(), detail::puma560_dh(), detail::task_of(forces, {0, 1, 2}), {}, {}, {}};
    c.calls = {{FaultSet{1}, Strategy::RobotFirst}, {FaultSet{1}, Strategy::HumanFirst}};
    c.states = detail::random_states(c, states, seed + 1, 80.0, 0.0, 20.0, 0.0);
    return c;
  }
  if (name == "panda_wrench" || name == "panda_all_single") {
    Case c{name, robots::panda(), detail::panda_dh(), detail::task_of(wrench, all7), {}, {}, {}};
    if (name == "panda_wrench") {
      for (Strategy s : three) c.calls.push_back({FaultSet{3}, s});
    } else {
      for (int j = 0; j < 7; ++j) {
        for (Strategy s : three) c.calls.push_back({FaultSet{j}, s});
      }
    }
    c.states = detail::random_states(c, states, seed + 2, 30.0, 3.0, 20.0, 2.0);
    return c;
  }
  if (name == "iiwa14_pairs") {
    Case c{name, robots::iiwa14(), detail::iiwa14_dh(), detail::task_of(forces, all7), {}, {}, {}};
    for (const FaultSet& f : fault_sets(all7, 2)) c.calls.push_back({f, Strategy::Optimal});
    c.states = detail::random_states(c, states, seed + 3, 80.0, 0.0, 20.0, 0.0);
    return c;
  }
  throw std::invalid_argument("bench: unknown case " + name);
}

}  // namespace ftforce::bench
