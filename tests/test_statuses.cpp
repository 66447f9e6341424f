// tests/test_statuses.cpp — honest statuses, counts, rankings and policies (issue 20):
// `ok` only when the jump is recovered and every limit holds, `over_torque_limit` for a paper
// strategy's answer beyond a motor's limit, summaries and sweep columns that count them,
// rankings that ignore rounding, and the scenario's policies (`on_unreachable`, `--strict`)
// applied by the library for every front end. The statuses are recomputed here from the JSON
// documents alone (docs/scenario-format.md), not by the code that sets them.
#include "support/cli.hpp"
#include "support/random.hpp"
#include "support/scenarios.hpp"

#include "ftforce/analysis.hpp"
#include "ftforce/report.hpp"
#include "ftforce/scenario.hpp"
#include "ftforce/sweep.hpp"

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>
#include <string>
#include <tuple>
#include <vector>

namespace ftforce {
namespace {

namespace fs = std::filesystem;
using Json = nlohmann::json;

const std::string kExamples = std::string(FTFORCE_SOURCE_DIR) + "/examples/scenarios";

Scenario parse(const std::string& yaml) { return load_scenario_string(yaml, "case.yaml", kExamples); }

fs::path write(const fs::path& dir, const std::string& name, const std::string& text) {
  const fs::path path = dir / name;
  std::ofstream(path, std::ios::binary) << text;
  return path;
}

// ---- the statuses, recomputed from the JSON ------------------------------------------------------

// ||W v|| of a JSON vector with the document's weights.
double weighted_norm(const Json& v, const Json& weights) {
  double sum = 0.0;
  for (std::size_t i = 0; i < v.size(); ++i) {
    const double x = weights[i].get<double>() * v[i].get<double>();
    sum += x * x;
  }
  return std::sqrt(sum);
}

// Outside [lo, hi] beyond the documented bound tolerance: limit -+ bound * (1 + |limit|); null: no bound.
bool outside(double value, const Json& lo, const Json& hi, double bound) {
  if (!lo.is_null() && value < lo.get<double>() - bound * (1.0 + std::abs(lo.get<double>()))) return true;
  if (!hi.is_null() && value > hi.get<double>() + bound * (1.0 + std::abs(hi.get<double>()))) return true;
  return false;
}

struct Counts {
  int ok = 0, degraded = 0, over = 0, failed = 0;
};

// One strategy's answer to one fault set in `doc`: its status checked against the one the
// fields give, its torque_violation flags against the motor torques; counted into `counts`.
void check_answer(const Json& doc, const Json& fault, const std::string& strategy, Counts& counts,
                  const std::string& where) {
  const Json& r = fault["strategies"][strategy];
  const std::string status = r["status"];
  if (!r.contains("final_jump_norm")) {
    EXPECT_TRUE(status == "invalid_input" || status == "infeasible_before_fault" || status == "no_state" ||
                status == "force_unreachable")
        << where << ": " << status;
    ++counts.failed;
    return;
  }
  const double jump_tolerance = doc["tolerances"]["jump"], bound = doc["tolerances"]["bound"];
  const double scale = 1.0 + weighted_norm(doc["task_force"], doc["weights"]) + fault["jump_at_fault_norm"].get<double>();
  const bool recovered = r["final_jump_norm"].get<double>() <= jump_tolerance * scale;
  const bool motor = doc["torque_bound"] == "motor";
  bool over = false;
  for (std::size_t k = 0; k < r["torque"].size(); ++k) {
    if (r["torque"][k].is_null()) continue;  // a locked joint: the brake holds it
    const double torque = (motor ? doc["gravity_torque"][k].get<double>() : 0.0) + r["torque"][k].get<double>();
    const bool out = outside(torque, doc["torque_limit"]["min"][k], doc["torque_limit"]["max"][k], bound);
    EXPECT_EQ(r["torque_violation"][k].get<bool>(), out) << where << ", joint " << doc["joints"][k];
    over = over || out;
  }
  if (strategy == "optimal") {
    EXPECT_FALSE(over) << where << ": optimal beyond a torque limit";
    if (status == "iteration_limit") {
      ++counts.degraded;
      return;
    }
  }
  const std::string expected = over ? "over_torque_limit" : recovered ? "ok" : "degraded";
  EXPECT_EQ(status, expected) << where << ", final jump " << r["final_jump_norm"] << " against "
                              << jump_tolerance * scale;
  ++(status == "ok" ? counts.ok : status == "degraded" ? counts.degraded : counts.over);
}

// The cells of a sweep's JSON row by column name.
struct Rows {
  Json doc;
  std::map<std::string, std::size_t> at;
  explicit Rows(const std::string& text) : doc(Json::parse(text)) {
    for (std::size_t c = 0; c < doc["columns"].size(); ++c) at[doc["columns"][c]] = c;
  }
  [[nodiscard]] const Json& cell(std::size_t row, const std::string& column) const {
    return doc["rows"][row][at.at(column)];
  }
};

std::string label(const Json& locked) {
  std::string text;
  for (const Json& j : locked) text += (text.empty() ? "" : "+") + std::to_string(j.get<int>());
  return text;
}

// The done-when test of issue 20: random poses of the Panda (6-D wrench, weights, the issue's
// human limits) and the UR5e (force task), every single fault, all three strategies, the
// built-in torque limits. Every status recomputed from `faults`' JSON; the summary counts are
// the statuses counted; the sweep's per-pose columns are its per-fault rows counted, and those
// rows are the JSON's statuses and jumps.
TEST(HonestStatuses, RandomPandaAndUr5ePosesRecomputedFromTheJson) {
  struct Case {
    const char* name;
    std::string yaml;
  };
  const std::vector<Case> cases = {
      {"panda",
       "robot: panda\nangle_unit: rad\nq: [0, 0, 0, -1.5, 0, 1.5, 0]\n"
       "task: {frame: tool, components: [fx, fy, fz, mx, my, mz], weights: [1, 1, 1, 10, 10, 10]}\n"
       "manipulator: {force: [10, -5, 20, 1.0, -0.5, 0.3]}\n"
       "human: {force: [3, 0, 5, 0.2, 0, 0], limit: [30, 30, 30, 10, 10, 10]}\nfaults: all\n"},
      {"ur5e",
       "robot: ur5e\nangle_unit: rad\nq: [0, -1.7, 1.7, -1.5, -1.5, 0]\n"
       "task: {frame: tool, components: [fx, fy, fz]}\nmanipulator: {force: [50, -50, 20]}\n"
       "human: {force: [5, -5, 2], limit: [10, 10, 10]}\nfaults: all\n"},
  };
  const std::vector<std::string> strategies = {"robot_first", "human_first", "optimal"};
  const int poses = test::cases(10000);
  int degraded = 0;
  for (const Case& c : cases) {
    SCOPED_TRACE(c.name);
    const Scenario s = parse(c.yaml);
    sweep::PoseSpec spec;
    spec.samples = std::to_string(poses);
    spec.seed = "20";
    const sweep::Plan plan(s, spec, false), per_fault(s, spec, true);
    const Rows rows(sweep::run_text(plan, 0, plan.size(), sweep::Format::Json));
    const Rows fault_rows(sweep::run_text(per_fault, 0, per_fault.size(), sweep::Format::Json));
    const std::size_t nf = s.faults.size();
    ASSERT_EQ(rows.doc["rows"].size(), static_cast<std::size_t>(poses));
    ASSERT_EQ(fault_rows.doc["rows"].size(), poses * nf);
    std::map<std::string, Counts> total;
    for (std::size_t i = 0; i < plan.size(); ++i) {
      const std::string where = std::string(c.name) + " pose " + std::to_string(i);
      JointVector q, q_out;
      plan.fill(i, q, q_out);
      Scenario moved = s;
      moved.state.q = q;
      report::Report r = analysis::run(moved);
      analysis::rank_faults(r);
      const Json doc = Json::parse(report::to_json(r, -1));
      ASSERT_EQ(doc["faults"].size(), nf);
      for (const std::string& k : strategies) {
        Counts counts;
        for (const Json& fault : doc["faults"]) check_answer(doc, fault, k, counts, where + " " + label(fault["locked"]) + " " + k);
        const Json& entry = doc["summary"]["strategies"][k];
        EXPECT_EQ(entry["recoverable"], counts.ok) << where << " " << k;
        EXPECT_EQ(entry["degraded"], counts.degraded) << where << " " << k;
        EXPECT_EQ(entry["over_torque_limit"], counts.over) << where << " " << k;
        EXPECT_EQ(entry["failed"], counts.failed) << where << " " << k;
        // The per-fault rows of this pose, counted, are the per-pose row's columns.
        Counts swept;
        for (std::size_t f = 0; f < nf; ++f) {
          const std::string st = fault_rows.cell(i * nf + f, k + "_status");
          ++(st == "ok" ? swept.ok : st == "over_torque_limit" ? swept.over
                                 : (st == "degraded" || st == "iteration_limit") ? swept.degraded
                                                                                 : swept.failed);
        }
        EXPECT_EQ(rows.cell(i, k + "_recoverable"), swept.ok) << where << " " << k;
        EXPECT_EQ(rows.cell(i, k + "_over_torque_limit"), swept.over) << where << " " << k;
        EXPECT_EQ(rows.cell(i, k + "_failed"), swept.failed) << where << " " << k;
        EXPECT_EQ(swept.ok, counts.ok) << where << " " << k;
        EXPECT_EQ(swept.over, counts.over) << where << " " << k;
        EXPECT_EQ(swept.degraded, counts.degraded) << where << " " << k;
        // The worst entry: the sweep's is `faults`'.
        if (entry["worst"].is_null()) {
          EXPECT_TRUE(rows.cell(i, k + "_worst_final_jump").is_null()) << where << " " << k;
        } else {
          EXPECT_EQ(rows.cell(i, k + "_worst_final_jump"), entry["worst"]["final_jump_norm"]) << where << " " << k;
          EXPECT_EQ(rows.cell(i, k + "_worst_locked"), label(entry["worst"]["locked"])) << where << " " << k;
        }
        Counts& sum = total[k];
        sum.ok += counts.ok;
        sum.degraded += counts.degraded;
        sum.over += counts.over;
        sum.failed += counts.failed;
      }
      // Each per-fault row is the JSON's entry of that fault set: status and final jump.
      for (std::size_t f = 0; f < nf; ++f) {
        const std::size_t row = i * nf + f;
        const std::string locked = fault_rows.cell(row, "locked");
        const Json* entry = nullptr;
        for (const Json& fault : doc["faults"]) {
          if (label(fault["locked"]) == locked) entry = &fault;
        }
        ASSERT_NE(entry, nullptr) << where << " " << locked;
        for (const std::string& k : strategies) {
          const Json& r = (*entry)["strategies"][k];
          EXPECT_EQ(fault_rows.cell(row, k + "_status"), r["status"]) << where << " " << locked << " " << k;
          if (r.contains("final_jump_norm")) {
            EXPECT_EQ(fault_rows.cell(row, k + "_final_jump_norm"), r["final_jump_norm"]) << where << " " << locked;
          }
        }
      }
      if (::testing::Test::HasFailure()) return;
    }
    const int answers = poses * static_cast<int>(nf);
    for (const std::string& k : strategies) {
      const Counts& t = total[k];
      std::printf("  %s %-12s of %d answers: %5.1f %% ok, %5.1f %% degraded, %5.1f %% over_torque_limit, %5.1f %% failed\n",
                  c.name, k.c_str(), answers, 100.0 * t.ok / answers, 100.0 * t.degraded / answers,
                  100.0 * t.over / answers, 100.0 * t.failed / answers);
      EXPECT_EQ(t.ok + t.degraded + t.over + t.failed, answers) << k;
    }
    // The property is not vacuous: the paper's strategies leave the motors' limits often,
    // the optimum never; each status the test recomputes occurs.
    for (const char* k : {"robot_first", "human_first"}) {
      EXPECT_GT(total[k].over, answers / 50) << k;
      EXPECT_GT(total[k].ok, 0) << k;
    }
    EXPECT_EQ(total["optimal"].over, 0);
    EXPECT_GT(total["optimal"].ok, 0);
    degraded += total["optimal"].degraded;
  }
  EXPECT_GT(degraded, 0);  // the UR5e's +-10 N human leaves jumps at some poses (the Panda's 30 N none)
}

// The example whose header says robot_first recovers the force only beyond wrist 1's limit:
// `faults` no longer counts it as recoverable, in the table and in the JSON.
TEST(HonestStatuses, FaultsSummaryCountsAnAnswerBeyondTheMotorsAsOverTheLimit) {
  const test::CliRun json = test::run_cli({"faults", kExamples + "/ur5e_urdf_push.yaml", "--format", "json"});
  ASSERT_EQ(json.status, 0) << json.err;
  const Json doc = Json::parse(json.out);
  const Json& rf = doc["summary"]["strategies"]["robot_first"];
  EXPECT_EQ(rf["recoverable"], 0);
  EXPECT_EQ(rf["over_torque_limit"], 1);
  EXPECT_EQ(doc["faults"][0]["strategies"]["robot_first"]["status"], "over_torque_limit");
  EXPECT_EQ(doc["summary"]["strategies"]["optimal"]["recoverable"], 1);
  const test::CliRun table = test::run_cli({"faults", kExamples + "/ur5e_urdf_push.yaml"});
  ASSERT_EQ(table.status, 0) << table.err;
  EXPECT_NE(table.out.find("over_torque_limit"), std::string::npos) << table.out;
  EXPECT_NE(table.out.find("robot_first 0 recoverable, 0 degraded, 1 over the torque limit, 0 failed"), std::string::npos)
      << table.out;
  // CSV carries the status too.
  const test::CliRun csv = test::run_cli({"solve", kExamples + "/ur5e_urdf_push.yaml", "--format", "csv"});
  ASSERT_EQ(csv.status, 0) << csv.err;
  EXPECT_NE(csv.out.find("\n3,robot_first,over_torque_limit,"), std::string::npos) << csv.out;
}

// ---- rankings that ignore rounding --------------------------------------------------------------

// A fault table built by hand: optimal's final jumps and the jumps at the fault as given.
report::Report table_of(const std::vector<double>& finals, const std::vector<double>& jumps) {
  report::Report r;
  r.task.components = {Component::Fx, Component::Fy, Component::Fz};
  r.task_force = TaskVector::Zero(3);
  for (std::size_t i = 0; i < finals.size(); ++i) {
    report::FaultReport f;
    f.faults = FaultSet{static_cast<int>(i)};
    Result res;
    res.strategy = Strategy::Optimal;
    res.status = Status::Ok;
    res.final_jump_norm = finals[i];
    res.jump_at_fault_norm = jumps[i];
    f.results.push_back(res);
    f.messages.emplace_back();
    r.faults.push_back(f);
  }
  return r;
}

std::vector<int> order(const report::Report& r) {
  std::vector<int> out;
  for (const report::FaultReport& f : r.faults) out.push_back(f.faults.joints().front() + 1);
  return out;
}

TEST(Ranking, FinalJumpsWithinTheTieToleranceRankByTheJumpAtTheFault) {
  // Joints 1-3 recovered to rounding noise, 4 and 5 apart by far more than the tolerance
  // (1e-7 (1 + |F| + |dF0|), about 5e-7 here), 6 and 7 within it of each other.
  report::Report r = table_of({2e-15, 1e-15, 0.0, 5.0, 5.001, 3.0, 3.0 + 1e-7}, {1, 3, 2, 4, 0.5, 1, 2});
  analysis::rank_faults(r);
  EXPECT_EQ(order(r), (std::vector<int>{5, 4, 7, 6, 2, 3, 1}));
  // The worst of the summary is the ranking's first; within a tie of noise it is the one with
  // the largest jump at the fault, as the ranking chooses it (not the largest noise).
  ASSERT_TRUE(r.summary);
  EXPECT_EQ(r.summary->strategies[0].worst, FaultSet{4});
  report::Report noise = table_of({2e-15, 1e-15, 0.0}, {1, 3, 2});
  analysis::rank_faults(noise);
  EXPECT_EQ(order(noise), (std::vector<int>{2, 3, 1}));
  EXPECT_EQ(noise.summary->strategies[0].worst, FaultSet{1});  // joint 2, 0-based 1
  // The same order whatever the order of the input.
  report::Report reversed = table_of({0.0, 1e-15, 2e-15}, {2, 3, 1});
  analysis::rank_faults(reversed);
  EXPECT_EQ(order(reversed), (std::vector<int>{2, 1, 3}));  // jumps 3, 2, 1
  // A run is tied to its largest member: each within the tolerance of the next, the last not
  // of the first, so the last starts a run of its own (the order is still a total order).
  const double t = 1e-7 * (1.0 + 0.0 + 1.0);
  report::Report chain = table_of({1.0, 1.0 - 0.6 * t, 1.0 - 1.2 * t}, {1, 1, 1});
  chain.faults[0].results[0].jump_at_fault_norm = 0.5;  // smaller: it would go last in its run
  chain.faults[2].results[0].jump_at_fault_norm = 1.0;
  analysis::rank_faults(chain);
  EXPECT_EQ(order(chain), (std::vector<int>{2, 1, 3}));
  // tie_tolerance 0: the jump tolerance (1e-9) still makes noise a tie.
  report::Report exact = table_of({2e-15, 1e-15, 0.0, 1e-6}, {1, 3, 2, 0.1});
  exact.tie_tolerance = 0.0;
  analysis::rank_faults(exact);
  EXPECT_EQ(order(exact), (std::vector<int>{4, 2, 3, 1}));
}

// The Panda (6-D task, weights [1, 1, 1, 10, 10, 10], the human within 30 N and 10 N m):
// the optimum recovers every single fault, its final jumps are rounding noise, and `faults`
// must list the fault sets by their jump at the fault (the documented tie rule), not by the noise.
TEST(Ranking, AllRecoveredFaultsOfThePandaRankByTheJumpAtTheFault) {
  const fs::path dir = test::scratch_dir("statuses_rank");
  const fs::path file = write(dir, "panda.yaml",
                              "robot: panda\nangle_unit: deg\nq: [15, 10, -10, -120, 10, 130, 50]\n"
                              "task: {frame: tool, components: [fx, fy, fz, mx, my, mz], weights: [1, 1, 1, 10, 10, 10]}\n"
                              "manipulator: {force: [10, -5, 20, 1.0, -0.5, 0.3]}\n"
                              "human: {force: [3, 0, 5, 0.2, 0, 0], limit: [30, 30, 30, 10, 10, 10]}\n"
                              "faults: all\n");
  const test::CliRun run = test::run_cli({"faults", file.string(), "--format", "json"});
  ASSERT_EQ(run.status, 0) << run.err;
  const Json doc = Json::parse(run.out);
  ASSERT_EQ(doc["faults"].size(), 7u);
  bool noise = false;
  for (const Json& f : doc["faults"]) {
    EXPECT_EQ(f["strategies"]["optimal"]["status"], "ok") << f["locked"];
    noise = noise || f["strategies"]["optimal"]["final_jump_norm"].get<double>() != 0.0;
  }
  EXPECT_TRUE(noise) << "the case no longer shows rounding noise in the final jumps";
  std::vector<double> jumps;
  for (const Json& f : doc["faults"]) jumps.push_back(f["jump_at_fault_norm"]);
  for (std::size_t k = 1; k < jumps.size(); ++k) {
    EXPECT_GE(jumps[k - 1], jumps[k]) << "fault " << doc["faults"][k]["locked"] << " after "
                                      << doc["faults"][k - 1]["locked"];
  }
  EXPECT_EQ(doc["summary"]["strategies"]["optimal"]["worst"]["locked"], doc["faults"][0]["locked"]);
  fs::remove_all(dir);
}

// ---- the scenario's policies, applied by the library ----------------------------------------------

// A straight 2R arm (both links along x at q = 0) asked to push along itself: the arm cannot
// make that force at q2 = 0, it can once the elbow bends.
const std::string kStraight2R =
    "robot:\n  name: straight-2r\n  convention: standard\n  joints:\n"
    "    - {type: revolute, a: 0.5, alpha: 0, d: 0}\n"
    "    - {type: revolute, a: 0.4, alpha: 0, d: 0}\n"
    "angle_unit: deg\nq: [0, 0]\ntask: {frame: base, components: [fx, fy]}\n"
    "manipulator: {force: [10, 0]}\nhuman: {force: [0, 0], limit: [20, 20]}\nfaults: all\n";

TEST(Policies, OnUnreachableErrorIsTheLibrarysForEveryRun) {
  const Scenario warn = parse(kStraight2R);
  const Scenario error = parse(kStraight2R + "on_unreachable: error\n");
  // warn: the answers, with the warning.
  const report::Report r = analysis::run(warn);
  ASSERT_TRUE(r.force_unreachable);
  ASSERT_FALSE(r.warnings.empty());
  EXPECT_NE(r.warnings.front().find("manipulator.force: the arm cannot make this force"), std::string::npos);
  // error (the file) or strict (the front end): ScenarioError at manipulator.force, from run and before_fault.
  for (const auto& [scenario, strict, why] :
       {std::tuple{&error, false, "(on_unreachable: error)"}, std::tuple{&warn, true, "(--strict)"}}) {
    analysis::Policy policy;
    policy.strict = strict;
    for (int k = 0; k < 2; ++k) {
      try {
        (void)(k == 0 ? analysis::run(*scenario, policy) : analysis::before_fault(*scenario, policy));
        ADD_FAILURE() << "no error " << why;
      } catch (const ScenarioError& e) {
        EXPECT_EQ(e.key(), "manipulator.force");
        EXPECT_EQ(e.line(), 10);
        EXPECT_NE(e.problem().find(why), std::string::npos) << e.what();
      }
    }
  }
  // before_fault: the state and its warnings, no fault sets.
  const report::Report state = analysis::before_fault(warn);
  EXPECT_TRUE(state.faults.empty());
  EXPECT_EQ(state.warnings, r.warnings);
  // A bent elbow makes the force: no error, no warning.
  Scenario bent = error;
  bent.state.q[1] = 0.5;
  EXPECT_TRUE(analysis::run(bent).warnings.empty());
}

// Issue 26 row 8: `ftforce sweep` printed `ok` and a jump of 0 at the straight pose under
// `on_unreachable: error`. Now that pose is a row with the status force_unreachable and no
// answers (so does --strict), a warning counts the poses; `solve` and `faults` refuse the file.
TEST(Policies, SweepSolveAndFaultsApplyOnUnreachable) {
  const fs::path dir = test::scratch_dir("statuses_policies");
  const std::string error = write(dir, "error.yaml", kStraight2R + "on_unreachable: error\n").string();
  const std::string warn = write(dir, "warn.yaml", kStraight2R).string();
  test::expect_cli_error({"solve", error}, {"error.yaml:10: manipulator.force:", "(on_unreachable: error)"});
  test::expect_cli_error({"faults", error}, {"error.yaml:10: manipulator.force:", "(on_unreachable: error)"});
  test::expect_cli_error({"faults", warn, "--strict"}, {"manipulator.force:", "(--strict)"});
  const auto lines_of = [](const std::string& text) {
    std::vector<std::string> out;
    std::istringstream in(text);
    for (std::string line; std::getline(in, line);) out.push_back(line);
    return out;
  };
  struct Run {
    std::vector<std::string> args;
    bool unreachable_is_error;
  };
  for (const Run& run : {Run{{"sweep", error, "--grid", "2:0:30:3"}, true},
                         Run{{"sweep", warn, "--grid", "2:0:30:3", "--strict"}, true},
                         Run{{"sweep", warn, "--grid", "2:0:30:3"}, false}}) {
    const test::CliRun out = test::run_cli(run.args);
    ASSERT_EQ(out.status, 0) << test::describe(run.args, out);
    const std::vector<std::string> rows = lines_of(out.out);
    ASSERT_EQ(rows.size(), 4u) << out.out;
    EXPECT_EQ(rows[0],
              "pose,q1,q2,rank,status,fault_sets,worst_jump_at_fault,worst_jump_at_fault_locked,"
              "robot_first_worst_final_jump,robot_first_worst_locked,robot_first_recoverable,"
              "robot_first_over_torque_limit,robot_first_failed,human_first_worst_final_jump,"
              "human_first_worst_locked,human_first_recoverable,human_first_over_torque_limit,human_first_failed,"
              "optimal_worst_final_jump,optimal_worst_locked,optimal_recoverable,optimal_over_torque_limit,"
              "optimal_failed");
    if (run.unreachable_is_error) {
      EXPECT_EQ(rows[1], "0,0,0,,force_unreachable,2,,,,,0,0,2,,,0,0,2,,,0,0,2") << test::describe(run.args, out);
    } else {
      EXPECT_EQ(rows[1].rfind("0,0,0,1,ok,2,", 0), 0u) << rows[1];
    }
    EXPECT_NE(rows[2].find(",ok,"), std::string::npos) << rows[2];  // q2 = 15: the force is made
    EXPECT_EQ(test::count_lines(out.err), 1) << out.err;
    EXPECT_NE(out.err.find("ftforce: warning: manipulator.force: the arm cannot make this force at 1 of 3 poses "
                           "(the first: pose 0)"),
              std::string::npos)
        << out.err;
    EXPECT_NE(out.err.find(run.unreachable_is_error ? "status force_unreachable and no answers" : "the part it makes"),
              std::string::npos)
        << out.err;
  }
  // --per-fault: the pose's rows carry the status per strategy.
  const std::vector<std::string> args = {"sweep", error, "--grid", "2:0:30:3", "--per-fault"};
  const test::CliRun per_fault = test::run_cli(args);
  ASSERT_EQ(per_fault.status, 0) << per_fault.err;
  const std::vector<std::string> rows = lines_of(per_fault.out);
  ASSERT_EQ(rows.size(), 7u) << per_fault.out;
  EXPECT_EQ(rows[1], "0,0,0,1,,,force_unreachable,,force_unreachable,,force_unreachable");
  EXPECT_EQ(rows[2], "0,0,0,2,,,force_unreachable,,force_unreachable,,force_unreachable");
  fs::remove_all(dir);
}

// The library's sweep with a strict policy: the outcome of an unreachable pose, and every
// other pose as without it.
TEST(Policies, AnalysisSweepMarksUnreachablePosesUnderTheErrorPolicy) {
  const Scenario s = parse(kStraight2R);
  analysis::PoseSource poses;
  poses.count = 3;
  poses.fill = [&](std::size_t index, JointVector& q, JointVector& q_out) {
    q = s.state.q;
    q[1] = 0.25 * static_cast<double>(index);
    q_out = q;
  };
  for (bool strict : {false, true}) {
    analysis::SweepOptions options;
    options.threads = 2;
    options.policy.strict = strict;
    std::vector<analysis::PoseOutcome> out;
    (void)analysis::sweep(s, s.faults, poses, [&](const analysis::PoseOutcome& p) { out.push_back(p); }, options);
    ASSERT_EQ(out.size(), 3u);
    EXPECT_TRUE(out[0].force_unreachable);
    EXPECT_EQ(out[0].status, strict ? Status::ForceUnreachable : Status::Ok);
    for (Status st : out[0].statuses) EXPECT_EQ(st, strict ? Status::ForceUnreachable : Status::Ok);
    for (std::size_t i = 1; i < 3; ++i) {
      EXPECT_FALSE(out[i].force_unreachable) << i;
      EXPECT_EQ(out[i].status, Status::Ok) << i;
    }
  }
  EXPECT_STREQ(to_string(Status::ForceUnreachable), "force_unreachable");
  EXPECT_STREQ(to_string(Status::OverTorqueLimit), "over_torque_limit");
}

}  // namespace
}  // namespace ftforce
