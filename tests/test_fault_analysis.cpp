// tests/test_fault_analysis.cpp — fault analysis (include/ftforce/analysis.hpp, `ftforce faults`,
// `ftforce sweep`): weighted jump norms and the weighted optimum against brute force, the
// fault sets {up_to: K}, the ranking and summary against plain loops, `faults` against
// `solve`, `sweep` against the fault table at each pose, byte-identical output for every
// thread count, bad sweep inputs, Ctrl-C, and partial failures (exit 3).
// (Named to sort after test_bvls.cpp: the test files link in glob order, and the first
// object's copy of Eigen's inline allocation functions wins; test_bvls.cpp's carries the
// EIGEN_RUNTIME_NO_MALLOC guard that BvlsRealTime.EigenRuntimeNoMallocGuard checks. As
// test_analysis.cpp it came first and that test failed.)
#include "support/brute_force.hpp"
#include "support/cli.hpp"
#include "support/cooperation.hpp"
#include "support/random.hpp"
#include "support/scenarios.hpp"

#include "ftforce/analysis.hpp"
#include "ftforce/report.hpp"
#include "ftforce/robots.hpp"
#include "ftforce/scenario.hpp"

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <string>
#include <thread>
#include <vector>

namespace ftforce {
namespace {

namespace fs = std::filesystem;
using Json = nlohmann::json;

const std::string kExamples = std::string(FTFORCE_SOURCE_DIR) + "/examples/scenarios";

const std::string& kCase2 = test::kCase2Yaml;

Scenario parse(const std::string& yaml) { return load_scenario_string(yaml, "case.yaml", kExamples); }

// `count` poses sampled within the chain's joint ranges (seed `seed`), in library units both ways.
analysis::PoseSource sampled_poses(const Chain& chain, std::uint64_t seed, std::size_t count) {
  std::vector<double> lo, hi;
  analysis::sample_ranges(chain, lo, hi);
  analysis::PoseSource poses;
  poses.count = count;
  poses.fill = [lo, hi, seed](std::size_t index, JointVector& q, JointVector& q_out) {
    q = analysis::sample_pose(lo, hi, seed, index);
    q_out = q;
  };
  return poses;
}

// A sweep's outcome at one pose against the fault table run there on its own, number for number.
void expect_outcome_is(const analysis::PoseOutcome& p, const report::Report& r, std::size_t strategies) {
  ASSERT_EQ(p.status, r.status) << "pose " << p.index;
  for (std::size_t f = 0; f < r.faults.size(); ++f) {
    EXPECT_EQ(p.jump_at_fault_norm[f], r.faults[f].results[0].jump_at_fault_norm) << "pose " << p.index;
    for (std::size_t k = 0; k < strategies; ++k) {
      EXPECT_EQ(p.statuses[f * strategies + k], r.faults[f].results[k].status) << "pose " << p.index;
      EXPECT_EQ(p.final_jump_norm[f * strategies + k], r.faults[f].results[k].final_jump_norm) << "pose " << p.index;
    }
  }
}

fs::path write(const fs::path& dir, const std::string& name, const std::string& text) {
  const fs::path path = dir / name;
  std::ofstream(path, std::ios::binary) << text;
  return path;
}

// ---- weights -------------------------------------------------------------------------------------

TEST(Weights, WeightedOptimumEqualsBruteForceOfTheWeightedProblem) {
  SCOPED_TRACE(test::describe_seed(150));
  test::Rng rng = test::make_rng("Analysis.WeightedBruteForce");
  const int count = test::cases(150);
  test::CooperationOptions small;
  small.max_joints = 4;
  int checked = 0;
  for (int i = 0; i < count * 20 && checked < count; ++i) {
    test::CooperationCase c = test::random_cooperation(rng, small);
    const int m = static_cast<int>(c.task.components.size());
    const int h = static_cast<int>(resolve_task(c.chain, c.task).joints.size()) - c.faults.size();
    if (h + m > 8) continue;
    c.task.weights.clear();
    for (int k = 0; k < m; ++k) c.task.weights.push_back(std::exp(test::detail::uniform(rng, -2.5, 2.5)));
    const Prefer prefer = test::detail::chance(rng, 0.5) ? Prefer::Robot : Prefer::Human;
    SolverOptions options;
    options.prefer = prefer;
    options.no_torque_limits = test::detail::chance(rng, 0.3);
    Solver probe(c.chain, c.task, options);
    ASSERT_EQ(probe.set_state(c.state), Status::Ok);
    // Torque boxes around the pre-fault torque, so that they bind at times.
    if (!options.no_torque_limits) {
      const int nt = probe.task_joint_count();
      options.torque_min.resize(nt);
      options.torque_max.resize(nt);
      for (int k = 0; k < nt; ++k) {
        options.torque_min[k] = probe.torque()[k] - test::detail::uniform(rng, 0.0, 10.0);
        options.torque_max[k] = probe.torque()[k] + test::detail::uniform(rng, 0.0, 10.0);
      }
      options.gravity = false;
    }
    Solver solver(c.chain, c.task, options);
    ASSERT_EQ(solver.set_state(c.state), Status::Ok);
    Result opt;
    ASSERT_GE(static_cast<int>(solver.solve(c.faults, Strategy::Optimal, opt)), 0);
    ++checked;
    const Eigen::VectorXd w = Eigen::Map<const Eigen::VectorXd>(c.task.weights.data(), m);
    EXPECT_NEAR(opt.final_jump_norm, w.cwiseProduct(Eigen::VectorXd(opt.final_jump)).norm(), 1e-12 * (1 + opt.final_jump_norm));
    EXPECT_NEAR(opt.jump_at_fault_norm, w.cwiseProduct(Eigen::VectorXd(opt.jump_at_fault)).norm(),
                1e-12 * (1 + opt.jump_at_fault_norm));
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
      lo[k] = std::min(solver.torque_min()[j] - solver.torque()[j], 0.0);
      hi[k] = std::max(solver.torque_max()[j] - solver.torque()[j], 0.0);
      x[k] = opt.torque_change[j];
    }
    a.rightCols(m).setIdentity();
    const double noise = 1e-13 * Eigen::JacobiSVD<Eigen::MatrixXd>(p).singularValues()(0);
    for (int k = 0; k < h; ++k) {
      if (a.col(k).norm() <= noise) lo[k] = hi[k] = 0.0;
    }
    for (int k = 0; k < m; ++k) {
      lo[h + k] = c.state.human_min[k] - c.state.human_force[k];
      hi[h + k] = c.state.human_max[k] - c.state.human_force[k];
      x[h + k] = opt.human_change[k];
    }
    const Eigen::VectorXd d = -Eigen::VectorXd(opt.jump_at_fault);
    const double scale = 1.0 + w.cwiseProduct(d).squaredNorm() + x.squaredNorm() * w.squaredNorm();
    // Stage 1 of the weighted problem: min ||W (A x - d)||.
    const Eigen::MatrixXd wa = w.asDiagonal() * a;
    const Eigen::VectorXd wd = w.asDiagonal() * d;
    const double best1 = test::brute_force(wa, wd, Eigen::MatrixXd(0, n), Eigen::VectorXd(0), lo, hi);
    EXPECT_NEAR(opt.final_jump_norm * opt.final_jump_norm, best1, 1e-9 * scale) << "case " << i;
    // Stage 2, unchanged by the weights: among those minima, the least human change (prefer
    // robot) or torque change (prefer human).
    const Eigen::VectorXd f = a * x;
    Eigen::MatrixXd select_human = Eigen::MatrixXd::Zero(m, n);
    select_human.rightCols(m).setIdentity();
    Eigen::MatrixXd select_robot = Eigen::MatrixXd::Zero(h, n);
    select_robot.leftCols(h).setIdentity();
    const Eigen::MatrixXd& first = prefer == Prefer::Robot ? select_human : select_robot;
    const double best2 = test::brute_force(first, Eigen::VectorXd::Zero(first.rows()), a, f, lo, hi);
    EXPECT_NEAR((first * x).squaredNorm(), best2, 1e-9 * scale) << "case " << i << " prefer " << to_string(prefer);
    if (::testing::Test::HasFailure()) return;
  }
  EXPECT_EQ(checked, count);
}

TEST(Weights, UnitWeightsGiveTodaysAnswersAndPaperStrategiesKeepTheirFormulas) {
  SCOPED_TRACE(test::describe_seed(200));
  test::Rng rng = test::make_rng("Analysis.UnitWeights");
  const int count = test::cases(200);
  for (int i = 0; i < count; ++i) {
    const test::CooperationCase c = test::random_cooperation(rng);
    ForceTask unit = c.task, weighted = c.task;
    unit.weights.assign(c.task.components.size(), 1.0);
    for (std::size_t k = 0; k < c.task.components.size(); ++k) weighted.weights.push_back(0.5 + static_cast<double>(k));
    Solver plain(c.chain, c.task), ones(c.chain, unit), heavy(c.chain, weighted);
    ASSERT_EQ(plain.set_state(c.state), Status::Ok);
    ASSERT_EQ(ones.set_state(c.state), Status::Ok);
    ASSERT_EQ(heavy.set_state(c.state), Status::Ok);
    for (Strategy s : {Strategy::RobotFirst, Strategy::HumanFirst, Strategy::Optimal}) {
      Result a, b, wr;
      plain.solve(c.faults, s, a);
      ones.solve(c.faults, s, b);
      heavy.solve(c.faults, s, wr);
      // Unit weights: bit for bit today's answer.
      EXPECT_EQ(a.status, b.status);
      EXPECT_EQ(a.final_jump_norm, b.final_jump_norm) << "case " << i << " " << to_string(s);
      EXPECT_TRUE(a.torque_change == b.torque_change) << "case " << i << " " << to_string(s);
      EXPECT_EQ(a.jump_at_fault_norm, Eigen::VectorXd(a.jump_at_fault).norm());
      if (s == Strategy::Optimal) continue;
      // The paper's strategies: the same formulas, only the norm weighted.
      EXPECT_TRUE(a.torque_change == wr.torque_change) << "case " << i << " " << to_string(s);
      EXPECT_TRUE(a.human_force == wr.human_force) << "case " << i << " " << to_string(s);
      const Eigen::VectorXd w = Eigen::Map<const Eigen::VectorXd>(weighted.weights.data(), static_cast<Eigen::Index>(weighted.weights.size()));
      EXPECT_NEAR(wr.final_jump_norm, w.cwiseProduct(Eigen::VectorXd(wr.final_jump)).norm(), 1e-12 * (1 + wr.final_jump_norm));
    }
    if (::testing::Test::HasFailure()) return;
  }
}

TEST(Weights, ScenarioKeyIsCheckedAndTheTableNamesTheWeights) {
  const std::string faults = "faults: [[2]]\n";
  const Scenario s = parse(kCase2 + faults);
  EXPECT_TRUE(s.task.weights.empty());
  std::string yaml = kCase2;
  yaml.replace(yaml.find("  joints: [1, 2, 3]\n"), 20, "  joints: [1, 2, 3]\n  weights: [1, 2, 0.5]\n");
  const Scenario w = parse(yaml + faults);
  EXPECT_EQ(w.task.weights, (std::vector<double>{1, 2, 0.5}));
  const std::string table = report::to_table(analysis::run(w));
  EXPECT_NE(table.find("W = diag(1, 2, 0.5)"), std::string::npos) << table;
  for (const char* bad : {"  weights: [1, 2]\n", "  weights: [1, 0, 1]\n", "  weights: [1, -1, 1]\n",
                          "  weights: [1, .inf, 1]\n"}) {
    std::string text = kCase2;
    text.replace(text.find("  joints: [1, 2, 3]\n"), 20, std::string("  joints: [1, 2, 3]\n") + bad);
    EXPECT_THROW((void)parse(text + faults), ScenarioError) << bad;
  }
  // A 6-D wrench without weights: the table says the norm adds N and N m.
  const std::string panda = report::to_table(analysis::run(load_scenario_file(kExamples + "/panda_wrench.yaml")));
  EXPECT_NE(panda.find("unweighted: N and N m added"), std::string::npos) << panda;
}

// ---- fault sets ------------------------------------------------------------------------------------

TEST(FaultSets, UpToKIsEverySetBySizeThenLexicographic) {
  const Scenario s = parse(kCase2 + "faults: {up_to: 2}\n");
  EXPECT_EQ(s.faults_up_to, 2);
  std::vector<std::string> names;
  for (const FaultSet& f : s.faults) names.push_back(f.to_string());
  EXPECT_EQ(names, (std::vector<std::string>{"{1}", "{2}", "{3}", "{1, 2}", "{1, 3}", "{2, 3}"}));
  EXPECT_EQ(parse(kCase2 + "faults: {up_to: 3}\n").faults.size(), 7u);
  for (const char* bad : {"faults: {up_to: 0}\n", "faults: {up_to: 4}\n", "faults: {up_to: 1.5}\n",
                          "faults: {up_to: -1}\n", "faults: {upto: 1}\n"}) {
    try {
      (void)parse(kCase2 + bad);
      ADD_FAILURE() << "accepted " << bad;
    } catch (const ScenarioError& e) {
      EXPECT_NE(std::string(e.what()).find("faults"), std::string::npos) << e.what();
    }
  }
  EXPECT_THROW((void)fault_sets_up_to({0, 1, 2}, 4), std::invalid_argument);
  EXPECT_THROW((void)fault_sets_up_to({0, 1, 2}, 0), std::invalid_argument);
}

// ---- the ranking and the summary ------------------------------------------------------------------

// The summary recomputed from the JSON entries by a plain loop.
void expect_summary_matches(const Json& doc) {
  const Json& faults = doc["faults"];
  const Json& summary = doc["summary"];
  ASSERT_EQ(summary["fault_sets"], faults.size());
  double worst_jump = -1;
  Json worst_jump_locked;
  for (const Json& f : faults) {
    if (f["jump_at_fault_norm"].is_number() && f["jump_at_fault_norm"].get<double>() > worst_jump) {
      worst_jump = f["jump_at_fault_norm"];
      worst_jump_locked = f["locked"];
    }
  }
  EXPECT_EQ(summary["worst_jump_at_fault"]["norm"].get<double>(), worst_jump);
  EXPECT_EQ(summary["worst_jump_at_fault"]["locked"], worst_jump_locked);
  // The ranking's tolerance between two fault sets (docs/analysis.md), in weighted norms.
  double force_norm = 0.0;
  for (std::size_t i = 0; doc["task_force"].is_array() && i < doc["task_force"].size(); ++i) {
    const double x = doc["weights"][i].get<double>() * doc["task_force"][i].get<double>();
    force_norm += x * x;
  }
  force_norm = std::sqrt(force_norm);
  const double t = std::max(doc["tolerances"]["tie"].get<double>(), doc["tolerances"]["jump"].get<double>());
  const auto jump_of = [](const Json& f) { return f["jump_at_fault_norm"].is_number() ? f["jump_at_fault_norm"].get<double>() : 0.0; };
  for (const auto& [name, entry] : summary["strategies"].items()) {
    int ok = 0, degraded = 0, over = 0, failed = 0;
    double worst = -1;
    const Json* largest = nullptr;
    for (const Json& f : faults) {
      const Json& r = f["strategies"][name];
      const std::string status = r["status"];
      if (status == "ok") ++ok;
      if (status == "degraded" || status == "iteration_limit") ++degraded;
      if (status == "over_torque_limit") ++over;
      if (!r.contains("final_jump_norm")) {
        ++failed;
        continue;
      }
      if (r["final_jump_norm"].get<double>() > worst) {
        worst = r["final_jump_norm"].get<double>();
        largest = &f;
      }
    }
    EXPECT_EQ(entry["recoverable"], ok) << name;
    EXPECT_EQ(entry["degraded"], degraded) << name;
    EXPECT_EQ(entry["over_torque_limit"], over) << name;
    EXPECT_EQ(entry["failed"], failed) << name;
    EXPECT_EQ(ok + degraded + over + failed, static_cast<int>(faults.size())) << name;
    if (worst >= 0) {
      // The largest final jump, or one tied with it within the tolerance that has a larger
      // jump at the fault (the ranking's tie rule, not the rounding, picks among them).
      const Json* chosen = nullptr;
      for (const Json& f : faults) {
        if (f["locked"] == entry["worst"]["locked"]) chosen = &f;
      }
      ASSERT_NE(chosen, nullptr) << name;
      const double value = entry["worst"]["final_jump_norm"];
      EXPECT_EQ(value, (*chosen)["strategies"][name]["final_jump_norm"].get<double>()) << name;
      const auto tied = [&](const Json& f) {
        return worst - f["strategies"][name]["final_jump_norm"].get<double>() <=
               t * (1.0 + force_norm + std::max(jump_of(f), jump_of(*largest)));
      };
      EXPECT_TRUE(tied(*chosen)) << name << ": worst " << value << ", largest " << worst;
      for (const Json& f : faults) {
        if (f["strategies"][name].contains("final_jump_norm") && tied(f)) {
          EXPECT_GE(jump_of(*chosen), jump_of(f)) << name << ": " << f["locked"] << " ties with the worst";
        }
      }
    }
  }
}

TEST(FaultsCli, EveryEntryEqualsSolveAndTheSummaryAPlainLoop) {
  const fs::path dir = test::scratch_dir("analysis_faults");
  const fs::path scenario = write(dir, "case.yaml", kCase2 + "faults: {up_to: 3}\n");
  const test::CliRun solve = test::run_cli({"solve", scenario.string(), "--format", "json"});
  const test::CliRun faults = test::run_cli({"faults", scenario.string(), "--format", "json"});
  ASSERT_EQ(solve.status, 0) << solve.err;
  ASSERT_EQ(faults.status, 0) << faults.err;
  const Json a = Json::parse(solve.out), b = Json::parse(faults.out);
  ASSERT_EQ(a["faults"].size(), 7u);
  ASSERT_EQ(b["faults"].size(), 7u);
  for (const Json& entry : b["faults"]) {
    bool found = false;
    for (const Json& other : a["faults"]) {
      if (other["locked"] == entry["locked"]) {
        EXPECT_EQ(entry, other) << entry["locked"];
        found = true;
      }
    }
    EXPECT_TRUE(found) << entry["locked"];
  }
  // The rest of the document is solve's; summary is the one more key.
  Json rest = b;
  rest.erase("summary");
  rest["faults"] = a["faults"];
  EXPECT_EQ(rest, a);
  // Worst first by optimal's final jump, then by the jump at the fault.
  for (std::size_t k = 1; k < b["faults"].size(); ++k) {
    const double prev = b["faults"][k - 1]["strategies"]["optimal"]["final_jump_norm"];
    const double next = b["faults"][k]["strategies"]["optimal"]["final_jump_norm"];
    EXPECT_GE(prev, next);
    if (prev == next) {
      EXPECT_GE(b["faults"][k - 1]["jump_at_fault_norm"].get<double>(), b["faults"][k]["jump_at_fault_norm"].get<double>());
    }
  }
  expect_summary_matches(b);
  // --up-to overrides the file's fault sets; the table is one line per fault set.
  const fs::path single = write(dir, "single.yaml", kCase2 + "faults: [[2]]\n");
  const test::CliRun up = test::run_cli({"faults", single.string(), "--up-to", "2", "--format", "json"});
  ASSERT_EQ(up.status, 0) << up.err;
  EXPECT_EQ(Json::parse(up.out)["faults"].size(), 6u);
  const test::CliRun table = test::run_cli({"faults", single.string(), "--up-to", "2"});
  ASSERT_EQ(table.status, 0) << table.err;
  EXPECT_NE(table.out.find("6 fault sets"), std::string::npos) << table.out;
  EXPECT_NE(table.out.find("optimal"), std::string::npos) << table.out;
  test::expect_cli_error({"faults", single.string(), "--up-to", "4"}, {"--up-to", "out of range 1..3"});
  fs::remove_all(dir);
}

TEST(FaultsCli, RandomTablesSummaryMatchesAPlainLoop) {
  SCOPED_TRACE(test::describe_seed(60));
  test::Rng rng = test::make_rng("Analysis.Summary");
  const int count = test::cases(60);
  for (int i = 0; i < count; ++i) {
    const test::CooperationCase c = test::random_cooperation(rng);
    Scenario s{.source = "random",
               .robot = {},
               .chain = c.chain,
               .angle_unit = AngleUnit::Radian,
               .task = resolve_task(c.chain, c.task),
               .state = c.state,
               .options = {},
               .faults = {},
               .all_single_faults = false,
               .faults_up_to = 0,
               .strategies = {},
               .warnings = {},
               .largest = {},
               .tool = {},
               .pose = {},
               .notes = {},
               .simulation = {}};
    s.faults = fault_sets_up_to(s.task.joints, std::min<int>(2, static_cast<int>(s.task.joints.size())));
    s.strategies = {Strategy::RobotFirst, Strategy::HumanFirst, Strategy::Optimal};
    if (test::detail::chance(rng, 0.5)) s.strategies = {Strategy::HumanFirst, Strategy::RobotFirst};
    report::Report r = analysis::run(s);
    analysis::rank_faults(r);
    const Json doc = Json::parse(report::to_json(r));
    expect_summary_matches(doc);
    if (::testing::Test::HasFailure()) return;
  }
}

// ---- partial failures ---------------------------------------------------------------------------

TEST(PartialFailures, SolveReportsEveryStrategyAndExitsThree) {
  const fs::path dir = test::scratch_dir("analysis_partial");
  std::string yaml = kCase2;
  yaml.replace(yaml.find("  force: [45, 70, 5]\n"), 21, "  force: [45, 70, 5]\n  torque_limit: [100, 3, 100]\n");
  const fs::path scenario = write(dir, "case.yaml", yaml + "faults: [[2], [3]]\n");
  const fs::path out = dir / "out.json";
  const test::CliRun run = test::run_cli({"solve", scenario.string(), "--format", "json", "--output", out.string()});
  EXPECT_EQ(run.status, 3) << run.err;
  EXPECT_NE(run.err.find("infeasible_before_fault"), std::string::npos) << run.err;
  const Json doc = Json::parse(test::read_file(out));
  ASSERT_EQ(doc["faults"].size(), 2u);
  for (const Json& f : doc["faults"]) {
    EXPECT_TRUE(f["strategies"]["robot_first"].contains("final_jump_norm"));
    EXPECT_TRUE(f["strategies"]["human_first"].contains("final_jump_norm"));
    const Json& opt = f["strategies"]["optimal"];
    EXPECT_EQ(opt["status"], "infeasible_before_fault");
    EXPECT_NE(opt["message"].get<std::string>().find("joint 2"), std::string::npos);
    EXPECT_FALSE(opt.contains("final_jump_norm"));
  }
  // A pre-fault state without an answer: still a complete document, exit 3.
  std::string human = kCase2;
  human.replace(human.find("  force: [5, 10, 5]\n"), 20, "  force: [25, 10, 5]\n");
  const fs::path bad_state = write(dir, "state.yaml", human + "faults: [[2]]\n");
  const test::CliRun state = test::run_cli({"faults", bad_state.string(), "--format", "json"});
  EXPECT_EQ(state.status, 3) << state.err;
  const Json sdoc = Json::parse(state.out);
  EXPECT_EQ(sdoc["status"], "infeasible_before_fault");
  EXPECT_EQ(sdoc["faults"][0]["strategies"]["optimal"]["status"], "infeasible_before_fault");
  EXPECT_EQ(sdoc["summary"]["strategies"]["optimal"]["failed"], 1);
  fs::remove_all(dir);
}

// ---- poses ------------------------------------------------------------------------------------------

TEST(Poses, GridIsRowMajorWithExactEndsAndTheSamplerIsPortable) {
  const std::vector<analysis::GridAxis> axes = {{1, 0.0, 1.0, 3}, {2, -1.0, 1.0, 2}};
  const Chain puma = robots::puma560();
  ASSERT_EQ(analysis::grid_size(puma, axes), 6u);
  const double expect[6][2] = {{0, -1}, {0, 1}, {0.5, -1}, {0.5, 1}, {1, -1}, {1, 1}};
  for (std::size_t i = 0; i < 6; ++i) {
    EXPECT_EQ(analysis::grid_value(axes, 0, i), expect[i][0]);
    EXPECT_EQ(analysis::grid_value(axes, 1, i), expect[i][1]);
  }
  // splitmix64's published first outputs from state 0.
  EXPECT_EQ(analysis::splitmix64(0), 0xE220A8397B1DCDAFull);
  EXPECT_EQ(analysis::splitmix64(0x9E3779B97F4A7C15ull), 0x6E789E6AA1B965F4ull);
  std::vector<double> lo, hi;
  analysis::sample_ranges(puma, lo, hi);
  const JointVector a = analysis::sample_pose(lo, hi, 7, 3), b = analysis::sample_pose(lo, hi, 7, 3);
  EXPECT_TRUE(a == b);
  for (int j = 0; j < puma.dof(); ++j) {
    EXPECT_GE(a[j], lo[static_cast<std::size_t>(j)]);
    EXPECT_LT(a[j], hi[static_cast<std::size_t>(j)]);
  }
  EXPECT_FALSE(analysis::sample_pose(lo, hi, 8, 3) == a);
}

TEST(Sweep, EveryPoseEqualsTheFaultTableRunThere) {
  const Scenario s = parse(kCase2 + "faults: {up_to: 2}\n");
  const std::vector<analysis::GridAxis> axes = {{1, 20.0, 100.0, 5}, {2, -40.0, 40.0, 4}};
  analysis::PoseSource poses;
  poses.count = analysis::grid_size(s.chain, axes);
  poses.fill = [&](std::size_t index, JointVector& q, JointVector& q_out) {
    q = s.state.q;
    q_out = q * (180.0 / M_PI);
    for (std::size_t a = 0; a < axes.size(); ++a) {
      q_out[axes[a].joint] = analysis::grid_value(axes, a, index);
      q[axes[a].joint] = q_out[axes[a].joint] * (M_PI / 180.0);
    }
  };
  for (int threads : {1, 2}) {
    std::size_t expected = 0;
    analysis::SweepOptions options;
    options.threads = threads;
    const std::size_t done = analysis::sweep(
        s, s.faults, poses,
        [&](const analysis::PoseOutcome& p) {
          EXPECT_EQ(p.index, expected++);
          Scenario at = s;
          JointVector q_out;
          poses.fill(p.index, at.state.q, q_out);
          const report::Report r = analysis::run(at);
          expect_outcome_is(p, r, s.strategies.size());
          if (p.status != r.status) return;
          const std::size_t ns = s.strategies.size();
          // The row's summary is the fault table's.
          report::Report ranked = r;
          analysis::rank_faults(ranked);
          const report::FaultSummary a = analysis::summarise(p, s.faults, s.strategies), &b = *ranked.summary;
          EXPECT_EQ(a.worst_jump_at_fault, b.worst_jump_at_fault);
          EXPECT_EQ(a.worst_jump_locked, b.worst_jump_locked);
          for (std::size_t k = 0; k < ns; ++k) {
            EXPECT_EQ(a.strategies[k].recoverable, b.strategies[k].recoverable);
            EXPECT_EQ(a.strategies[k].degraded, b.strategies[k].degraded);
            EXPECT_EQ(a.strategies[k].over_torque_limit, b.strategies[k].over_torque_limit);
            EXPECT_EQ(a.strategies[k].failed, b.strategies[k].failed);
            EXPECT_EQ(a.strategies[k].worst_final_jump, b.strategies[k].worst_final_jump);
            EXPECT_EQ(a.strategies[k].worst, b.strategies[k].worst);
          }
        },
        options);
    EXPECT_EQ(done, poses.count);
  }
}

// Forces that change from pose to pose (PoseSource::fill_state): each outcome is the fault
// table run at that pose with that pose's forces, for every thread count.
TEST(Sweep, PerPoseForcesEqualTheFaultTableRunWithThem) {
  const Scenario s = parse(kCase2 + "faults: {up_to: 2}\n");
  analysis::PoseSource poses = sampled_poses(s.chain, 11, 300);
  // A force of its own per pose, the human's limits around it (some poses infeasible).
  poses.fill_state = [&](std::size_t index, Cooperation& state) {
    const double k = static_cast<double>(index % 17);
    for (Eigen::Index i = 0; i < state.manipulator_force.size(); ++i) {
      state.manipulator_force[i] = s.state.manipulator_force[i] * (0.5 + 0.1 * k) + 3.0 * static_cast<double>(i);
      state.human_force[i] = s.state.human_force[i] - k;
      state.human_max[i] = s.state.human_max[i] + 2.0 * k;
    }
  };
  const auto expected_at = [&](std::size_t index) {
    Scenario at = s;
    JointVector q_out;
    poses.fill(index, at.state.q, q_out);
    poses.fill_state(index, at.state);
    return analysis::run(at);
  };
  for (int threads : {1, 2, 3}) {
    std::size_t expected = 0, differ_from_scenario = 0;
    analysis::SweepOptions options;
    options.threads = threads;
    const std::size_t done = analysis::sweep(
        s, s.faults, poses,
        [&](const analysis::PoseOutcome& p) {
          ASSERT_EQ(p.index, expected++);
          const report::Report r = expected_at(p.index);
          expect_outcome_is(p, r, s.strategies.size());
          if (p.status != r.status) return;
          // The hook was used: the answer differs from the scenario's own forces at the pose.
          Scenario plain = s;
          JointVector q_out;
          poses.fill(p.index, plain.state.q, q_out);
          const report::Report without = analysis::run(plain);
          if (without.status >= Status::Ok && r.status >= Status::Ok &&
              without.faults[0].results[0].jump_at_fault_norm != r.faults[0].results[0].jump_at_fault_norm) {
            ++differ_from_scenario;
          }
        },
        options);
    EXPECT_EQ(done, poses.count);
    EXPECT_GT(differ_from_scenario, poses.count / 2) << threads << " threads";
  }
}

// The optimum's warm starts change the last bits of its numbers (the active set takes
// another path to the same optimum). A sweep starts every pose cold, so on a redundant task
// where the optimum iterates (the Panda's 6-D wrench, every single fault) every row equals
// the fault table run alone at that pose, bit for bit, for every thread count.
TEST(Sweep, RowsDoNotDependOnThePosesSolvedBefore) {
  Scenario s = load_scenario_file(kExamples + "/panda_wrench.yaml");
  s.all_single_faults = false;
  s.faults = fault_sets_up_to(s.task.joints, 1);
  const analysis::PoseSource poses = sampled_poses(s.chain, 5, static_cast<std::size_t>(test::cases(1500)));
  for (int threads : {1, 2, 3}) {
    std::size_t checked = 0;
    analysis::SweepOptions options;
    options.threads = threads;
    (void)analysis::sweep(
        s, s.faults, poses,
        [&](const analysis::PoseOutcome& p) {
          Scenario at = s;
          JointVector q_out;
          poses.fill(p.index, at.state.q, q_out);
          const report::Report r = analysis::run(at);  // a fresh Solver
          ASSERT_EQ(p.status, r.status);
          const std::size_t ns = s.strategies.size();
          for (std::size_t f = 0; f < r.faults.size(); ++f) {
            for (std::size_t k = 0; k < ns; ++k) {
              ASSERT_EQ(p.final_jump_norm[f * ns + k], r.faults[f].results[k].final_jump_norm)
                  << "pose " << p.index << ", fault set " << f << ", strategy " << k << ", " << threads << " threads";
            }
          }
          ++checked;
        },
        options);
    EXPECT_EQ(checked, poses.count);
  }
}

// forget_warm_starts: after it, a Solver that solved other states answers as a fresh one.
TEST(Sweep, ForgettingTheWarmStartsAnswersAsAFreshSolver) {
  Scenario s = load_scenario_file(kExamples + "/panda_wrench.yaml");
  std::vector<double> lo, hi;
  analysis::sample_ranges(s.chain, lo, hi);
  Solver used(s.chain, s.task, s.options);
  Result r, fresh_r;
  Cooperation state = s.state;
  int differ_warm = 0;
  const int n = test::cases(400);
  for (int i = 0; i < n; ++i) {
    state.q = analysis::sample_pose(lo, hi, 9, static_cast<std::size_t>(i));
    Solver fresh(s.chain, s.task, s.options);
    const Status a = fresh.solve(state, FaultSet{3}, Strategy::Optimal, fresh_r);
    // Warm from the previous states, then forgotten.
    (void)used.solve(state, FaultSet{3}, Strategy::Optimal, r);
    if (a >= Status::Ok && r.final_jump_norm != fresh_r.final_jump_norm) ++differ_warm;
    used.forget_warm_starts();
    const Status b = used.solve(state, FaultSet{3}, Strategy::Optimal, r);
    ASSERT_EQ(a, b) << "state " << i;
    ASSERT_EQ(r.final_jump_norm, fresh_r.final_jump_norm) << "state " << i;
    for (Eigen::Index c = 0; c < fresh_r.final_jump.size(); ++c) ASSERT_EQ(r.final_jump[c], fresh_r.final_jump[c]);
    for (Eigen::Index c = 0; c < fresh_r.torque_change.size(); ++c) ASSERT_EQ(r.torque_change[c], fresh_r.torque_change[c]);
    // Leave a warm start for the next state.
    state.q = analysis::sample_pose(lo, hi, 10, static_cast<std::size_t>(i));
    (void)used.solve(state, FaultSet{3}, Strategy::Optimal, r);
  }
  std::printf("  warm starts changed the last bits of %d of %d answers\n", differ_warm, n);
}

// A slow sink lets the workers fill the whole ring: every pose must still reach the sink once,
// in order, with the outcome a single thread gives (a batch of ready slots once ran past the
// ring's end and handed poses of the previous lap to the sink again).
TEST(Sweep, ASlowSinkStillGetsEveryPoseOnceInOrder) {
  const Scenario s = parse(kCase2 + "faults: {up_to: 1}\n");
  const analysis::PoseSource poses = sampled_poses(s.chain, 7, 2000);
  std::vector<double> single;
  analysis::SweepOptions one;
  one.threads = 1;
  (void)analysis::sweep(s, s.faults, poses, [&](const analysis::PoseOutcome& p) { single.push_back(p.final_jump_norm[0]); }, one);
  for (int threads : {2, 3}) {
    std::size_t expected = 0;
    analysis::SweepOptions options;
    options.threads = threads;
    const std::size_t done = analysis::sweep(
        s, s.faults, poses,
        [&](const analysis::PoseOutcome& p) {
          if (p.index % 500 == 0) std::this_thread::sleep_for(std::chrono::milliseconds(30));
          ASSERT_EQ(p.index, expected) << threads << " threads";
          EXPECT_EQ(p.final_jump_norm[0], single[expected]) << "pose " << expected;
          ++expected;
        },
        options);
    EXPECT_EQ(done, poses.count);
    EXPECT_EQ(expected, poses.count);
  }
}

TEST(SweepCli, OutputIsByteIdenticalForEveryThreadCount) {
  const fs::path dir = test::scratch_dir("analysis_threads");
  const fs::path scenario = write(dir, "case.yaml", kCase2 + "faults: {up_to: 2}\n");
  for (const std::vector<std::string>& extra :
       {std::vector<std::string>{"--samples", "300", "--seed", "11"},
        std::vector<std::string>{"--grid", "2:0:120:9,3:-60:40:6", "--format", "json"},  // within the limits: no warning
        std::vector<std::string>{"--samples", "50", "--per-fault"}}) {
    std::string first;
    for (const char* threads : {"1", "2", "3"}) {
      std::vector<std::string> args = {"sweep", scenario.string(), "--threads", threads};
      args.insert(args.end(), extra.begin(), extra.end());
      const test::CliRun run = test::run_cli(args);
      ASSERT_EQ(run.status, 0) << test::describe(args, run);
      EXPECT_TRUE(run.err.empty()) << run.err;  // no progress bar off a terminal
      if (first.empty()) {
        first = run.out;
      } else {
        EXPECT_EQ(run.out, first) << "threads " << threads;
      }
    }
    ASSERT_FALSE(first.empty());
    // --progress: the bar on stderr (poses done, rate), the same bytes on stdout.
    std::vector<std::string> args = {"sweep", scenario.string(), "--threads", "2", "--progress"};
    args.insert(args.end(), extra.begin(), extra.end());
    const test::CliRun shown = test::run_cli(args);
    ASSERT_EQ(shown.status, 0) << shown.err;
    EXPECT_EQ(shown.out, first);
    EXPECT_NE(shown.err.find(" poses, "), std::string::npos) << shown.err;
    EXPECT_NE(shown.err.find("poses/s"), std::string::npos) << shown.err;
  }
  // The grid's rows: values as the grid gives them, the last joint fastest.
  const test::CliRun grid = test::run_cli({"sweep", scenario.string(), "--grid", "2:0:10:2,3:5:6:2"});
  ASSERT_EQ(grid.status, 0) << grid.err;
  std::istringstream lines(grid.out);
  std::string header, row;
  std::getline(lines, header);
  EXPECT_EQ(header.rfind("pose,q1,q2,q3,q4,q5,q6,rank,status,fault_sets,worst_jump_at_fault,worst_jump_at_fault_locked,"
                         "robot_first_worst_final_jump,robot_first_worst_locked,robot_first_recoverable,"
                         "robot_first_over_torque_limit,robot_first_failed",
                         0),
            0u)
      << header;
  std::vector<std::string> q23;
  while (std::getline(lines, row)) {
    std::vector<std::string> cells;
    std::stringstream cs(row);
    for (std::string c; std::getline(cs, c, ',');) cells.push_back(c);
    q23.push_back(cells[2] + "/" + cells[3]);
  }
  EXPECT_EQ(q23, (std::vector<std::string>{"0/5", "0/6", "10/5", "10/6"}));
  // A path, with t.
  const fs::path path = write(dir, "path.csv", "t,q1,q2,q3,q4,q5,q6\n0,25,60,10,0,0,0\n0.5,25,61,10,0,0,0\n");
  const test::CliRun along = test::run_cli({"sweep", scenario.string(), "--path", path.string(), "--per-fault"});
  ASSERT_EQ(along.status, 0) << along.err;
  EXPECT_EQ(along.out.rfind("pose,t,q1,", 0), 0u) << along.out;
  EXPECT_EQ(test::count_lines(along.out), 1 + 2 * 6);
  fs::remove_all(dir);
}

TEST(SweepCli, BadGridsPathsAndSeedsAreRejected) {
  const fs::path dir = test::scratch_dir("analysis_bad");
  const std::string scenario = write(dir, "case.yaml", kCase2 + "faults: [[2]]\n").string();
  const std::string out = (dir / "out.csv").string();
  struct Bad {
    std::vector<std::string> args;
    std::string fragment;
  };
  const std::string short_path = write(dir, "short.csv", "q1,q2,q3,q4,q5,q6\n1,2,3\n").string();
  const std::string bad_header = write(dir, "header.csv", "a,b\n1,2\n").string();
  const std::string nan_path = write(dir, "nan.csv", "q1,q2,q3,q4,q5,q6\n1,2,x,4,5,6\n").string();
  const std::string empty_path = write(dir, "empty.csv", "q1,q2,q3,q4,q5,q6\n").string();
  std::string torque = kCase2;
  torque.replace(torque.find("  force: [45, 70, 5]\n"), 21, "  torque: [1, 2, 3]\n");
  const std::string torque_scenario = write(dir, "torque.yaml", torque + "faults: [[2]]\n").string();
  const std::vector<Bad> cases = {
      {{"--grid", "2:0:1"}, "--grid entry 1"},
      {{"--grid", "9:0:1:3"}, "joint '9'"},
      {{"--grid", "2:0:1:0"}, "COUNT '0'"},
      {{"--grid", "2:a:1:3"}, "FROM 'a'"},
      {{"--grid", "2:0:1:3,2:0:1:3"}, "named twice"},
      {{"--samples", "0"}, "--samples '0'"},
      {{"--samples", "5", "--seed", "-1"}, "--seed '-1'"},
      {{"--seed", "3", "--grid", "2:0:1:2"}, "--seed needs --samples"},
      {{"--samples", "5", "--grid", "2:0:1:2"}, "exactly one of"},
      {{}, "exactly one of"},
      {{"--path", short_path}, ":2: 3 values"},
      {{"--path", bad_header}, "the header must be"},
      {{"--path", nan_path}, "q3 'x'"},
      {{"--path", empty_path}, "no poses"},
      {{"--path", (dir / "missing.csv").string()}, "cannot read"},
  };
  for (const Bad& bad : cases) {
    std::vector<std::string> args = {"sweep", scenario, "--output", out};
    args.insert(args.end(), bad.args.begin(), bad.args.end());
    test::expect_cli_error(args, {bad.fragment});
    EXPECT_FALSE(fs::exists(out)) << bad.fragment;
  }
  test::expect_cli_error({"sweep", torque_scenario, "--samples", "3", "--output", out}, {"manipulator.force"});
  EXPECT_FALSE(fs::exists(out));
  std::size_t left = 0;
  for (const auto& entry : fs::directory_iterator(dir)) left += entry.path().filename().string().rfind(".out", 0) == 0;
  EXPECT_EQ(left, 0u) << "a temporary output file was left";
  fs::remove_all(dir);
}

TEST(SweepCli, CtrlCExits130AndLeavesNoOutputFile) {
  const fs::path dir = test::scratch_dir("analysis_sigint");
  const std::string scenario = write(dir, "case.yaml", kCase2 + "faults: {up_to: 3}\n").string();
  const fs::path out = dir / "out.csv";
  const fs::path err = dir / "stderr";
  std::vector<std::string> strings = {FTFORCE_CLI, "sweep", scenario, "--samples", "100000000", "--threads", "2",
                                      "--output", out.string()};
  std::vector<char*> argv;
  for (std::string& s : strings) argv.push_back(s.data());
  argv.push_back(nullptr);
  const pid_t pid = ::fork();
  if (pid == 0) {
    const int fd = ::open(err.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0600);
    if (fd < 0 || ::dup2(fd, 2) < 0) ::_exit(127);
    ::execv(argv[0], argv.data());
    ::_exit(127);
  }
  ASSERT_GT(pid, 0);
  // Wait until it is working (its temporary file exists), then interrupt it.
  const auto start = std::chrono::steady_clock::now();
  bool working = false;
  while (!working && std::chrono::steady_clock::now() - start < std::chrono::seconds(20)) {
    for (const auto& entry : fs::directory_iterator(dir)) working = working || entry.path().filename().string().rfind(".out.csv.tmp", 0) == 0;
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
  std::this_thread::sleep_for(std::chrono::milliseconds(200));
  ASSERT_EQ(::kill(pid, SIGINT), 0);
  const auto sent = std::chrono::steady_clock::now();
  int status = 0;
  pid_t waited = 0;
  while ((waited = ::waitpid(pid, &status, WNOHANG)) == 0 && std::chrono::steady_clock::now() - sent < std::chrono::seconds(10)) {
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  }
  if (waited == 0) {
    ::kill(pid, SIGKILL);
    ::waitpid(pid, &status, 0);
    FAIL() << "the sweep did not stop within 10 s of SIGINT";
  }
  const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - sent).count();
  EXPECT_TRUE(working);
  ASSERT_TRUE(WIFEXITED(status));
  EXPECT_EQ(WEXITSTATUS(status), 130);
  EXPECT_LT(seconds, 3.0);  // "within a second", with room for a loaded machine
  EXPECT_FALSE(fs::exists(out));
  for (const auto& entry : fs::directory_iterator(dir)) {
    EXPECT_NE(entry.path().filename().string().rfind(".out.csv", 0), 0u) << entry.path();
  }
  const std::string message = test::read_file(err);
  EXPECT_NE(message.find("interrupted (SIGINT) after "), std::string::npos) << message;
  EXPECT_NE(message.find(" of 100000000 poses"), std::string::npos) << message;
  fs::remove_all(dir);
}

}  // namespace
}  // namespace ftforce
