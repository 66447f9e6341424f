// test_simulation_bad_days.cpp — `ftforce simulate` and ftforce::sim::simulate on the inputs
// of issue 26 that once crashed, ran on with garbage or ignored Ctrl-C: a run shorter than two
// steps, a fault or a detection after the last step, a hold too stiff for the step or a step
// too long for the model (MuJoCo's warnings, non-finite or diverging state), a pose near a
// singularity, a weld on a force task, on_unreachable: error, the summary's memory, SIGINT.
// Each case first reproduced on the build of round 3's start (the shapes), then fixed.
// Children are this test's own; files live in fresh temporary folders.
#include "counting_heap.hpp"  // the counters only (the replacements live in test_bvls.cpp)
#include "support/cli.hpp"

#include "ftforce/scenario.hpp"
#include "ftforce/simulation.hpp"
#include "ftforce/solver.hpp"

#include <gtest/gtest.h>

#include <fcntl.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cmath>
#include <csignal>
#include <filesystem>
#include <fstream>
#include <string>
#include <thread>
#include <vector>

namespace {

namespace fs = std::filesystem;
namespace sim = ftforce::sim;
using ftforce::Scenario;

#define REQUIRE_MUJOCO() \
  if (!sim::available()) GTEST_SKIP() << "built without MuJoCo (FTFORCE_WITH_MUJOCO=OFF)"

// The paper's Case II with `simulation` as its section.
std::string case_two(const std::string& simulation) {
  return "robot: puma560\nangle_unit: deg\nq: [25, 60, 10, 0, 0, 0]\n"
         "task: {frame: tool, components: [fx, fy, fz], joints: [1, 2, 3]}\n"
         "manipulator: {force: [45, 70, 5]}\nhuman: {force: [5, 10, 5], limit: [20, 20, 20]}\nfaults: [[2]]\n"
         "simulation:\n" +
         simulation;
}

// A planar 2R arm (links 0.5 and 0.4 m) in the base frame, without gravity.
std::string two_r(const std::string& q, const std::string& force, const std::string& rest) {
  return "robot:\n  name: two-r\n  convention: standard\n  joints:\n"
         "    - {name: j1, type: revolute, a: 0.5, alpha: 0, d: 0, offset: 0, mass: 1.0, com: [-0.25, 0, 0]}\n"
         "    - {name: j2, type: revolute, a: 0.4, alpha: 0, d: 0, offset: 0, mass: 1.0, com: [-0.2, 0, 0]}\n"
         "angle_unit: deg\nq: " + q + "\ntask: {frame: base, components: [fx, fy]}\nmanipulator: {force: " + force +
         "}\nhuman: {force: [1, 1], limit: [20, 20]}\nfaults: [[2]]\ngravity: false\n" + rest;
}

Scenario scenario_of(const std::string& yaml) { return ftforce::load_scenario_string(yaml, "test.yaml", ""); }

// A scenario file in a fresh folder, for the CLI.
struct ScenarioFile {
  fs::path dir;
  fs::path path;
  ScenarioFile(const std::string& name, const std::string& yaml) : dir(ftforce::test::scratch_dir(name)) {
    path = dir / "s.yaml";
    std::ofstream(path) << yaml;
  }
  ~ScenarioFile() { fs::remove_all(dir); }
};

std::string error_of(const Scenario& s) {
  try {
    (void)sim::simulate(s);
  } catch (const sim::SimulationError& e) {
    return e.what();
  }
  return "";
}

bool has_warning(const sim::Outcome& o, const std::string& fragment) {
  for (const std::string& w : o.warnings) {
    if (w.find(fragment) != std::string::npos) return true;
  }
  return false;
}

TEST(SimulationBadDay, ARunShorterThanTwoStepsIsAnErrorNotACrash) {
  REQUIRE_MUJOCO();
  // Row 1: duration < timestep / 2 segfaulted (no step was simulated, the summary read one).
  const ScenarioFile file("sim_short", case_two("  duration: 0.001\n  timestep: 0.01\n  fault: {joints: [2], at: 0.0005}\n"));
  ftforce::test::expect_cli_error({"simulate", file.path.string(), "--summary"},
                                  {"shorter than two timesteps", "0.001 s", "0.01 s"});
  const std::string message = error_of(scenario_of(case_two("  duration: 0.012\n  timestep: 0.01\n  fault: {joints: [2], at: 0.005}\n")));
  EXPECT_NE(message.find("shorter than two timesteps"), std::string::npos) << message;
}

TEST(SimulationBadDay, AFaultOrADetectionAfterTheLastStepIsAnError) {
  REQUIRE_MUJOCO();
  // Row 13: a 2 s run with a 10 s detection delay said `ok`, settling 0.001 s, for an
  // uncompensated 40.5 N jump; a 2-step run whose fault never acted said jump 0 and ok.
  std::string message = error_of(scenario_of(case_two("  duration: 2.0\n  fault: {joints: [2], at: 0.5}\n  detection_delay: 10\n")));
  EXPECT_NE(message.find("detection_delay 10 s"), std::string::npos) << message;
  EXPECT_NE(message.find("never compensates"), std::string::npos) << message;
  message = error_of(scenario_of(case_two("  duration: 0.002\n  fault: {joints: [2], at: 0.0015}\n")));
  EXPECT_NE(message.find("never acts"), std::string::npos) << message;
  // The detection at the last step still compensates for that step: accepted.
  EXPECT_EQ(error_of(scenario_of(case_two("  duration: 0.02\n  fault: {joints: [2], at: 0.005}\n  detection_delay: 0.014\n"))), "");
  const ScenarioFile file("sim_delay", case_two("  duration: 2.0\n  fault: {joints: [2], at: 0.5}\n  detection_delay: 10\n"));
  ftforce::test::expect_cli_error({"simulate", file.path.string()}, {"detection_delay", "never compensates"});
  // A human who reacts after the end is legal but named.
  const sim::Outcome o = sim::simulate(scenario_of(
      case_two("  duration: 0.6\n  fault: {joints: [2], at: 0.5}\n  human: {reaction_time: 0.5}\n")));
  EXPECT_TRUE(has_warning(o, "after the last step")) << (o.warnings.empty() ? "" : o.warnings.front());
  // So is a switch-on ramp longer than the run after the detection (100 s in a 1 s run: the
  // summary's end would be a partial compensation), and the default 20 ms ramp is not.
  const sim::Outcome slow = sim::simulate(scenario_of(
      case_two("  duration: 1.0\n  fault: {joints: [2], at: 0.5}\n  controller: {ramp: 100}\n")));
  EXPECT_TRUE(has_warning(slow, "controller.ramp 100 s outlasts the run after the detection"))
      << (slow.warnings.empty() ? "" : slow.warnings.back());
  const sim::Outcome quick = sim::simulate(scenario_of(case_two("  duration: 1.0\n  fault: {joints: [2], at: 0.5}\n")));
  EXPECT_FALSE(has_warning(quick, "outlasts"));
  // A ramp that ends at the last step reaches its full torque there: no warning either.
  const sim::Outcome exact = sim::simulate(scenario_of(
      case_two("  duration: 0.6\n  fault: {joints: [2], at: 0.5}\n  controller: {ramp: 0.089}\n")));
  EXPECT_FALSE(has_warning(exact, "outlasts"));
}

TEST(SimulationBadDay, AnUnstableRunStopsWithExitTwoNamingTheTimeAndAHint) {
  REQUIRE_MUJOCO();
  // Row 4 and issue 27 row 1: MuJoCo warned, reset its state and the run went on; exit 0 with
  // jump_at_fault 0 and force_before [-15, 31, -32] (a hold of 1e30), or a final jump of 1e7 N
  // (timestep 0.01 on Case II).
  for (const std::string& section :
       {std::string("  hold: {type: point, stiffness: 1.0e30}\n  fault: {joints: [2], at: 0.5}\n"),
        std::string("  timestep: 0.01\n  hold: {type: point, stiffness: 1.0e12}\n  fault: {joints: [2], at: 0.5}\n")}) {
    const ScenarioFile file("sim_unstable", case_two("  duration: 2.0\n" + section));
    ftforce::test::expect_cli_error({"simulate", file.path.string(), "--summary", "--format", "json"},
                                    {"unstable at t = ", "smaller timestep", "lower hold or brake stiffness"});
    ftforce::test::expect_cli_error({"simulate", file.path.string()}, {"unstable at t = "});
  }
}

TEST(SimulationBadDay, TheLongestDocumentedTimestepRunsCaseTwoRight) {
  REQUIRE_MUJOCO();
  // Issue 27 row 1: the docs promise a timestep in (0, 0.01] s; at 0.01 Case II diverged to
  // 1e7 N (its hold's mode was too fast for the step). The hold's mode is now slowed to what
  // the step resolves: the jump is dF0 and the end the strategy's.
  const Scenario s = scenario_of(case_two("  duration: 2.0\n  timestep: 0.01\n  fault: {joints: [2], at: 0.5}\n"));
  ftforce::Solver solver(s.chain, s.task, s.options);
  ftforce::Result r;
  solver.solve(s.state, ftforce::FaultSet{1}, ftforce::Strategy::RobotFirst, r);
  const sim::Outcome o = sim::simulate(s);
  const double scale = r.jump_at_fault.norm();
  EXPECT_LT((o.summary.jump_at_fault - Eigen::VectorXd(r.jump_at_fault)).norm(), 0.02 * scale);
  EXPECT_LT((o.summary.final_jump - Eigen::VectorXd(r.final_jump)).norm(), 0.02 * scale);
  EXPECT_TRUE(std::isfinite(o.summary.settling_time));
}

TEST(SimulationBadDay, APoseNearASingularityIsWarnedAsSolveWarns) {
  REQUIRE_MUJOCO();
  // Row 9: q2 = 1e-6 deg on a 2R arm: static_jump_at_fault 1e9 N and no warning.
  const sim::Outcome o = sim::simulate(scenario_of(
      two_r("[30, 1.0e-6]", "[3, 5]", "simulation:\n  duration: 0.4\n  gravity: false\n  fault: {joints: [2], at: 0.2}\n")));
  EXPECT_TRUE(has_warning(o, "near a singularity: J_task has condition number")) << o.warnings.size();
  // Away from it: no such warning.
  const sim::Outcome away = sim::simulate(scenario_of(
      two_r("[30, 60]", "[3, 5]", "simulation:\n  duration: 0.4\n  gravity: false\n  fault: {joints: [2], at: 0.2}\n")));
  EXPECT_FALSE(has_warning(away, "singularity"));
}

TEST(SimulationBadDay, AWeldOnAForceTaskThatStartsOffTheCommandedForceIsWarned) {
  REQUIRE_MUJOCO();
  // Row 18: a weld on a force-only 2R task carried [0.06, 3.7] N for a commanded [4, 6] N,
  // silently: a weld also takes the moment the force task leaves free.
  const sim::Outcome weld = sim::simulate(scenario_of(two_r(
      "[30, 60]", "[3, 5]", "simulation:\n  duration: 0.4\n  gravity: false\n  hold: {type: weld}\n  fault: {joints: [2], at: 0.2}\n")));
  ASSERT_GT((weld.summary.force_before - Eigen::Vector2d(4, 6)).norm(), 0.5);
  EXPECT_TRUE(has_warning(weld, "before the fault the hold carries")) << weld.warnings.size();
  EXPECT_TRUE(has_warning(weld, "use hold: point"));
  // The point hold carries it, unwarned.
  const sim::Outcome point = sim::simulate(scenario_of(
      two_r("[30, 60]", "[3, 5]", "simulation:\n  duration: 0.4\n  gravity: false\n  fault: {joints: [2], at: 0.2}\n")));
  EXPECT_LT((point.summary.force_before - Eigen::Vector2d(4, 6)).norm(), 0.05);
  EXPECT_FALSE(has_warning(point, "the hold carries"));
}

TEST(SimulationBadDay, OnUnreachableErrorStopsTheSimulationAsItStopsSolve) {
  REQUIRE_MUJOCO();
  // Issue 26 row 8 (simulate's part): a straight 2R arm cannot push along itself; simulate ran
  // with force_before [0, 0]. With on_unreachable: error it is the same error as solve's.
  const std::string section = "simulation:\n  duration: 0.4\n  gravity: false\n  fault: {joints: [2], at: 0.2}\n";
  const std::string error_yaml = two_r("[0, 0]", "[10, 0]", "on_unreachable: error\n" + section);
  const ScenarioFile file("sim_unreachable", error_yaml);
  ftforce::test::expect_cli_error({"simulate", file.path.string()}, {"cannot make this force", "on_unreachable: error"});
  ftforce::test::expect_cli_error({"solve", file.path.string()}, {"cannot make this force"});
  // The same policy function of the library (analysis::before_fault): the same line, at the
  // file's line of manipulator.force.
  const ftforce::test::CliRun simulated = ftforce::test::run_cli({"simulate", file.path.string(), "--summary"});
  const ftforce::test::CliRun solved = ftforce::test::run_cli({"solve", file.path.string()});
  EXPECT_EQ(simulated.err, solved.err);
  EXPECT_NE(simulated.err.find(":10: manipulator.force: "), std::string::npos) << simulated.err;
  // Without it: a warning, as solve gives.
  const sim::Outcome o = sim::simulate(scenario_of(two_r("[0, 0]", "[10, 0]", section)));
  EXPECT_TRUE(has_warning(o, "cannot make this force"));
}

TEST(SimulationBadDay, TheSummaryAloneKeepsNoSeries) {
  REQUIRE_MUJOCO();
  // Row 12: --summary kept every step (10^6 steps: 347 MB). Without the series a run makes
  // the same heap calls whatever its length (2,000 or 20,000 steps) (the model and the summary's record are made
  // once), and its summary is the full run's.
  // (Both long enough for every event of Case II: the human at their limit at 1.36 s.)
  const Scenario shorter = scenario_of(case_two("  duration: 2.0\n  fault: {joints: [2], at: 0.5}\n"));
  const Scenario longer = scenario_of(case_two("  duration: 20.0\n  fault: {joints: [2], at: 0.5}\n"));
  sim::RunOptions summary_only;
  summary_only.keep_series = false;
  const auto heap_calls = [&](const Scenario& s) {
    ftforce::heap::calls = 0;
    ftforce::heap::counting = true;
    const sim::Outcome o = sim::simulate(s, summary_only);
    ftforce::heap::counting = false;
    EXPECT_TRUE(o.samples.empty());
    return ftforce::heap::calls.load();
  };
  const long calls_short = heap_calls(shorter);
  const long calls_long = heap_calls(longer);
  EXPECT_GT(calls_short, 0);
  EXPECT_EQ(calls_long, calls_short) << "heap calls grow with the number of steps";
  const sim::Outcome full = sim::simulate(longer);
  const sim::Outcome alone = sim::simulate(longer, summary_only);
  EXPECT_EQ(full.samples.size(), 20000u);
  EXPECT_EQ(sim::summary_json(alone), sim::summary_json(full));
}

// Starts `ftforce simulate ARGS` as a child with stdout and stderr in `dir`; with SIGINT
// ignored when `ignore_sigint` (as a shell's background job starts).
pid_t start_cli(const std::vector<std::string>& args, const fs::path& dir, bool ignore_sigint) {
  std::vector<std::string> strings = {FTFORCE_CLI};
  strings.insert(strings.end(), args.begin(), args.end());
  std::vector<char*> argv;
  for (std::string& s : strings) argv.push_back(s.data());
  argv.push_back(nullptr);
  const fs::path out = dir / "stdout", err = dir / "stderr";
  const pid_t pid = ::fork();
  if (pid == 0) {
    const int o = ::open(out.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0600);
    const int e = ::open(err.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0600);
    if (o < 0 || e < 0 || ::dup2(o, 1) < 0 || ::dup2(e, 2) < 0) ::_exit(127);
    if (ignore_sigint) ::signal(SIGINT, SIG_IGN);
    ::execv(argv[0], argv.data());
    ::_exit(127);
  }
  return pid;
}

// True once the child catches SIGINT (its handler is installed: /proc's SigCgt mask), or
// after `limit`.
bool catches_sigint(pid_t pid, std::chrono::seconds limit) {
  const auto start = std::chrono::steady_clock::now();
  while (std::chrono::steady_clock::now() - start < limit) {
    std::ifstream status("/proc/" + std::to_string(pid) + "/status");
    std::string line;
    while (std::getline(status, line)) {
      if (line.rfind("SigCgt:", 0) != 0) continue;
      const unsigned long long mask = std::stoull(line.substr(7), nullptr, 16);
      if ((mask >> (SIGINT - 1)) & 1ull) return true;
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  }
  return false;
}

// Waits up to `limit` for the child; its status, or -1 (killed) when it did not end.
int wait_for(pid_t pid, std::chrono::seconds limit, double& seconds) {
  const auto start = std::chrono::steady_clock::now();
  int status = 0;
  pid_t waited = 0;
  while ((waited = ::waitpid(pid, &status, WNOHANG)) == 0 && std::chrono::steady_clock::now() - start < limit) {
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  }
  seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  if (waited == 0) {
    ::kill(pid, SIGKILL);
    ::waitpid(pid, &status, 0);
    return -1;
  }
  return status;
}

TEST(SimulationBadDay, SigintStopsTheRunWith130AndNoOutputFile) {
  REQUIRE_MUJOCO();
  // Row 5 (simulate's part): SIGINT to a 10^6-step run was ignored (a background job starts
  // with SIGINT ignored, and simulate installed no handler). Now: exit 130 within a second or
  // two of the signal, at any point of the run, "interrupted at t = ..." and no --output file.
  const ScenarioFile file("sim_sigint", case_two("  duration: 1000\n  fault: {joints: [2], at: 0.5}\n"));
  for (const bool ignored : {false, true}) {
    for (const int delay_ms : {0, 500}) {
      const fs::path out = file.dir / "out.json";
      const pid_t pid = start_cli({"simulate", file.path.string(), "--summary", "--format", "json", "--output", out.string()},
                                  file.dir, ignored);
      ASSERT_GT(pid, 0);
      // From its handler on (before it a default SIGINT ends the process by the signal): the
      // delays put the signal into the loading and into the run.
      EXPECT_TRUE(catches_sigint(pid, std::chrono::seconds(20)));
      std::this_thread::sleep_for(std::chrono::milliseconds(delay_ms));
      ASSERT_EQ(::kill(pid, SIGINT), 0);
      double seconds = 0.0;
      const int status = wait_for(pid, std::chrono::seconds(20), seconds);
      ASSERT_NE(status, -1) << "simulate did not stop within 20 s of SIGINT (SIGINT ignored: " << ignored << ")";
      const std::string err = ftforce::test::read_file(file.dir / "stderr");
      ASSERT_TRUE(WIFEXITED(status)) << err;
      EXPECT_EQ(WEXITSTATUS(status), 130) << err;
      EXPECT_LT(seconds, 5.0);
      EXPECT_FALSE(fs::exists(out));
      EXPECT_TRUE(ftforce::test::read_file(file.dir / "stdout").empty());
      EXPECT_NE(err.find("ftforce: interrupted "), std::string::npos) << err;
      EXPECT_NE(err.find("no output file written"), std::string::npos) << err;
    }
  }
}

}  // namespace
