// test_optimize.cpp — the configuration search (ftforce/optimize.hpp) against an independent
// dense scan of the self-motion (one joint on a fine grid, the rest by IK from many seeds,
// every answer solved by a Solver of its own in the test), the IK branches of a 6-joint arm
// (many restarts), the `faults` path at the chosen q (library and CLI), and bad inputs.
// Room: optimize's tests. Random poses are seeded and scale with FTFORCE_CASES_SCALE.
#include "ftforce/analysis.hpp"
#include "ftforce/ik.hpp"
#include "ftforce/kinematics.hpp"
#include "ftforce/optimize.hpp"
#include "ftforce/scenario.hpp"
#include "ftforce/solver.hpp"

#include "support/cli.hpp"
#include "support/random.hpp"

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <Eigen/Geometry>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <limits>
#include <numbers>
#include <string>
#include <vector>

namespace ftforce {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

std::string number(double v) {
  char text[40];
  std::snprintf(text, sizeof text, "%.17g", v);
  return text;
}

std::string list(const Eigen::VectorXd& v) {
  std::string out = "[";
  for (int i = 0; i < v.size(); ++i) out += (i > 0 ? ", " : "") + number(v[i]);
  return out + "]";
}

// A 6-D wrench held with every joint (panda_wrench.yaml's numbers, the weights), q in rad.
std::string wrench_scenario(const std::string& robot, const Eigen::VectorXd& q) {
  return "robot: " + robot + "\nangle_unit: rad\nq: " + list(q) +
         "\ntask: {frame: tool, components: [fx, fy, fz, mx, my, mz], joints: all, weights: [1, 1, 1, 10, 10, 10]}\n"
         "manipulator: {force: [10, -5, 20, 1.0, -0.5, 0.3]}\n"
         "human: {force: [3, 0, 5, 0.2, 0, 0], limit: {min: [-10, -10, -15, -2, -2, -1], max: [10, 10, 15, 2, 2, 1]}}\n"
         "faults: all\nstrategies: [robot_first, optimal]\n";
}

// A UR5e pushing (ur5e_push_line.yaml's task without the tool), q in rad.
std::string push_scenario(const Eigen::VectorXd& q) {
  return "robot: ur5e\nangle_unit: rad\nq: " + list(q) +
         "\ntask: {frame: base, components: [fx, fy, fz], joints: all}\n"
         "manipulator: {force: [-10, 0, -30]}\nhuman: {force: [-5, 0, -5], limit: [8, 8, 8]}\n"
         "faults: all\nstrategies: [optimal]\n";
}

// The test's own reading of the measures: every fault set by `strategy` with a fresh cold
// Solver; over_torque_limit counts its jump at the fault, no answer is +inf.
struct Worst {
  double final_jump = 0.0;
  double at_fault = 0.0;
  Eigen::VectorXd final_q, at_fault_q;  // where the scan found them (for a failure's message)
};
Worst worst_of(const Scenario& s, const Eigen::VectorXd& q, Strategy strategy) {
  Solver solver(s.chain, s.task, s.options);
  Cooperation state = s.state;
  state.q = q;
  if (solver.set_state(state) < Status::Ok) return {kInf, kInf, {}, {}};
  Worst worst;
  Result r;
  for (const FaultSet& f : s.faults) {
    const Status status = solver.solve(f, strategy, r);
    const double v = status < Status::Ok ? kInf : status == Status::OverTorqueLimit ? r.jump_at_fault_norm : r.final_jump_norm;
    worst.final_jump = std::max(worst.final_jump, v);
    worst.at_fault = std::max(worst.at_fault, status < Status::Ok ? kInf : r.jump_at_fault_norm);
  }
  return worst;
}
double worst_final_jump(const Scenario& s, const Eigen::VectorXd& q, Strategy strategy) {
  return worst_of(s, q, strategy).final_jump;
}

// The best of each measure over a dense scan: joint `joint` on `grid` values over its range,
// the others by IK (solve_distinct from q and restarts), every answer evaluated.
Worst dense_scan(const Scenario& s, const Transform& target, int joint, int grid, Strategy strategy) {
  IkOptions o;
  o.time_budget = 0.0;
  o.max_attempts = 40;
  o.seed = 977;  // not the search's stream
  IkSolver ik(s.chain, o);
  const Joint& j = s.chain.joint(joint);
  std::vector<IkResult> found(16);
  Worst best{kInf, kInf, {}, {}};
  for (int g = 0; g < grid; ++g) {
    Eigen::VectorXd seed = s.state.q;
    seed[joint] = j.q_min + (j.q_max - j.q_min) * g / (grid - 1);
    const int k = ik.solve_distinct(target, seed, FaultSet{joint}, found, 1e-3);
    for (int i = 0; i < k; ++i) {
      const Worst w = worst_of(s, found[static_cast<std::size_t>(i)].q, strategy);
      if (w.final_jump < best.final_jump) best.final_jump = w.final_jump, best.final_q = found[static_cast<std::size_t>(i)].q;
      if (w.at_fault < best.at_fault) best.at_fault = w.at_fault, best.at_fault_q = found[static_cast<std::size_t>(i)].q;
    }
  }
  return best;
}

void expect_reaches(const Scenario& s, const optimize::Outcome& o, const Eigen::VectorXd& q) {
  const Transform at = tool_pose(s.chain, q);
  EXPECT_LE((at.translation() - o.target.translation()).norm(), 1e-9);
  if (o.mode == IkMode::Pose) {
    EXPECT_LE(Eigen::AngleAxisd(at.linear().transpose() * o.target.linear()).angle(), 1e-9);
  }
  for (int i = 0; i < s.chain.dof(); ++i) {
    EXPECT_GE(q[i], s.chain.joint(i).q_min) << "joint " << i + 1;
    EXPECT_LE(q[i], s.chain.joint(i).q_max) << "joint " << i + 1;
  }
}

// What `ftforce faults` computes at q (analysis::run + rank_faults on the scenario with q).
optimize::Measures faults_path(const Scenario& s, const JointVector& q, Strategy strategy) {
  Scenario at = s;
  at.state.q = q;
  report::Report r = analysis::run(at);
  analysis::rank_faults(r);
  return optimize::measures(r, strategy);
}

void expect_not_worse(double chosen, double scan) {
  EXPECT_LE(chosen, scan + 1e-3 * scan + 1e-9) << "chosen " << number(chosen) << ", the scan's best " << number(scan);
}

TEST(Optimize, NeverWorseThanADenseScanOfTheSelfMotionOnRandomPandaAndIiwaPoses) {
  SCOPED_TRACE(test::describe_seed(8));
  test::Rng rng = test::make_rng("optimize.self_motion");
  int nonzero = 0;
  // Beside the random poses, panda_optimize.yaml's configuration, whose self-motion keeps a
  // final jump of about 20 (docs/analysis.md): at the sanitizer run's scale (one random pose
  // per robot) the final-jump comparison would otherwise rest on chance poses.
  const Eigen::VectorXd example = (Eigen::VectorXd(7) << 0, -30, 0, -130, 0, 110, 45).finished() * (std::numbers::pi / 180.0);
  for (const std::string robot : {"panda", "iiwa14"}) {
    const int count = test::cases(8) + (robot == "panda" ? 1 : 0);
    for (int c = 0; c < count; ++c) {
      const Chain chain = load_scenario_string(wrench_scenario(robot, Eigen::VectorXd::Zero(7)), "c.yaml", ".").chain;
      const bool fixed = robot == "panda" && c == count - 1;
      const Eigen::VectorXd q = fixed ? example : test::random_pose(chain, rng);
      const Scenario s = load_scenario_string(wrench_scenario(robot, q), "random.yaml", ".");
      SCOPED_TRACE(robot + " q = " + list(q));
      // robot_first: its answers over the torque limits count as no recovery, so jumps remain.
      optimize::Options options;
      options.strategy = Strategy::RobotFirst;
      const optimize::Outcome o = optimize::search(s, options);
      options.objective = optimize::Objective::WorstJumpAtFault;
      const optimize::Outcome at_fault = optimize::search(s, options);
      ASSERT_EQ(o.redundancy, 1);
      ASSERT_GE(o.parameter_joint, 0);
      expect_reaches(s, o, o.chosen.q);
      expect_reaches(s, at_fault, at_fault.chosen.q);
      // The scan holds a joint the search does not use as its parameter, on a grid 8 times finer.
      const int scan_joint = o.parameter_joint == 0 ? 2 : 0;
      const Worst scan = dense_scan(s, o.target, scan_joint, 400, Strategy::RobotFirst);
      expect_not_worse(o.chosen.measures.worst_final_jump, scan.final_jump);
      if (o.chosen.measures.worst_final_jump > scan.final_jump * (1 + 1e-3) + 1e-9) {
        ADD_FAILURE() << "the scan's best final jump at " << list(scan.final_q);
      }
      expect_not_worse(at_fault.chosen.measures.worst_jump_at_fault, scan.at_fault);
      if (at_fault.chosen.measures.worst_jump_at_fault > scan.at_fault * (1 + 1e-3) + 1e-9) {
        ADD_FAILURE() << "the scan's best jump at the fault at " << list(scan.at_fault_q);
      }
      for (const optimize::Outcome* x : {&o, &at_fault}) {
        const double given = x->given.measures.value(x->objective);
        EXPECT_LE(x->chosen.measures.value(x->objective), given + 1e-9 * (1 + given));
        const Worst mine = worst_of(s, x->chosen.q, Strategy::RobotFirst);
        EXPECT_EQ(x->chosen.measures.worst_final_jump, mine.final_jump);
        EXPECT_EQ(x->chosen.measures.worst_jump_at_fault, mine.at_fault);
        const optimize::Measures path = faults_path(s, x->chosen.q, Strategy::RobotFirst);
        EXPECT_EQ(path.worst_final_jump, x->chosen.measures.worst_final_jump);
        EXPECT_EQ(path.worst_jump_at_fault, x->chosen.measures.worst_jump_at_fault);
        EXPECT_EQ(path.mean_final_jump, x->chosen.measures.mean_final_jump);
      }
      nonzero += scan.final_jump > 1e-6 ? 1 : 0;
    }
  }
  // The comparison means something only where some configuration leaves a jump.
  EXPECT_GT(nonzero, 0);
}

TEST(Optimize, FindsTheBestOfTheUr5esBranches) {
  SCOPED_TRACE(test::describe_seed(6));
  test::Rng rng = test::make_rng("optimize.branches");
  const Chain chain = load_scenario_string(push_scenario(Eigen::VectorXd::Zero(6)), "c.yaml", ".").chain;
  for (int c = 0; c < test::cases(6); ++c) {
    const Eigen::VectorXd q = test::random_pose(chain, rng);
    const Scenario s = load_scenario_string(push_scenario(q), "random.yaml", ".");
    SCOPED_TRACE("ur5e q = " + list(q));
    const optimize::Outcome o = optimize::search(s);
    EXPECT_EQ(o.redundancy, 0);
    EXPECT_EQ(o.parameter_joint, -1);
    expect_reaches(s, o, o.chosen.q);
    // The scan: 3000 seeded restarts, every answer.
    IkOptions opts;
    opts.time_budget = 0.0;
    opts.max_attempts = 3000;
    opts.seed = 4242;
    IkSolver ik(s.chain, opts);
    std::vector<IkResult> found(512);
    const int k = ik.solve_distinct(o.target, q, FaultSet{}, found, 1e-3);
    ASSERT_GT(k, 0);
    double scan = kInf;
    for (int i = 0; i < k; ++i) scan = std::min(scan, worst_final_jump(s, found[static_cast<std::size_t>(i)].q, Strategy::Optimal));
    expect_not_worse(o.chosen.measures.worst_final_jump, scan);
    // Every branch reported reaches the pose, and the chosen one is among them.
    ASSERT_FALSE(o.branches.empty());
    for (const optimize::Sample& b : o.branches) expect_reaches(s, o, b.q);
    EXPECT_EQ(o.branches[static_cast<std::size_t>(o.chosen_branch)].q, o.chosen.q);
    EXPECT_EQ(faults_path(s, o.chosen.q, Strategy::Optimal).worst_final_jump, o.chosen.measures.worst_final_jump);
  }
}

TEST(Optimize, EveryObjectiveAndStrategyIsTheFaultsDocumentsAndDeterministic) {
  Eigen::VectorXd q(7);
  q << 0, -30, 0, -130, 0, 110, 45;
  q *= std::numbers::pi / 180.0;
  const Scenario s = load_scenario_string(wrench_scenario("panda", q), "panda.yaml", ".");
  for (optimize::Objective objective : {optimize::Objective::WorstFinalJump, optimize::Objective::WorstJumpAtFault,
                                        optimize::Objective::MeanFinalJump}) {
    for (Strategy strategy : {Strategy::Optimal, Strategy::RobotFirst}) {
      SCOPED_TRACE(std::string(optimize::to_string(objective)) + " " + to_string(strategy));
      optimize::Options options;
      options.objective = objective;
      options.strategy = strategy;
      const optimize::Outcome o = optimize::search(s, options);
      const optimize::Measures m = optimize::measures(o.faults, strategy);
      EXPECT_EQ(m.value(objective), o.chosen.measures.value(objective));
      EXPECT_EQ(m.other(objective), o.chosen.measures.other(objective));
      const double given = o.given.measures.value(objective), chosen = o.chosen.measures.value(objective);
      EXPECT_LE(chosen, given + 1e-9 * (1 + given));
      // The least over every configuration the search saw, and within the range it reports.
      for (const optimize::Sample& x : o.samples) {
        EXPECT_GE(x.measures.value(objective), o.chosen.measures.value(objective) - 1e-9 * (1 + o.chosen.measures.value(objective)));
      }
      EXPECT_NEAR(o.objective_min, chosen, 1e-9 * (1 + chosen));  // the least seen, ties within the tolerance
      EXPECT_GE(o.objective_max, o.given.measures.value(objective));
      EXPECT_EQ(optimize::to_json(o, s), optimize::to_json(optimize::search(s, options), s));
      const nlohmann::json doc = nlohmann::json::parse(optimize::to_json(o, s));
      EXPECT_EQ(doc["objective"], optimize::to_string(objective));
      EXPECT_EQ(doc["chosen"]["objective"].get<double>(), o.chosen.measures.value(objective));
      EXPECT_EQ(doc["search"]["samples"].get<int>() + doc["search"]["refinements"].get<int>(),
                static_cast<int>(o.samples.size()));
      EXPECT_EQ(doc["faults"], nlohmann::json::parse(report::to_json(o.faults)));
    }
  }
}

TEST(Optimize, OverTheTorqueLimitCountsAsNoRecoveryAndNoAnswerAsInfinite) {
  report::Report r;
  auto fault = [](Strategy strategy, Status status, double final_jump, double at_fault) {
    report::FaultReport f;
    Result x;
    x.strategy = strategy;
    x.status = status;
    x.final_jump_norm = final_jump;
    x.jump_at_fault_norm = at_fault;
    f.results.push_back(x);
    return f;
  };
  r.faults = {fault(Strategy::RobotFirst, Status::OverTorqueLimit, 0.0, 5.0), fault(Strategy::RobotFirst, Status::Ok, 0.0, 7.0),
              fault(Strategy::RobotFirst, Status::Degraded, 1.0, 2.0)};
  optimize::Measures m = optimize::measures(r, Strategy::RobotFirst);
  EXPECT_EQ(m.worst_final_jump, 5.0);
  EXPECT_EQ(m.worst_jump_at_fault, 7.0);
  EXPECT_EQ(m.mean_final_jump, 2.0);
  r.faults.push_back(fault(Strategy::RobotFirst, Status::InvalidInput, 0.0, 0.0));
  m = optimize::measures(r, Strategy::RobotFirst);
  EXPECT_EQ(m.worst_final_jump, kInf);
  EXPECT_THROW((void)optimize::measures(r, Strategy::Optimal), std::invalid_argument);
}

TEST(Optimize, APositionOnlyPoseAndHeldJointsAreKept) {
  // The Panda's TCP position alone (4 free directions), joint 7 held at its q_seed value.
  const std::string yaml =
      "robot: panda\nangle_unit: deg\npose: {position: [0.45, 0.1, 0.5], keep: [7]}\nq_seed: [0, -30, 0, -130, 0, 110, 45]\n"
      "task: {frame: base, components: [fx, fy, fz], joints: all}\n"
      "manipulator: {force: [0, 0, -30]}\nhuman: {force: [0, 0, -10], limit: [12, 12, 12]}\nfaults: all\n";
  const Scenario s = load_scenario_string(yaml, "position.yaml", ".");
  const optimize::Outcome o = optimize::search(s);
  EXPECT_EQ(o.mode, IkMode::Position);
  EXPECT_EQ(o.redundancy, 3);
  EXPECT_TRUE(o.held.contains(6));
  expect_reaches(s, o, o.chosen.q);
  EXPECT_EQ(o.chosen.q[6], s.state.q[6]);
  EXPECT_NE(o.parameter_joint, 6);
  EXPECT_LE(o.chosen.measures.worst_final_jump, o.given.measures.worst_final_jump);
}

TEST(Optimize, RefusesWhatItCannotSearch) {
  Eigen::VectorXd q = Eigen::VectorXd::Zero(6);
  q[1] = -1.5;
  std::string torque = push_scenario(q);
  const std::string force = "manipulator: {force: [-10, 0, -30]}";
  torque.replace(torque.find(force), force.size(), "manipulator: {torque: [1, 2, 3, 4, 5, 6]}");
  const Scenario by_torque = load_scenario_string(torque, "torque.yaml", ".");
  EXPECT_THROW((void)optimize::search(by_torque), std::invalid_argument);
  const Scenario s = load_scenario_string(push_scenario(q), "push.yaml", ".");
  optimize::Options options;
  options.strategy = Strategy::HumanFirst;  // not in the scenario's strategies: added to the document
  const optimize::Outcome o = optimize::search(s, options);
  EXPECT_EQ(optimize::measures(o.faults, Strategy::HumanFirst).worst_final_jump, o.chosen.measures.worst_final_jump);
  options = {};
  options.grid = 1;
  EXPECT_THROW((void)optimize::search(s, options), std::invalid_argument);
  EXPECT_THROW((void)optimize::parse_objective("worst"), std::invalid_argument);
}

// ---- the command ----------------------------------------------------------------------------------

std::filesystem::path write(const std::filesystem::path& dir, const std::string& name, const std::string& text) {
  const std::filesystem::path path = dir / name;
  std::ofstream(path) << text;
  return path;
}

TEST(OptimizeCli, TheChosenObjectiveIsWhatFaultsPrintsAtTheChosenQ) {
  const std::filesystem::path dir = test::scratch_dir("optimize_cli");
  Eigen::VectorXd q(7);
  q << 0, -30, 0, -130, 0, 110, 45;
  q *= std::numbers::pi / 180.0;
  const std::filesystem::path scenario = write(dir, "panda.yaml", wrench_scenario("panda", q));
  const test::CliRun run = test::run_cli({"optimize", scenario.string(), "--format", "json"});
  ASSERT_EQ(run.status, 0) << run.err;
  const nlohmann::json doc = nlohmann::json::parse(run.out);
  for (const char* key : {"objective", "given", "chosen", "faults", "search"}) EXPECT_TRUE(doc.contains(key)) << key;
  EXPECT_EQ(doc["objective"], "worst_final_jump");
  EXPECT_LT(doc["chosen"]["objective"].get<double>(), doc["given"]["objective"].get<double>());
  EXPECT_GE(doc["chosen"]["branch"].get<int>(), 1);
  EXPECT_GT(doc["search"]["samples"].get<int>(), 1);
  // `ftforce faults` at the chosen q (rad, written at full precision) prints the same objective.
  Eigen::VectorXd chosen(7);
  for (int i = 0; i < 7; ++i) chosen[i] = doc["chosen"]["q"][static_cast<std::size_t>(i)].get<double>();
  const std::filesystem::path at = write(dir, "chosen.yaml", wrench_scenario("panda", chosen));
  const test::CliRun faults = test::run_cli({"faults", at.string(), "--format", "json"});
  ASSERT_EQ(faults.status, 0) << faults.err;
  const nlohmann::json f = nlohmann::json::parse(faults.out);
  double worst = 0.0;
  for (const auto& entry : f["faults"]) {
    const auto& r = entry["strategies"]["optimal"];
    const double v = r["status"] == "over_torque_limit" ? entry["jump_at_fault_norm"].get<double>()
                                                         : r["final_jump_norm"].get<double>();
    worst = std::max(worst, v);
  }
  EXPECT_NEAR(worst, doc["chosen"]["objective"].get<double>(), 1e-9 * (1 + worst));
  EXPECT_EQ(f["summary"], doc["faults"]["summary"]);
  // Table and CSV carry the same choice; --output writes the file, nothing on stdout.
  const test::CliRun csv = test::run_cli({"optimize", scenario.string(), "--format", "csv"});
  ASSERT_EQ(csv.status, 0) << csv.err;
  EXPECT_EQ(csv.out.rfind("configuration,branch,objective,worst_final_jump,worst_jump_at_fault,mean_final_jump,q1,", 0), 0u);
  EXPECT_NE(csv.out.find("\nchosen," + std::to_string(doc["chosen"]["branch"].get<int>()) + ","), std::string::npos);
  const std::filesystem::path out = dir / "out.json";
  const test::CliRun to_file = test::run_cli({"optimize", scenario.string(), "--format", "json", "--output", out.string()});
  EXPECT_EQ(to_file.status, 0);
  EXPECT_EQ(to_file.out, "");
  EXPECT_EQ(test::read_file(out), run.out);
  std::filesystem::remove_all(dir);
}

TEST(OptimizeCli, BadInputsAreOneLineErrorsWithExitTwo) {
  const std::filesystem::path dir = test::scratch_dir("optimize_bad");
  const std::string task =
      "task: {frame: base, components: [fx, fy, fz], joints: all}\n"
      "manipulator: {force: [0, 0, -30]}\nhuman: {force: [0, 0, -10], limit: [12, 12, 12]}\nfaults: all\n";
  const std::filesystem::path far =
      write(dir, "far.yaml", "robot: panda\nangle_unit: rad\npose: {position: [3, 0, 0.5]}\n" + task);
  const std::filesystem::path keep =
      write(dir, "keep.yaml", "robot: panda\nangle_unit: rad\npose: {position: [0.4, 0, 0.5], keep: [elbow]}\n" + task);
  const std::filesystem::path torque = write(
      dir, "torque.yaml",
      "robot: panda\nangle_unit: rad\nq: [0, -0.5, 0, -2, 0, 1.6, 0.8]\ntask: {frame: base, components: [fx, fy, fz], joints: all}\n"
      "manipulator: {torque: [1, 1, 1, 1, 1, 1, 1]}\nhuman: {force: [0, 0, -10], limit: none}\nfaults: all\n");
  const std::filesystem::path good = write(
      dir, "good.yaml", "robot: panda\nangle_unit: rad\nq: [0, -0.5, 0, -2, 0, 1.6, 0.8]\n" + task);
  struct Case {
    std::vector<std::string> args;
    std::string says;
  };
  const std::vector<Case> cases = {
      {{"optimize", far.string()}, "beyond the arm's reach"},
      {{"optimize", keep.string()}, "pose.keep[0]"},
      {{"optimize", torque.string()}, "optimize needs manipulator.force"},
      {{"optimize", good.string(), "--objective", "least"}, "--objective"},
      {{"optimize", good.string(), "--strategy", "best"}, "--strategy"},
      {{"optimize", good.string(), "--up-to", "0"}, "--up-to"},
      {{"optimize", good.string(), "--format", "xml"}, "--format"},
      {{"optimize", (dir / "missing.yaml").string()}, "missing.yaml"},
  };
  for (const Case& c : cases) {
    SCOPED_TRACE(c.args.back());
    const test::CliRun run = test::run_cli(c.args);
    EXPECT_EQ(run.status, 2);
    EXPECT_EQ(run.out, "");
    EXPECT_EQ(run.err.rfind("ftforce: error: ", 0), 0u) << run.err;
    EXPECT_EQ(std::count(run.err.begin(), run.err.end(), '\n'), 1) << run.err;
    EXPECT_NE(run.err.find(c.says), std::string::npos) << run.err;
  }
  std::filesystem::remove_all(dir);
}

}  // namespace
}  // namespace ftforce
