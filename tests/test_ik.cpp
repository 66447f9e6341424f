// test_ik.cpp — inverse kinematics (ik.hpp). Room: ik's tests; reads ik, chain, kinematics,
// robots, urdf and KDL (the oracle of what an answer reaches), touches nothing else.
//   - random reachable poses (the pose of a random q within the limits) on every built-in
//     robot, the bundled UR5 URDF with a tool and random DH chains: each `ok` answer lies
//     within the limits and reaches the target within 1e-9 by ftforce's forward kinematics
//     and by KDL's; each not_reached answer is honest (its errors are FK's, above the
//     tolerance); at least 99.9 % are reached;
//   - position-only mode, held joints, distinct solutions (a 6-joint arm's branches);
//   - a pose beyond reach answers not_reached after one attempt; an unreachable orientation
//     answers not_reached with the best errors, as FK measures them;
//   - the attempts are one seeded sequence: the same inputs give the same bits, and an `ok`
//     under a time budget is the attempts-only answer;
//   - bad inputs: invalid_input, never a claim; bad options throw naming the field;
//   - zero heap calls in the solve (the counting heap of bench/counting_heap.hpp).
// Attempts, not time, bound the solves here (time_budget = 0): the results do not depend on
// the machine's load. The time budget itself is exercised by the benchmark (bench_ik.cpp).
#include "counting_heap.hpp"
#include "ftforce/ik.hpp"
#include "ftforce/kinematics.hpp"
#include "ftforce/robots.hpp"
#include "ftforce/urdf.hpp"
#include "support/kdl_model.hpp"
#include "support/random.hpp"

#include <gtest/gtest.h>
#include <kdl/chainfksolverpos_recursive.hpp>
#include <kdl/jntarray.hpp>

#include <algorithm>
#include <array>
#include <cmath>
#include <memory>
#include <string>
#include <vector>

namespace {

using ftforce::Chain;
using ftforce::FaultSet;
using ftforce::IkMode;
using ftforce::IkOptions;
using ftforce::IkResult;
using ftforce::IkSolver;
using ftforce::IkStatus;
using ftforce::Transform;

constexpr double kClaim = 1e-9;  // what an `ok` must reach, by either forward kinematics

// Attempts-only options: deterministic whatever the machine's load.
IkOptions attempts_only(IkMode mode = IkMode::Pose, int attempts = 500) {
  IkOptions o;
  o.mode = mode;
  o.position_tolerance = 1e-10;
  o.orientation_tolerance = 1e-10;
  o.time_budget = 0.0;
  o.max_attempts = attempts;
  return o;
}

double angle_between(const Eigen::Matrix3d& a, const Eigen::Matrix3d& b) {
  return Eigen::AngleAxisd(Eigen::Matrix3d(a.transpose() * b)).angle();
}

// Checks one answer against the target by both forward kinematics; returns true when it
// is `ok`. An `ok` must reach within kClaim; a not_reached must report FK's own errors.
struct Checker {
  explicit Checker(const Chain& c) : chain(c), kdl(ftforce::test::kdl_chain(c)), fk(kdl), qk(kdl.getNrOfJoints()) {}

  bool check(const Transform& target, IkMode mode, const IkResult& r, const std::string& what) {
    EXPECT_NE(r.status, IkStatus::InvalidInput) << what;
    EXPECT_EQ(r.q.size(), chain.dof()) << what;
    for (int i = 0; i < chain.dof(); ++i) {
      EXPECT_GE(r.q[i], chain.joint(i).q_min) << what << " joint " << i + 1;
      EXPECT_LE(r.q[i], chain.joint(i).q_max) << what << " joint " << i + 1;
    }
    const Transform ours = ftforce::tool_pose(chain, r.q);
    qk.data = r.q;
    KDL::Frame theirs_kdl;
    EXPECT_GE(fk.JntToCart(qk, theirs_kdl), 0);
    const Transform theirs = ftforce::test::from_kdl(theirs_kdl);
    const double p_ours = (ours.translation() - target.translation()).norm();
    const double p_theirs = (theirs.translation() - target.translation()).norm();
    const bool pose = mode == IkMode::Pose;
    const double o_ours = pose ? angle_between(ours.linear(), target.linear()) : 0.0;
    const double o_theirs = pose ? angle_between(theirs.linear(), target.linear()) : 0.0;
    // The reported errors are forward kinematics' at the returned q (to rounding).
    EXPECT_NEAR(r.position_error, p_ours, 1e-12) << what;
    if (pose) {
      EXPECT_NEAR(r.orientation_error, o_ours, 1e-12) << what;
    } else {
      EXPECT_TRUE(std::isnan(r.orientation_error)) << what;
    }
    if (r.status == IkStatus::Ok) {
      EXPECT_LE(p_ours, kClaim) << what;
      EXPECT_LE(p_theirs, kClaim) << what << " (KDL)";
      EXPECT_LE(o_ours, kClaim) << what;
      EXPECT_LE(o_theirs, kClaim) << what << " (KDL)";
      EXPECT_FALSE(r.budget_spent) << what;
      return true;
    }
    EXPECT_EQ(r.status, IkStatus::NotReached) << what;
    // Honest: a not_reached really misses a tolerance.
    EXPECT_TRUE(r.position_error > 1e-10 || (pose && r.orientation_error > 1e-10)) << what;
    return false;
  }

  const Chain& chain;
  KDL::Chain kdl;
  KDL::ChainFkSolverPos_recursive fk;
  KDL::JntArray qk;
};

// The fewest poses a success rate of `rate` allows in `count` cases. At least 3 misses are
// allowed: at the sanitizer run's scale (0.1) a 99 % bound over 100 cases would tolerate one
// miss, and an -O1 build rounds differently from -O3 (other iterates, another miss or two).
int at_least(double rate, int count) {
  const int misses = std::max(3, static_cast<int>(std::floor((1.0 - rate) * count)));
  return count - misses;
}

// `count` random reachable poses of `chain`, seeded half from the middle of the ranges and
// half from a random q; returns the count reached.
int solve_random_poses(const Chain& chain, IkMode mode, ftforce::test::Rng& rng, int count) {
  IkSolver ik(chain, attempts_only(mode));
  Checker checker(chain);
  int reached = 0;
  IkResult r;
  for (int c = 0; c < count; ++c) {
    const Eigen::VectorXd q = ftforce::test::random_pose(chain, rng);
    const Eigen::VectorXd seed = ftforce::test::random_pose(chain, rng);
    const Transform target = ftforce::tool_pose(chain, q);
    if (c % 2 == 0) {
      ik.solve(target, r);
    } else {
      ik.solve(target, seed, r);
    }
    reached += checker.check(target, mode, r, chain.name() + " pose " + std::to_string(c)) ? 1 : 0;
    if (::testing::Test::HasFailure()) return reached;
  }
  return reached;
}

TEST(Ik, RandomReachablePosesOnEveryBuiltInRobot) {
  SCOPED_TRACE(ftforce::test::describe_seed(10000));
  const int count = ftforce::test::cases(10000);
  for (const std::string& name : ftforce::robots::names()) {
    const Chain chain = ftforce::robots::by_name(name);
    auto rng = ftforce::test::make_rng("Ik.RandomPoses." + name);
    const int reached = solve_random_poses(chain, IkMode::Pose, rng, count);
    EXPECT_GE(reached, at_least(0.999, count)) << name << ": " << reached << " of " << count;
  }
}

TEST(Ik, RandomReachablePositionsOnEveryBuiltInRobot) {
  SCOPED_TRACE(ftforce::test::describe_seed(2000));
  const int count = ftforce::test::cases(2000);
  for (const std::string& name : ftforce::robots::names()) {
    const Chain chain = ftforce::robots::by_name(name);
    auto rng = ftforce::test::make_rng("Ik.RandomPositions." + name);
    const int reached = solve_random_poses(chain, IkMode::Position, rng, count);
    EXPECT_GE(reached, at_least(0.999, count)) << name << ": " << reached << " of " << count;
  }
}

TEST(Ik, BundledUr5UrdfWithATool) {
  SCOPED_TRACE(ftforce::test::describe_seed(2000));
  const Chain flange = ftforce::urdf::load_file(std::string(FTFORCE_SOURCE_DIR) + "/robots/ur-noetic_ur5.urdf", {"base", "tool0"}).chain;
  ftforce::Tool tool;
  tool.offset = ftforce::xyz_rpy(Eigen::Vector3d(0.0, 0.02, 0.15), Eigen::Vector3d(0.3, -0.2, 0.5));
  tool.mass = 1.5;
  const Chain chain = flange.with_tool(tool);
  auto rng = ftforce::test::make_rng("Ik.Ur5Urdf");
  const int count = ftforce::test::cases(2000);
  EXPECT_GE(solve_random_poses(chain, IkMode::Pose, rng, count), at_least(0.999, count));
}

TEST(Ik, RandomDhChainsWithPrismaticJoints) {
  SCOPED_TRACE(ftforce::test::describe_seed(200));
  auto rng = ftforce::test::make_rng("Ik.RandomDhChains");
  int prismatic = 0;
  for (const ftforce::DhConvention convention : {ftforce::DhConvention::Standard, ftforce::DhConvention::Modified}) {
    for (int k = 0; k < 10; ++k) {
      ftforce::test::DhChainOptions options;
      options.min_joints = 6;  // 6 equations: fewer joints reach only a few random poses' neighbours
      const ftforce::test::DhChainSample sample = ftforce::test::random_dh_chain(rng, convention, options);
      prismatic += ftforce::test::prismatic_count(sample.rows);
      const int count = ftforce::test::cases(200);
      const int reached = solve_random_poses(sample.chain, IkMode::Pose, rng, count);
      // Random tables include near-degenerate ones (parallel axes, zero lengths): 99 %.
      EXPECT_GE(reached, at_least(0.99, count)) << to_string(convention) << " chain " << k;
    }
  }
  EXPECT_GT(prismatic, 0);
}

TEST(Ik, HeldJointsKeepTheirSeedValues) {
  SCOPED_TRACE(ftforce::test::describe_seed(1000));
  for (const std::string& name : {std::string("panda"), std::string("iiwa14")}) {
    const Chain chain = ftforce::robots::by_name(name);
    IkSolver ik(chain, attempts_only());
    Checker checker(chain);
    auto rng = ftforce::test::make_rng("Ik.Held." + name);
    int reached = 0;
    const int count = ftforce::test::cases(1000);
    IkResult r;
    for (int c = 0; c < count; ++c) {
      // A 7-joint arm with one joint held at the value of a known answer still reaches it.
      const Eigen::VectorXd q = ftforce::test::random_pose(chain, rng);
      const int held = c % chain.dof();
      Eigen::VectorXd seed = ftforce::test::random_pose(chain, rng);
      seed[held] = q[held];
      const Transform target = ftforce::tool_pose(chain, q);
      ik.solve(target, seed, FaultSet{held}, r);
      ASSERT_EQ(r.q[held], q[held]) << name << " joint " << held + 1 << " moved";
      reached += checker.check(target, IkMode::Pose, r, name + " held " + std::to_string(c)) ? 1 : 0;
    }
    EXPECT_GE(reached, at_least(0.99, count)) << name;
  }
}

TEST(Ik, DistinctSolutionsAreTheArmsBranches) {
  SCOPED_TRACE(ftforce::test::describe_seed(100));
  // A UR5e's wrist pose has up to 8 solutions in a 2 pi window per joint (its limits are
  // +-2 pi, so each may appear shifted by 2 pi as well): collect up to 16.
  const Chain chain = ftforce::robots::ur5e();
  IkOptions options = attempts_only(IkMode::Pose, 400);
  IkSolver ik(chain, options);
  Checker checker(chain);
  auto rng = ftforce::test::make_rng("Ik.Distinct");
  std::array<IkResult, 16> found;
  int at_least_four = 0;
  const int count = ftforce::test::cases(100);
  for (int c = 0; c < count; ++c) {
    const Eigen::VectorXd q = ftforce::test::random_pose(chain, rng);
    const Transform target = ftforce::tool_pose(chain, q);
    const int n = ik.solve_distinct(target, ik.middle(), FaultSet{}, found, 1e-3);
    ASSERT_GE(n, 1) << "pose " << c;
    for (int a = 0; a < n; ++a) {
      ASSERT_TRUE(checker.check(target, IkMode::Pose, found[static_cast<std::size_t>(a)], "distinct " + std::to_string(a)));
      for (int b = 0; b < a; ++b) {
        EXPECT_GT((found[static_cast<std::size_t>(a)].q - found[static_cast<std::size_t>(b)].q).cwiseAbs().maxCoeff(), 1e-3);
      }
    }
    // The attempt counts grow along the list.
    for (int a = 1; a < n; ++a) EXPECT_GT(found[static_cast<std::size_t>(a)].attempts, found[static_cast<std::size_t>(a - 1)].attempts);
    at_least_four += n >= 4 ? 1 : 0;
  }
  // Generic poses have 8 branches; most show at least four of them (shoulder, elbow, wrist).
  EXPECT_GE(at_least_four, 0.9 * count);
}

TEST(Ik, BeyondReachIsNotReachedAfterOneAttempt) {
  for (const std::string& name : ftforce::robots::names()) {
    const Chain chain = ftforce::robots::by_name(name);
    IkSolver ik(chain, attempts_only(IkMode::Pose, 1000));
    ASSERT_GT(ik.reach(), 0.1) << name;
    ASSERT_LT(ik.reach(), 3.0) << name;
    Checker checker(chain);
    for (const double scale : {1.01, 2.0, 1e3}) {
      Transform target = Transform::Identity();
      target.translation() = Eigen::Vector3d(1.0, 0.5, 0.2).normalized() * ik.reach() * scale;
      IkResult r;
      EXPECT_EQ(ik.solve(target, r), IkStatus::NotReached) << name;
      EXPECT_TRUE(r.beyond_reach) << name;
      EXPECT_EQ(r.attempts, 1) << name;
      EXPECT_LE(r.iterations, ik.options().max_iterations) << name;
      checker.check(target, IkMode::Pose, r, name + " beyond reach");
      EXPECT_GT(r.position_error, ik.reach() * (scale - 1.0) * 0.99) << name;
    }
  }
}

TEST(Ik, ReachBoundHoldsForEveryRandomPose) {
  auto rng = ftforce::test::make_rng("Ik.ReachBound");
  for (const std::string& name : ftforce::robots::names()) {
    const Chain chain = ftforce::robots::by_name(name);
    const IkSolver ik(chain, attempts_only());
    ftforce::Kinematics fk;
    for (int c = 0; c < ftforce::test::cases(1000); ++c) {
      ftforce::forward_kinematics(chain, ftforce::test::random_pose(chain, rng), fk);
      const Eigen::Vector3d origin = fk.motion[0].translation();
      ASSERT_LE((fk.tool.translation() - origin).norm(), ik.reach()) << name;
    }
  }
}

TEST(Ik, UnreachableOrientationReportsTheBestErrors) {
  // The planar arm's tool z axis is the base z axis at every q: a tilted target is out.
  const Chain chain = ftforce::robots::planar3();
  IkSolver ik(chain, attempts_only(IkMode::Pose, 20));
  Checker checker(chain);
  Eigen::VectorXd q(3);
  q << 0.3, 0.4, -0.2;
  Transform target = ftforce::tool_pose(chain, q);
  target.linear() = target.linear() * Eigen::AngleAxisd(0.2, Eigen::Vector3d::UnitX()).toRotationMatrix();
  IkResult r;
  EXPECT_EQ(ik.solve(target, r), IkStatus::NotReached);
  EXPECT_FALSE(r.beyond_reach);
  EXPECT_TRUE(r.budget_spent);
  EXPECT_EQ(r.attempts, 20);
  checker.check(target, IkMode::Pose, r, "tilted");
  EXPECT_NEAR(r.orientation_error, 0.2, 1e-6);  // the tilt cannot be undone, the rest can
  EXPECT_LT(r.position_error, 1e-6);
  // Position only: the same target is reached.
  IkSolver position(chain, attempts_only(IkMode::Position, 20));
  EXPECT_EQ(position.solve(target, r), IkStatus::Ok);
  checker.check(target, IkMode::Position, r, "tilted, position only");
}

TEST(Ik, ATimeBudgetEndsAHopelessSolveOnEitherClock) {
  // The planar arm cannot tilt its tool: only the budget ends the restarts.
  const Chain chain = ftforce::robots::planar3();
  Transform target = ftforce::tool_pose(chain, Eigen::Vector3d(0.3, 0.4, -0.2));
  target.linear() = target.linear() * Eigen::AngleAxisd(0.2, Eigen::Vector3d::UnitX()).toRotationMatrix();
  for (const ftforce::IkClock clock : {ftforce::IkClock::Wall, ftforce::IkClock::Cpu}) {
    IkOptions o;
    o.time_budget = 0.002;
    o.clock = clock;
    IkSolver ik(chain, o);
    IkResult r;
    EXPECT_EQ(ik.solve(target, r), IkStatus::NotReached);
    EXPECT_TRUE(r.budget_spent);
    EXPECT_FALSE(r.beyond_reach);
    EXPECT_GT(r.attempts, 1);
  }
}

TEST(Ik, SameInputsSameBitsAndBudgetedOkEqualsAttemptsOnly) {
  auto rng = ftforce::test::make_rng("Ik.Determinism");
  const Chain chain = ftforce::robots::panda();
  IkOptions attempts = attempts_only();
  IkOptions timed = attempts;
  timed.time_budget = 10.0;  // generous: every answer is found before it runs out
  timed.max_attempts = 0;
  IkSolver a(chain, attempts), b(chain, attempts), c(chain, timed);
  IkOptions other_seed = attempts;
  other_seed.seed = 99;
  IkSolver d(chain, other_seed);
  int restarted = 0, differs = 0;
  const int count = ftforce::test::cases(300);
  for (int k = 0; k < count; ++k) {
    const Transform target = ftforce::tool_pose(chain, ftforce::test::random_pose(chain, rng));
    IkResult ra, rb, rc, ra2, rd;
    a.solve(target, ra);
    b.solve(target, rb);
    c.solve(target, rc);
    a.solve(target, ra2);  // the same solver again: nothing carries over
    d.solve(target, rd);
    ASSERT_EQ(ra.status, IkStatus::Ok);
    for (const IkResult* other : {&rb, &rc, &ra2}) {
      ASSERT_EQ(other->status, ra.status);
      ASSERT_EQ(other->q, ra.q) << "attempt " << ra.attempts;
      ASSERT_EQ(other->attempts, ra.attempts);
      ASSERT_EQ(other->iterations, ra.iterations);
      ASSERT_EQ(other->position_error, ra.position_error);
    }
    if (ra.attempts > 1) {
      ++restarted;
      differs += rd.q != ra.q ? 1 : 0;  // another seed, other restarts
    }
  }
  EXPECT_GT(restarted, count / 30);  // about 1 in 13 poses needs a restart (7 of 30, 23 of 300)
  EXPECT_GT(differs, restarted / 2);
}

TEST(Ik, BadInputsAreInvalidNeverAClaim) {
  const Chain chain = ftforce::robots::ur5e();
  IkSolver ik(chain, attempts_only());
  const Transform good = ftforce::tool_pose(chain, Eigen::VectorXd::Constant(6, 0.3));
  IkResult r;
  const auto invalid = [&](IkStatus s) {
    EXPECT_EQ(s, IkStatus::InvalidInput);
    EXPECT_EQ(r.status, IkStatus::InvalidInput);
    EXPECT_EQ(r.attempts, 0);
  };
  Transform nan = good;
  nan.translation().x() = NAN;
  invalid(ik.solve(nan, r));
  Transform scaled = good;
  scaled.linear() *= 1.01;
  invalid(ik.solve(scaled, r));
  Transform mirrored = good;
  mirrored.linear().col(2) *= -1.0;
  invalid(ik.solve(mirrored, r));
  invalid(ik.solve(good, Eigen::VectorXd::Zero(5), r));
  invalid(ik.solve(good, Eigen::VectorXd::Constant(6, INFINITY), r));
  invalid(ik.solve(good, Eigen::VectorXd::Zero(6), FaultSet{6}, r));   // no joint 7
  invalid(ik.solve(good, Eigen::VectorXd::Zero(6), FaultSet{42}, r));  // beyond kMaxDof
  invalid(ik.solve(good, Eigen::VectorXd::Constant(6, 7.0), FaultSet{0}, r));  // held beyond its limit
  // Position mode ignores the rotation, so a scaled one is no error there.
  IkSolver position(chain, attempts_only(IkMode::Position));
  EXPECT_EQ(position.solve(scaled, r), IkStatus::Ok);
  // A seed outside the limits is only a starting point: clamped, no error.
  EXPECT_EQ(ik.solve(good, Eigen::VectorXd::Constant(6, 100.0), r), IkStatus::Ok);

  const auto throws = [&](IkOptions o, const std::string& field) {
    try {
      IkSolver bad(chain, o);
      ADD_FAILURE() << "no error for " << field;
    } catch (const std::invalid_argument& error) {
      EXPECT_NE(std::string(error.what()).find(field), std::string::npos) << error.what();
    }
  };
  IkOptions o;
  o.position_tolerance = 0.0;
  throws(o, "position_tolerance");
  o = {};
  o.orientation_tolerance = NAN;
  throws(o, "orientation_tolerance");
  o = {};
  o.time_budget = -1.0;
  throws(o, "time_budget");
  o = {};
  o.time_budget = 0.0;
  throws(o, "max_attempts");
  o = {};
  o.max_attempts = -2;
  throws(o, "max_attempts");
  o = {};
  o.max_iterations = 0;
  throws(o, "max_iterations");
  o = {};
  o.time_budget = 1e300;  // its deadline would overflow the clock
  throws(o, "time_budget");
}

TEST(Ik, SolveNeverTouchesTheHeap) {
  auto rng = ftforce::test::make_rng("Ik.Heap");
  std::vector<std::unique_ptr<IkSolver>> solvers;
  std::vector<std::vector<Transform>> targets;
  std::vector<std::vector<Eigen::VectorXd>> seeds;
  IkOptions timed;  // a time budget, so the clock is read too
  timed.time_budget = 0.001;
  timed.position_tolerance = timed.orientation_tolerance = 1e-10;
  for (const std::string& name : ftforce::robots::names()) {
    for (const IkMode mode : {IkMode::Pose, IkMode::Position}) {
      IkOptions o = mode == IkMode::Pose ? timed : attempts_only(mode, 50);
      o.mode = mode;
      if (name == "panda") o.clock = ftforce::IkClock::Cpu;  // the other clock too
      solvers.push_back(std::make_unique<IkSolver>(ftforce::robots::by_name(name), o));
      const Chain& chain = solvers.back()->chain();
      targets.emplace_back();
      seeds.emplace_back();
      for (int c = 0; c < 200; ++c) {
        Transform t = ftforce::tool_pose(chain, ftforce::test::random_pose(chain, rng));
        if (c % 50 == 7) t.translation() *= 10.0;  // beyond reach
        if (c % 50 == 9) t.translation().x() = NAN;  // invalid
        targets.back().push_back(t);
        seeds.back().push_back(ftforce::test::random_pose(chain, rng));
      }
    }
  }
  auto results = std::make_unique<std::array<IkResult, 8>>();
  std::array<int, 3> statuses{};  // by status + 1

  ftforce::heap::calls = 0;
  ftforce::heap::counting = true;
  {
    int* volatile p = new int(7);
    delete p;
  }
  ftforce::heap::counting = false;
  ASSERT_GE(ftforce::heap::calls.load(), 1);  // the counter sees ordinary allocations

  ftforce::heap::calls = 0;
  ftforce::heap::counting = true;
  for (std::size_t s = 0; s < solvers.size(); ++s) {
    for (std::size_t c = 0; c < targets[s].size(); ++c) {
      IkResult& r = (*results)[0];
      IkStatus status;
      if (c % 3 == 0) {
        status = solvers[s]->solve(targets[s][c], r);
      } else if (c % 3 == 1) {
        status = solvers[s]->solve(targets[s][c], seeds[s][c], FaultSet{0}, r);
      } else {
        const int n = solvers[s]->solve_distinct(targets[s][c], seeds[s][c], FaultSet{}, std::span(*results).first(2));
        status = n < 0 ? IkStatus::InvalidInput : n == 0 ? IkStatus::NotReached : IkStatus::Ok;
      }
      ++statuses[static_cast<std::size_t>(static_cast<int>(status) + 1)];
    }
  }
  ftforce::heap::counting = false;
  EXPECT_EQ(ftforce::heap::calls.load(), 0) << "heap calls in IkSolver::solve";
  EXPECT_GT(statuses[1], 1000);  // ok
  EXPECT_GT(statuses[2], 20);    // not reached
  EXPECT_GT(statuses[0], 20);    // invalid
}

}  // namespace
