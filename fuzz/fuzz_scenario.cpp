// fuzz/fuzz_scenario.cpp — libFuzzer target: scenario text (YAML) through the parser, and
// every scenario that parses through what `ftforce solve` does next: one Solver, set_state,
// solve of every fault set by every strategy, analysis::run and the three renderings.
//
// A bug is: an exception other than the documented ones escaping (the parser throws only
// ScenarioError; Solver construction and analysis::run also std::invalid_argument, and
// analysis::run a ScenarioError where the scenario's policies make the state an error
// (on_unreachable: error, an overflowing state); a status < 0 is reported, not thrown; the
// renderings nothing), a crash or sanitizer report, a hang, or a
// broken invariant below (then a one-line "fuzz_scenario: invariant: ..." on stderr and
// __builtin_trap()).
//
// File system: a relative URDF path is resolved against base_dir by the parser
// (src/scenario_robot.cpp, urdf_robot: `base_dir / path` when the path is relative and
// base_dir is not empty), so base_dir is a directory that does not exist: every URDF load
// fails cleanly with "no such file" (also for "../x": the kernel resolves "..", it does not
// strip it). An absolute path bypasses base_dir; inputs whose robot.urdf is absolute
// (/dev/zero, /dev/stdin would hang) are skipped before the parser sees them.
//
// Every finding of docs/testing.md is fixed and its input is a seed now;
// FTFORCE_FUZZ_ONE_LINE=1 also checks that errors are one line (finding 5).
#include "ftforce/analysis.hpp"
#include "ftforce/input.hpp"
#include "ftforce/report.hpp"
#include "ftforce/scenario.hpp"
#include "ftforce/solver.hpp"

#include <nlohmann/json.hpp>
#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <optional>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

#define FTFORCE_FUZZ_TARGET "fuzz_scenario"  // the name invariant.hpp prints
#include "invariant.hpp"

namespace {

constexpr std::size_t kMaxInput = 64 * 1024;
// The same cap as the file readers' (ftforce/input.hpp): an input the CLI would refuse to
// read is not one the loaders need to survive.
static_assert(kMaxInput <= ftforce::kDefaultMaxInputBytes);
constexpr const char* kBaseDir = "/nonexistent-ftforce-fuzz-dir";
constexpr const char* kSource = "fuzz.yaml";

// True when the input names an absolute robot.urdf path (the parser would open it as is).
// Mirrors sections::read_robot / urdf_robot: the (first) document -> key "robot" (a map) ->
// key "urdf" (a scalar). The parser rejects a file of several documents before it looks at
// the robot, so the first document is all that matters. YAML::Load, not LoadAll (yaml-cpp
// 0.7's LoadAll loops forever on a stray ',': finding 1 of docs/testing.md).
bool opens_absolute_path(const std::string& text) {
  // No '/' and no '\' (an escape such as "\x2f" or "\/"): no scalar can start with '/'.
  if (text.find('/') == std::string::npos && text.find('\\') == std::string::npos) return false;
  YAML::Node document;
  try {
    document = YAML::Load(text);
  } catch (const YAML::Exception&) {
    return false;  // the parser rejects it before looking at any path
  }
  if (!document.IsMap()) return false;
  for (const auto& top : document) {
    if (!top.first.IsScalar() || top.first.Scalar() != "robot" || !top.second.IsMap()) continue;
    for (const auto& entry : top.second) {
      if (entry.first.IsScalar() && entry.first.Scalar() == "urdf" && entry.second.IsScalar() &&
          !entry.second.Scalar().empty() && entry.second.Scalar().front() == '/') {
        return true;
      }
    }
  }
  return false;
}

template <class V>
bool finite(const V& v) {
  return v.allFinite();
}

template <class V>
bool no_nan(const V& v) {
  for (Eigen::Index i = 0; i < v.size(); ++i) {
    if (std::isnan(v[i])) return false;
  }
  return true;
}

// The largest finite magnitude a scenario states (q, forces, torques, limits, DH lengths,
// masses, centres of mass). Beyond ~1e150 products overflow to inf legitimately in any
// double arithmetic; the finiteness invariants only hold below that (see kMaxMagnitude).
double magnitude(const ftforce::Scenario& s) {
  double m = 0.0;
  const auto take = [&m](double v) {
    if (std::isfinite(v)) m = std::max(m, std::abs(v));
  };
  const auto take_all = [&take](const auto& v) {
    for (Eigen::Index i = 0; i < v.size(); ++i) take(v[i]);
  };
  for (const ftforce::Joint& j : s.chain.joints()) {
    take_all(j.before.translation());
    take_all(j.after.translation());
    take(j.offset);
    take(j.q_min);
    take(j.q_max);
    take(j.torque_min);
    take(j.torque_max);
    if (j.inertial) {
      take(j.inertial->mass);
      take_all(j.inertial->com);
    }
  }
  take_all(s.state.q);
  take_all(s.state.torque);
  take_all(s.state.manipulator_force);
  take_all(s.state.human_force);
  take_all(s.state.human_min);
  take_all(s.state.human_max);
  take_all(s.options.torque_min);
  take_all(s.options.torque_max);
  return m;
}
// Below this every intermediate (products of a few magnitudes, sums of seven) is finite.
constexpr double kMaxMagnitude = 1e60;

// The documented shape of a parsed Scenario (scenario.hpp: "everything a Solver needs").
void check_scenario(const ftforce::Scenario& s) {
  using namespace ftforce;
  const int n = s.chain.dof();
  FUZZ_CHECK(n >= 1 && n <= kMaxDof);
  FUZZ_CHECK(s.state.q.size() == n && finite(s.state.q));
  const int m = static_cast<int>(s.task.components.size());
  const int nt = static_cast<int>(s.task.joints.size());
  FUZZ_CHECK(m >= 1 && m <= kMaxTask);
  FUZZ_CHECK(nt >= 1 && nt <= n);
  for (int i = 0; i < nt; ++i) {
    FUZZ_CHECK(s.task.joints[static_cast<std::size_t>(i)] >= 0 && s.task.joints[static_cast<std::size_t>(i)] < n);
    if (i > 0) FUZZ_CHECK(s.task.joints[static_cast<std::size_t>(i)] > s.task.joints[static_cast<std::size_t>(i - 1)]);
  }
  for (int i = 1; i < m; ++i) {
    FUZZ_CHECK(static_cast<int>(s.task.components[static_cast<std::size_t>(i)]) >
               static_cast<int>(s.task.components[static_cast<std::size_t>(i - 1)]));
  }
  const bool from_force = s.state.manipulator_force.size() > 0;
  const bool from_torque = s.state.torque.size() > 0;
  FUZZ_CHECK(from_force != from_torque, "exactly one of manipulator force / torque");
  if (from_force) FUZZ_CHECK(s.state.manipulator_force.size() == m && finite(s.state.manipulator_force));
  if (from_torque) FUZZ_CHECK(s.state.torque.size() == nt && finite(s.state.torque));
  FUZZ_CHECK(s.state.human_force.size() == m && finite(s.state.human_force));
  FUZZ_CHECK(s.state.human_min.size() == m && s.state.human_max.size() == m);
  FUZZ_CHECK(no_nan(s.state.human_min) && no_nan(s.state.human_max));
  for (int i = 0; i < m; ++i) FUZZ_CHECK(s.state.human_min[i] <= s.state.human_max[i]);
  const auto tmin = s.options.torque_min.size(), tmax = s.options.torque_max.size();
  FUZZ_CHECK((tmin == 0 && tmax == 0) || (tmin == nt && tmax == nt));
  FUZZ_CHECK(no_nan(s.options.torque_min) && no_nan(s.options.torque_max));
  for (Eigen::Index i = 0; i < tmin && i < tmax; ++i) FUZZ_CHECK(s.options.torque_min[i] <= s.options.torque_max[i]);
  FUZZ_CHECK(!s.options.gravity || s.chain.has_inertials(), "gravity: true needs inertials");
  FUZZ_CHECK(!s.faults.empty());
  std::uint32_t task_mask = 0;
  for (int j : s.task.joints) task_mask |= 1u << j;
  for (std::size_t k = 0; k < s.faults.size(); ++k) {
    const FaultSet& f = s.faults[k];
    FUZZ_CHECK(f.valid() && !f.empty());
    FUZZ_CHECK((f.mask() & ~task_mask) == 0, "locked joints within task.joints");
    for (std::size_t e = 0; e < k; ++e) FUZZ_CHECK(!(s.faults[e] == f), "fault sets distinct");
  }
  FUZZ_CHECK(!s.strategies.empty() && s.strategies.size() <= 3);
  for (std::size_t i = 0; i < s.strategies.size(); ++i) {
    for (std::size_t k = 0; k < i; ++k) FUZZ_CHECK(s.strategies[k] != s.strategies[i], "strategies distinct");
  }
}

double tolerance(double scale) { return 1e-6 * (1.0 + scale); }

// One solved fault: the invariants every Result with status >= 0 keeps.
void check_result(const ftforce::Solver& solver, const ftforce::Scenario& s, const ftforce::FaultSet& fault,
                  ftforce::Strategy strategy, const ftforce::Result& r) {
  using namespace ftforce;
  const int m = solver.task_size(), nt = solver.task_joint_count();
  FUZZ_CHECK(r.strategy == strategy && r.faults == fault);
  FUZZ_CHECK(r.jump_at_fault.size() == m && r.manipulator_force.size() == m && r.human_force.size() == m &&
             r.human_change.size() == m && r.final_jump.size() == m);
  FUZZ_CHECK(r.torque.size() == nt && r.torque_change.size() == nt);
  FUZZ_CHECK(r.rank_after >= 0 && r.rank_after <= std::min(m, nt - __builtin_popcount(r.locked)));
  FUZZ_CHECK(__builtin_popcount(r.locked) == fault.size(), "every locked joint is a task joint");
  // At any magnitude (finding 4: forces of 1e300 N once gave "ok" with an infinite jump).
  const bool all_finite = finite(r.jump_at_fault) && finite(r.torque) && finite(r.torque_change) &&
                          finite(r.manipulator_force) && finite(r.human_force) && finite(r.human_change) &&
                          finite(r.final_jump) && std::isfinite(r.final_jump_norm);
  FUZZ_CHECK(all_finite, "Result finite when status >= 0");
  for (int c = 0; c < nt; ++c) {
    if ((r.locked >> c) & 1u) FUZZ_CHECK(r.torque_change[c] == 0.0, "locked joints do not change");
  }
  // The human stays within the limit (every strategy clamps or bounds it).
  for (int i = 0; i < m; ++i) {
    const double lo = s.state.human_min[i], hi = s.state.human_max[i], h = r.human_force[i];
    const double tol = tolerance(std::abs(h) + (std::isfinite(lo) ? std::abs(lo) : 0.0) +
                                 (std::isfinite(hi) ? std::abs(hi) : 0.0));
    if (std::isfinite(h)) FUZZ_CHECK(h >= lo - tol && h <= hi + tol, "human force within its limit");
  }
  if (strategy == Strategy::Optimal) {
    // Optimal obeys the torque limits (the pre-fault state was within them).
    for (int c = 0; c < nt; ++c) {
      const double motor = solver.gravity_torque()[c] + r.torque[c];
      const double lo = solver.torque_min()[c], hi = solver.torque_max()[c];
      const double tol = tolerance(std::abs(motor) + (std::isfinite(lo) ? std::abs(lo) : 0.0) +
                                   (std::isfinite(hi) ? std::abs(hi) : 0.0) + std::abs(r.torque_change[c]));
      if (std::isfinite(motor)) FUZZ_CHECK(motor >= lo - tol && motor <= hi + tol, "optimal obeys torque limits");
    }
  }
}

void run_solver(const ftforce::Scenario& s, bool bounded_magnitudes) {
  using namespace ftforce;
  std::optional<Solver> solver;
  try {
    solver.emplace(s.chain, s.task, s.options);
  } catch (const std::invalid_argument&) {
    return;  // documented (analysis::run passes it on)
  }
  const Status state = solver->set_state(s.state);
  // Above kMaxMagnitude, invalid_input is the documented answer to forces or torques that
  // overflow (finding 4); below it, a validated scenario is always valid Solver input.
  if (bounded_magnitudes) FUZZ_CHECK(state != Status::InvalidInput, "a validated scenario is valid Solver input");
  FUZZ_CHECK(state == Status::Ok || state == Status::InfeasibleBeforeFault || state == Status::InvalidInput);
  if (state != Status::Ok) return;
  // An accepted state is finite at any magnitude (G(q) too, when a torque limit uses it).
  FUZZ_CHECK(finite(solver->torque()) && finite(solver->task_pinv()) && finite(solver->task_force()),
             "set_state Ok gives a finite state");
  if (bounded_magnitudes) FUZZ_CHECK(finite(solver->gravity_torque()), "G(q) finite");
  const double scale = solver->task_force().norm();
  for (const FaultSet& fault : s.faults) {
    // All three strategies, whatever the file lists: the optimum is checked against the others.
    std::array<Result, 3> results;
    std::array<Status, 3> status{};
    for (int k = 0; k < 3; ++k) {
      const Strategy strategy = static_cast<Strategy>(k);
      status[static_cast<std::size_t>(k)] = solver->solve(fault, strategy, results[static_cast<std::size_t>(k)]);
      const Status st = status[static_cast<std::size_t>(k)];
      FUZZ_CHECK(st != Status::NoState);
      if (!bounded_magnitudes && st == Status::InvalidInput) continue;
      FUZZ_CHECK(st != Status::InvalidInput, "solve of a validated scenario and fault set");
      if (st == Status::InfeasibleBeforeFault) {
        FUZZ_CHECK(strategy == Strategy::Optimal && solver->prefault_torque_violation() != 0,
                   "infeasible_before_fault only for optimal with a pre-fault torque violation");
        continue;
      }
      FUZZ_CHECK(st == Status::Ok || st == Status::Degraded || st == Status::IterationLimit ||
                 st == Status::OverTorqueLimit);
      FUZZ_CHECK(st != Status::IterationLimit || strategy == Strategy::Optimal);
      // Honest statuses: over_torque_limit exactly when a healthy joint's motor torque leaves
      // its limit (never ok then), and never for the optimum, which keeps every limit.
      const Result& r = results[static_cast<std::size_t>(k)];
      FUZZ_CHECK((st == Status::OverTorqueLimit) == ((r.torque_violation & ~r.locked) != 0),
                 "over_torque_limit exactly when a healthy joint's torque leaves its limit");
      FUZZ_CHECK(st != Status::OverTorqueLimit || strategy != Strategy::Optimal);
      check_result(*solver, s, fault, strategy, results[static_cast<std::size_t>(k)]);
    }
    // The optimum is no worse than a paper strategy whose answer is feasible for it (human
    // within the limit, always; every motor torque within its limit: no torque_violation).
    const Result& opt = results[2];
    if (status[2] == Status::Ok && bounded_magnitudes) {
      for (int k = 0; k < 2; ++k) {
        const Result& paper = results[static_cast<std::size_t>(k)];
        if (status[static_cast<std::size_t>(k)] < Status::Ok || paper.torque_violation != 0) continue;
        const double tol = tolerance(scale + opt.jump_at_fault.norm());
        if (!(opt.final_jump_norm <= paper.final_jump_norm + tol)) {
          std::ostringstream detail;
          detail.precision(17);
          detail << "fault " << fault.to_string() << ": optimal |dF| = " << opt.final_jump_norm << ", "
                 << to_string(static_cast<Strategy>(k)) << " |dF| = " << paper.final_jump_norm;
          violated("optimal is no worse than a feasible paper strategy", detail.str());
        }
      }
    }
  }
}

void run_report(const ftforce::Scenario& s, bool bounded_magnitudes) {
  using namespace ftforce;
  report::Report r;
  try {
    r = analysis::run(s);
  } catch (const std::invalid_argument&) {
    return;
  } catch (const ftforce::ScenarioError& e) {
    // The policies' errors (analysis.hpp): at manipulator.force or at the file's largest number.
    FUZZ_CHECK(e.key() == "manipulator.force" || e.key() == s.largest.key, e.what());
    return;
  }
  // A status < 0 is reported in the document (its message beside it), never thrown.
  if (bounded_magnitudes) {
    FUZZ_CHECK(r.status != Status::InvalidInput, r.message);
    for (const report::FaultReport& f : r.faults) {
      for (const Result& res : f.results) FUZZ_CHECK(res.status != Status::InvalidInput);
    }
  }
  FUZZ_CHECK(r.faults.size() == s.faults.size());
  for (const report::FaultReport& f : r.faults) FUZZ_CHECK(f.results.size() == s.strategies.size());
  // The renderings document no exception: anything thrown is a bug, caught by libFuzzer.
  // Names that are not UTF-8 are replaced by U+FFFD (finding 2, fixed), never thrown on.
  const std::string json = report::to_json(r);
  FUZZ_CHECK(nlohmann::json::accept(json), "to_json writes valid JSON");
  const std::string table = report::to_table(r);
  FUZZ_CHECK(!table.empty());
  const std::string csv = report::to_csv(r);
  const std::size_t columns = report::csv_columns(r).size();
  std::size_t rows = 0, start = 0;
  while (start < csv.size()) {
    const std::size_t end = csv.find('\n', start);
    FUZZ_CHECK(end != std::string::npos, "CSV ends in a newline");
    const std::string line = csv.substr(start, end - start);
    start = end + 1;
    // The state before the fault and the warnings come first as "# " lines (docs/scenario-format.md).
    if (line.rfind("# ", 0) == 0) {
      FUZZ_CHECK(rows == 0, "comment lines come before the header");
      continue;
    }
    FUZZ_CHECK(static_cast<std::size_t>(std::count(line.begin(), line.end(), ',')) + 1 == columns,
               "every CSV row has every column");
    ++rows;
  }
  std::size_t expected = 1;
  for (const report::FaultReport& f : r.faults) expected += f.results.size();
  FUZZ_CHECK(rows == expected, "one CSV row per fault and strategy, plus the header");
}

}  // namespace

extern "C" int LLVMFuzzerInitialize(int*, char***) {
  std::error_code ec;
  if (std::filesystem::exists(kBaseDir, ec)) {
    std::fprintf(stderr, "fuzz_scenario: %s exists; it must not (URDF loads must fail)\n", kBaseDir);
    std::abort();
  }
  return 0;
}

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  if (size > kMaxInput || size > ftforce::max_input_bytes()) return 0;
  const std::string text(reinterpret_cast<const char*>(data), size);
  if (opens_absolute_path(text)) return 0;
  std::optional<ftforce::Scenario> parsed;
  try {
    parsed.emplace(ftforce::load_scenario_string(text, kSource, kBaseDir));
  } catch (const ftforce::ScenarioError& e) {
    // One line, naming the source (scenario.hpp).
    const std::string what = e.what();
    FUZZ_CHECK(what.rfind(kSource, 0) == 0, "ScenarioError names the source");
    FUZZ_CHECK(e.line() >= 0);
    // "what() is one line": off by default (the CLI flattens messages, and a quoted key with
    // "\n" in it is echoed), on with FTFORCE_FUZZ_ONE_LINE=1 to hunt such messages.
    static const bool one_line = std::getenv("FTFORCE_FUZZ_ONE_LINE") != nullptr;
    if (one_line) FUZZ_CHECK(what.find_first_of("\r\n") == std::string::npos, what);
    return 0;
  }
  const ftforce::Scenario& scenario = *parsed;
  check_scenario(scenario);
  // Finding 4 (docs/testing.md, fixed in src/solver.cpp): finite numbers so large that
  // products overflow (|x| ~ 1e200) are invalid_input; every answer with status >= 0 is
  // finite at any magnitude. Below kMaxMagnitude a validated scenario is always solvable.
  const bool bounded = magnitude(scenario) <= kMaxMagnitude;
  run_solver(scenario, bounded);
  run_report(scenario, bounded);
  return 0;
}
