// tests/test_realtime.cpp — the real-time contract of ftforce::Solver:
//  1. zero heap allocations across 100,000 solves (random faults, all strategies, both
//     preferences, panda / iiwa14 / puma560 / ur5e, with and without torque limits, tool and
//     base frames, invalid calls mixed in), witnessed by counting every global allocation
//     function and by glibc's mallinfo2();
//  2. the fast paths (normal equations) make the SVD's rank decisions and give its values,
//     on random poses, random chains and poses approaching singularities;
//  3. the benchmark's ftforce and baseline (bench/) agree on the benchmark inputs.
//
// Allocation counting: all tests link into one executable, whose global allocation functions
// (operator new/delete in every form, and glibc's malloc family) are replaced once, by
// bench/counting_heap.hpp in tests/test_bvls.cpp, with wrappers that count while
// ftforce::heap::counting is set. This file reads those counters, after checking that they
// see an ordinary allocation.
#include "baseline.hpp"
#include "cases.hpp"
#include "counting_heap.hpp"
#include "support/cooperation.hpp"

#include "ftforce/robots.hpp"
#include "ftforce/solver.hpp"

#include <gtest/gtest.h>

#include <atomic>
#include <cmath>
#include <cstdlib>
#include <memory>
#include <numbers>
#include <random>
#include <vector>

#if defined(__GLIBC__)
#include <malloc.h>
#endif


namespace ftforce {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

// ---- 1. no heap allocation ------------------------------------------------------------------

struct Job {
  bool set_state = false;   // set_state before this solve
  bool combined = false;    // use solve(state, faults, strategy, out)
  int state = 0;
  FaultSet faults;
  Strategy strategy = Strategy::RobotFirst;
};

struct SolveSetup {
  std::unique_ptr<Solver> solver;
  std::vector<Cooperation> states;
  std::vector<Job> jobs;
};

Cooperation random_state(const Chain& chain, const ForceTask& task, std::mt19937_64& rng, double scale) {
  std::uniform_real_distribution<double> unit(-1.0, 1.0);
  const ForceTask t = resolve_task(chain, task);
  const int m = static_cast<int>(t.components.size());
  Cooperation s;
  s.q.resize(chain.dof());
  for (int i = 0; i < chain.dof(); ++i) {
    const Joint& j = chain.joint(i);
    const double lo = std::isfinite(j.q_min) ? j.q_min : -std::numbers::pi;
    const double hi = std::isfinite(j.q_max) ? j.q_max : std::numbers::pi;
    s.q[i] = lo + (hi - lo) * (0.5 + 0.5 * unit(rng));
  }
  s.manipulator_force.resize(m);
  s.human_force.resize(m);
  s.human_min.resize(m);
  s.human_max.resize(m);
  for (int i = 0; i < m; ++i) {
    const double f = static_cast<int>(t.components[static_cast<std::size_t>(i)]) < 3 ? scale : 0.1 * scale;
    s.manipulator_force[i] = f * unit(rng);
    s.human_max[i] = 0.4 * f * (0.5 + 0.5 * unit(rng));
    s.human_min[i] = -0.4 * f * (0.5 + 0.5 * unit(rng));
    s.human_force[i] = 0.5 * (s.human_min[i] + s.human_max[i]);
  }
  return s;
}

// A solver and a pre-drawn job list (all allocation happens here, before counting).
SolveSetup make_setup(const Chain& chain, ForceTask task, SolverOptions options, std::mt19937_64& rng, int jobs) {
  SolveSetup setup;
  setup.solver = std::make_unique<Solver>(chain, task, options);
  const std::vector<int> joints = setup.solver->task().joints;
  for (int i = 0; i < 64; ++i) setup.states.push_back(random_state(chain, task, rng, 40.0));
  std::uniform_int_distribution<int> pick_state(0, static_cast<int>(setup.states.size()) - 1);
  std::uniform_int_distribution<int> pick_strategy(0, 2);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  for (int i = 0; i < jobs; ++i) {
    Job job;
    job.set_state = i % 5 == 0;
    job.combined = i % 17 == 3;
    job.state = pick_state(rng);
    job.strategy = static_cast<Strategy>(pick_strategy(rng));
    // 1 to nt task joints locked (sometimes all), now and then a joint outside the task
    // or out of range (InvalidInput, also part of the contract).
    const double u = unit(rng);
    if (u < 0.02) {
      job.faults = FaultSet{kMaxDof};  // invalid index
    } else if (u < 0.04 && static_cast<int>(joints.size()) < chain.dof()) {
      for (int j = 0; j < chain.dof(); ++j) {
        if (std::find(joints.begin(), joints.end(), j) == joints.end()) job.faults.add(j);
      }
    } else {
      for (int j : joints) {
        if (unit(rng) < 0.3) job.faults.add(j);
      }
      if (job.faults.empty()) job.faults.add(joints[static_cast<std::size_t>(i) % joints.size()]);
    }
    setup.jobs.push_back(job);
  }
  return setup;
}

TEST(RealTime, NoHeapAllocationAcrossOneHundredThousandSolves) {
  std::mt19937_64 rng(20240611);
  std::vector<SolveSetup> setups;
  const int per_setup = 100000 / 10;
  const std::vector<Component> forces = ForceTask::forces(), wrench = ForceTask::wrench();
  auto task = [](std::vector<Component> c, std::vector<int> joints, Frame frame) {
    ForceTask t;
    t.components = std::move(c);
    t.joints = std::move(joints);
    t.frame = frame;
    return t;
  };
  SolverOptions prefer_human;
  prefer_human.prefer = Prefer::Human;
  SolverOptions no_limits;
  no_limits.no_torque_limits = true;
  SolverOptions tight;  // tight custom limits: the optimum runs into them
  tight.torque_min = TaskJointVector::Constant(7, -5.0);
  tight.torque_max = TaskJointVector::Constant(7, 5.0);
  tight.gravity = false;
  setups.push_back(make_setup(robots::panda(), task(wrench, {}, Frame::Tool), {}, rng, per_setup));
  setups.push_back(make_setup(robots::panda(), task(forces, {}, Frame::Base), prefer_human, rng, per_setup));
  setups.push_back(make_setup(robots::iiwa14(), task(forces, {}, Frame::Tool), {}, rng, per_setup));
  setups.push_back(make_setup(robots::iiwa14(), task(wrench, {}, Frame::Tool), tight, rng, per_setup));
  setups.push_back(make_setup(robots::puma560(), task(forces, {0, 1, 2}, Frame::Tool), {}, rng, per_setup));
  setups.push_back(make_setup(robots::puma560(), task(wrench, {}, Frame::Base), prefer_human, rng, per_setup));
  setups.push_back(make_setup(robots::ur5e(), task(wrench, {}, Frame::Tool), {}, rng, per_setup));
  setups.push_back(make_setup(robots::ur5e(), task(forces, {0, 1, 2}, Frame::Tool), no_limits, rng, per_setup));
  setups.push_back(make_setup(robots::planar3(), ForceTask{}, {}, rng, per_setup));  // rank-deficient P
  setups.push_back(make_setup(robots::ur5e(), task(forces, {}, Frame::Tool), prefer_human, rng, per_setup));
  auto result = std::make_unique<Result>();
  std::array<int, 8> statuses{};  // by Status + 4: ForceUnreachable (-4) .. OverTorqueLimit (3)
  for (SolveSetup& s : setups) s.solver->set_state(s.states[0]);

  // The counter must see ordinary allocations, or zero would prove nothing.
  ftforce::heap::calls = 0;
  ftforce::heap::counting = true;
  {
    int* volatile p = new int(7);
    delete p;
  }
  ftforce::heap::counting = false;
  ASSERT_GE(ftforce::heap::calls.load(), 1);

#if defined(__GLIBC__)
  const struct mallinfo2 before = mallinfo2();
#endif
  ftforce::heap::calls = 0;
  ftforce::heap::counting = true;
  long solves = 0;
  for (std::size_t i = 0; i < static_cast<std::size_t>(per_setup); ++i) {
    for (SolveSetup& s : setups) {
      const Job& job = s.jobs[i];
      const Cooperation& state = s.states[static_cast<std::size_t>(job.state)];
      Status status;
      if (job.combined) {
        status = s.solver->solve(state, job.faults, job.strategy, *result);
      } else {
        if (job.set_state) s.solver->set_state(state);
        status = s.solver->solve(job.faults, job.strategy, *result);
      }
      ++statuses[static_cast<std::size_t>(static_cast<int>(status) + 4)];
      ++solves;
    }
  }
  ftforce::heap::counting = false;
  const long heap_calls = ftforce::heap::calls.load();
#if defined(__GLIBC__)
  const struct mallinfo2 after = mallinfo2();
  // Second witness: the allocator's books did not move (in-use bytes, mmapped blocks).
  EXPECT_EQ(after.uordblks, before.uordblks);
  EXPECT_EQ(after.hblks, before.hblks);
  EXPECT_EQ(after.hblkhd, before.hblkhd);
#endif
  EXPECT_EQ(solves, 100000);
  EXPECT_EQ(heap_calls, 0) << "heap allocations on the solve path";
  // Real work was done: answers of every kind, errors too.
  EXPECT_GT(statuses[4], 10000);  // ok
  EXPECT_GT(statuses[5], 10000);  // degraded
  EXPECT_GT(statuses[3], 100);    // invalid input
  EXPECT_GT(statuses[2], 0);      // infeasible before fault (tight limits)
#ifdef EIGEN_RUNTIME_NO_MALLOC
  // FTFORCE_EIGEN_NO_MALLOC: the Solver turned Eigen's guard off and restored it.
  EXPECT_TRUE(Eigen::internal::is_malloc_allowed());
#endif
}

// ---- 2. fast paths against the SVD ----------------------------------------------------------

// Same case solved with fast paths on and off: the same ranks and, to rounding, the same P and
// the same results.
struct PathCounts {
  int fast_p = 0, svd_p = 0, fast_pk = 0, svd_pk = 0, compared = 0;
};

void compare_paths(const Chain& chain, const ForceTask& task, const Cooperation& state, const FaultSet& faults,
                   PathCounts& counts, const char* what) {
  SolverOptions off;
  off.fast_paths = false;
  Solver fast(chain, task), svd(chain, task, off);
  const Status a = fast.set_state(state), b = svd.set_state(state);
  ASSERT_EQ(a, b) << what;
  if (a != Status::Ok) return;
  ASSERT_FALSE(svd.task_pinv_fast());
  ++(fast.task_pinv_fast() ? counts.fast_p : counts.svd_p);
  ASSERT_EQ(fast.rank(), svd.rank()) << what;
  const double p_norm = Eigen::MatrixXd(svd.task_pinv()).norm();
  EXPECT_LE((Eigen::MatrixXd(fast.task_pinv()) - Eigen::MatrixXd(svd.task_pinv())).norm(), 1e-9 * p_norm) << what;
  for (Strategy strategy : {Strategy::RobotFirst, Strategy::HumanFirst, Strategy::Optimal}) {
    Result rf, rs;
    const Status sf = fast.solve(faults, strategy, rf), ss = svd.solve(faults, strategy, rs);
    ASSERT_EQ(sf, ss) << what << " " << to_string(strategy);
    if (static_cast<int>(sf) < 0) continue;
    if (strategy == Strategy::RobotFirst) ++(fast.reduced_pinv_fast() ? counts.fast_pk : counts.svd_pk);
    ASSERT_EQ(rf.rank_after, rs.rank_after) << what;
    ++counts.compared;
    const double scale = 1.0 + fast.torque().norm() * p_norm + fast.task_force().norm() + rs.jump_at_fault.norm() +
                         rs.torque.norm() + rs.human_force.norm();
    EXPECT_LE((rf.torque - rs.torque).norm(), 1e-9 * scale) << what << " " << to_string(strategy);
    EXPECT_LE((rf.human_force - rs.human_force).norm(), 1e-9 * scale) << what << " " << to_string(strategy);
    EXPECT_LE((rf.final_jump - rs.final_jump).norm(), 1e-9 * scale) << what << " " << to_string(strategy);
  }
}

TEST(RealTime, FastPathsMakeTheSvdRankDecisionsOnRandomCases) {
  test::Rng rng = test::make_rng("RealTime.FastPaths");
  const int count = test::cases(3000);
  PathCounts counts;
  for (int i = 0; i < count; ++i) {
    const test::CooperationCase c = test::random_cooperation(rng);
    compare_paths(c.chain, c.task, c.state, c.faults, counts, "random chain");
    if (::testing::Test::HasFailure()) {
      ADD_FAILURE() << "case " << i;
      return;
    }
  }
  // Both paths are exercised.
  EXPECT_GT(counts.fast_p, count / 4);
  EXPECT_GT(counts.svd_p, 0);
  EXPECT_GT(counts.fast_pk, count / 10);
  EXPECT_GT(counts.svd_pk, 0);
}

TEST(RealTime, FastPathsAgreeWithTheSvdApproachingSingularities) {
  // Poses at distance eps from a singularity: PUMA 560 with the arm stretched (elbow:
  // q3 = -atan2(a3, d4) lines up links 2 and 3), UR5e with the wrist aligned (q5 = 0), Panda
  // with the elbow straight (q4 at its bound near 0) and iiwa14 straight (q = 0). Small eps
  // must take the SVD, large eps the fast path, and the two always agree.
  PathCounts counts;
  const double elbow = -std::atan2(0.0203, 0.4318);
  struct Singular {
    Chain chain;
    ForceTask task;
    Eigen::VectorXd q;
    int joint;  // moved by eps
    FaultSet faults;
  };
  auto task = [](std::vector<Component> c, std::vector<int> j) {
    ForceTask t;
    t.components = std::move(c);
    t.joints = std::move(j);
    return t;
  };
  std::vector<Singular> cases;
  Eigen::VectorXd q6(6), q7(7);
  q6 << 0.3, -0.6, elbow, 0.2, 0.4, 0.1;
  cases.push_back({robots::puma560(), task(ForceTask::forces(), {0, 1, 2}), q6, 2, FaultSet{0}});
  cases.push_back({robots::puma560(), task(ForceTask::wrench(), {}), q6, 2, FaultSet{3}});
  q6 << 0.3, -1.0, 1.2, -0.5, 0.0, 0.7;
  cases.push_back({robots::ur5e(), task(ForceTask::wrench(), {}), q6, 4, FaultSet{1}});
  q7 << 0.2, 0.3, -0.1, -0.0698, 0.4, 1.2, 0.1;
  cases.push_back({robots::panda(), task(ForceTask::wrench(), {}), q7, 3, FaultSet{5}});
  q7 << 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0;
  cases.push_back({robots::iiwa14(), task(ForceTask::forces(), {}), q7, 3, FaultSet{0, 4}});
  for (const Singular& s : cases) {
    for (double eps : {0.0, 1e-12, 1e-9, 1e-7, 1e-5, 1e-4, 1e-3, 1e-2, 3e-2, 0.1, 0.3}) {
      for (double sign : {1.0, -1.0}) {
        Cooperation state;
        state.q = s.q;
        state.q[s.joint] += sign * eps;
        const int m = static_cast<int>(s.task.components.size());
        state.manipulator_force = TaskVector::LinSpaced(m, 30.0, -20.0);
        state.human_force = TaskVector::Constant(m, 1.0);
        state.human_min = TaskVector::Constant(m, -15.0);
        state.human_max = TaskVector::Constant(m, 15.0);
        compare_paths(s.chain, s.task, state, s.faults, counts, s.chain.name().c_str());
        if (::testing::Test::HasFailure()) {
          ADD_FAILURE() << s.chain.name() << " eps " << sign * eps;
          return;
        }
      }
    }
  }
  EXPECT_GT(counts.svd_p, 0);   // at and near the singularity
  EXPECT_GT(counts.fast_p, 0);  // away from it
  EXPECT_GT(counts.svd_pk + counts.fast_pk, 0);
}

TEST(RealTime, RankDeficientTasksTakeTheSvd) {
  // The paper's planar arm: Fz is always zero, P has rank 2 of 3; the fast path must decline.
  Solver solver(robots::planar3(), ForceTask{});
  Cooperation s;
  const double deg = std::numbers::pi / 180.0;
  s.q = Eigen::Vector3d(25 * deg, 90 * deg, 80 * deg);
  s.manipulator_force = Eigen::Vector3d(45, 70, 0);
  s.human_force = Eigen::Vector3d(5, 10, 0);
  s.human_min = TaskVector::Constant(3, -20);
  s.human_max = TaskVector::Constant(3, 20);
  ASSERT_EQ(solver.set_state(s), Status::Ok);
  EXPECT_FALSE(solver.task_pinv_fast());
  EXPECT_EQ(solver.rank(), 2);
  Result r;
  solver.solve(FaultSet{1}, Strategy::RobotFirst, r);
  EXPECT_EQ(r.rank_after, 2);  // two independent columns: full column rank, either path

  // iiwa14, force task: joint 7's axis passes through the tool origin, so its column of P is
  // rounding noise. With joints 1-4 locked, Pk = [p5 p6 p7] has rank 2: the fast path must
  // decline and the SVD's noise floor drop the third singular value.
  ForceTask forces;
  Solver iiwa(robots::iiwa14(), forces);
  Cooperation t;
  t.q.resize(7);
  t.q << 0.3, 0.5, -0.2, -1.1, 0.4, 0.9, 0.2;
  t.manipulator_force = Eigen::Vector3d(20, -10, 30);
  t.human_force = Eigen::Vector3d(0, 0, 0);
  t.human_min = TaskVector::Constant(3, -20);
  t.human_max = TaskVector::Constant(3, 20);
  ASSERT_EQ(iiwa.set_state(t), Status::Ok);
  EXPECT_TRUE(iiwa.task_pinv_fast());
  EXPECT_EQ(iiwa.rank(), 3);
  iiwa.solve(FaultSet{0, 1, 2, 3}, Strategy::RobotFirst, r);
  EXPECT_FALSE(iiwa.reduced_pinv_fast());
  EXPECT_EQ(r.rank_after, 2);
  // The optimum leaves the joint that cannot act alone.
  iiwa.solve(FaultSet{0, 1, 2, 3}, Strategy::Optimal, r);
  EXPECT_EQ(r.torque_change[6], 0.0);
}

// ---- 3. the benchmark's two implementations agree -----------------------------------------------

TEST(RealTime, BenchmarkFtforceAndBaselineAgreeOnTheBenchmarkInputs) {
  for (const std::string& name : bench::case_names()) {
    const bench::Case c = bench::make_case(name);
    Solver solver(c.chain, c.task, c.options);
    bench::Baseline baseline(c);
    Result r;
    bench::BaselineResult b;
    int compared = 0;
    for (std::size_t k = 0; k < c.states.size(); ++k) {
      ASSERT_EQ(solver.set_state(c.states[k]), Status::Ok) << name << " state " << k;
      baseline.set_state(c.states[k]);
      ASSERT_EQ(solver.rank(), baseline.rank()) << name << " state " << k;
      const double p_norm = baseline.task_pinv().norm();
      ASSERT_LE((Eigen::MatrixXd(solver.task_pinv()) - baseline.task_pinv()).norm(), 1e-9 * p_norm) << name;
      for (const bench::Call& call : c.calls) {
        solver.solve(call.faults, call.strategy, r);
        baseline.solve(call.faults, call.strategy, b);
        const std::string where = name + " state " + std::to_string(k) + " fault " + call.faults.to_string() + " " +
                                  to_string(call.strategy);
        ASSERT_EQ(r.status, b.status) << where;
        ASSERT_EQ(r.rank_after, b.rank_after) << where;
        EXPECT_EQ(r.torque_violation, b.torque_violation) << where;
        // Relative to the size of the forces and torques involved (near-singular Pk can ask
        // for torque changes of 1e4 N m).
        const double scale = 1.0 + solver.torque().norm() * p_norm + solver.task_force().norm() +
                             b.jump_at_fault.norm() + b.torque.norm() + b.human_force.norm();
        const double tol = 1e-9 * scale;
        EXPECT_LE((Eigen::VectorXd(r.jump_at_fault) - b.jump_at_fault).norm(), tol) << where;
        EXPECT_LE((Eigen::VectorXd(r.torque) - b.torque).norm(), tol) << where;
        EXPECT_LE((Eigen::VectorXd(r.human_force) - b.human_force).norm(), tol) << where;
        EXPECT_LE((Eigen::VectorXd(r.manipulator_force) - b.manipulator_force).norm(), tol) << where;
        EXPECT_LE((Eigen::VectorXd(r.final_jump) - b.final_jump).norm(), tol) << where;
        ++compared;
        if (::testing::Test::HasFailure()) return;
      }
    }
    EXPECT_EQ(compared, static_cast<int>(c.states.size() * c.calls.size())) << name;
  }
}

}  // namespace
}  // namespace ftforce
