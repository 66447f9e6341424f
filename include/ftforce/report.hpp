// ftforce/report.hpp — the results of a cooperation under faults, as `ftforce solve`, the
// `paper` command and the analysis tools print them: JSON (the contract in
// docs/scenario-format.md), a fixed-width table and CSV.
// Room: report layer. Reads Solver state and Results; nlohmann::json is a private
// dependency (the API speaks std::string). Joints are 1-based in every output, jumps are
// dF = F~ - F (after minus before), forces in N, moments and torques in N m.
#pragma once

#include "ftforce/scenario.hpp"
#include "ftforce/solver.hpp"

#include <limits>
#include <stdexcept>
#include <string>
#include <vector>

namespace ftforce::report {

/// The results of one fault set, one per strategy (in the order they were run).
struct FaultReport {
  FaultSet faults;
  std::vector<Result> results;
  /// Condition number of Pk (Solver::reduced_condition_number); NaN: no rank left.
  double condition_number = std::numeric_limits<double>::quiet_NaN();
};

/// A task force residual |F_given - P J_task^T F_given| above this fraction of |F_given|
/// means the arm cannot make the force the scenario gives (a warning; an error with
/// `--strict` or `on_unreachable: error`).
inline constexpr double kResidualTolerance = 1e-6;
/// A condition number of J_task or Pk above this gives a warning: near a singularity, the
/// numbers are unreliable (an input error of 1e-16 may become one of 1e-10 and more, and
/// the torques grow with it).
inline constexpr double kConditionWarning = 1e6;

/// A run: the state before the fault (from the Solver) and the results of every fault set.
struct Report {
  std::string robot;                    ///< robot name for output
  std::string source;                   ///< scenario file, empty when none
  ForceTask task;                       ///< resolved: joints explicit, 0-based
  std::vector<JointType> joint_types;   ///< per task joint (N m for revolute, N for prismatic)
  std::vector<std::string> joint_names; ///< per task joint
  // Before the fault (vectors over task components, m, or task joints, nt).
  TaskVector task_force;                ///< F = P tau + hF
  TaskVector manipulator_force;         ///< P tau
  TaskVector human_force;               ///< hF
  TaskVector human_min, human_max;      ///< the human's limits (+-inf: none)
  TaskJointVector torque;               ///< tau
  TaskJointVector gravity_torque;       ///< G(q) when the motor torque is bounded, else zero
  TaskJointVector torque_min, torque_max;  ///< limits in force (+-inf: none)
  bool motor_torque_bounded = false;    ///< limits bound G + tau + U (true) or tau + U
  int rank = 0;                         ///< rank of P
  double condition_number = std::numeric_limits<double>::quiet_NaN();  ///< of J_task (Solver::condition_number)
  /// F_given - P J_task^T F_given: the part of the given manipulator force the arm cannot
  /// make at this pose (zero when the scenario gives torques).
  TaskVector task_force_residual;
  bool force_unreachable = false;       ///< |residual| > kResidualTolerance |F_given|
  Prefer prefer = Prefer::Robot;
  std::vector<FaultReport> faults;
  std::vector<std::string> warnings;
};

/// The pre-fault part of a report from a Solver after a successful set_state (has_state());
/// `state` gives the human's limits. `faults` is left empty for the caller to fill.
[[nodiscard]] Report make_report(const Solver& solver, const Cooperation& state, std::string robot);

/// A run that has no answer: a Solver Status < 0. what() is one line naming the problem,
/// e.g. "case.yaml: infeasible_before_fault: the pre-fault torque of joint 2 (G + tau =
/// 31.2 N m) is outside its limit [-28, 28] N m".
class SolveError : public std::runtime_error {
 public:
  SolveError(Status status, const std::string& message) : std::runtime_error(message), status_(status) {}
  [[nodiscard]] Status status() const noexcept { return status_; }

 private:
  Status status_;
};

/// Why `status` (< 0) came back from set_state (`fault` null) or from solve of `fault` by
/// `strategy`: one line, without a source prefix, computed from the solver's accessors
/// (torque(), gravity_torque(), torque_min/max()) and the human limits in `state`.
[[nodiscard]] std::string explain(const Solver& solver, const Cooperation& state, Status status,
                                  const FaultSet* fault = nullptr, Strategy strategy = Strategy::RobotFirst);

/// The one-line problem when `report.force_unreachable` ("manipulator.force: the arm cannot
/// make ..."), else empty; the warning's text, and the error's with --strict.
[[nodiscard]] std::string unreachable_force_problem(const Report& report);

/// Runs a scenario: one Solver, set_state once, then solve for each fault set and strategy.
/// Adds the warnings of an unreachable force and of condition numbers above
/// kConditionWarning to the scenario's.
/// Throws SolveError (prefixed with the source) when any Status is < 0, and
/// std::invalid_argument when the Solver rejects the task or options.
[[nodiscard]] Report run(const Scenario& scenario);

/// The JSON document of `ftforce solve` (docs/scenario-format.md), full double precision,
/// ending in a newline. Infinite limits are written as null.
[[nodiscard]] std::string to_json(const Report& report, int indent = 2);
/// A JSON array of several reports (e.g. the paper's two cases).
[[nodiscard]] std::string to_json(const std::vector<Report>& reports, int indent = 2);
/// Fixed-width text: the state before the fault, then one block per fault and strategy.
[[nodiscard]] std::string to_table(const Report& report);
/// CSV: a header line, then one row per (fault, strategy), full double precision.
[[nodiscard]] std::string to_csv(const Report& report);
/// The CSV header's column names for this report's components and task joints.
[[nodiscard]] std::vector<std::string> csv_columns(const Report& report);

}  // namespace ftforce::report
