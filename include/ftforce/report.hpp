// ftforce/report.hpp — the results of a cooperation under faults, as `ftforce solve`, the
// `paper` command and the analysis tools (ftforce/analysis.hpp, which runs them) print them: JSON (the contract in
// docs/scenario-format.md), a fixed-width table, CSV, and Markdown and LaTeX tables.
// Room: report layer. Reads Solver state and Results; nlohmann::json is a private
// dependency (the API speaks std::string). Joints are 1-based in every output, jumps are
// dF = F~ - F (after minus before), forces in N, moments and torques in N m.
#pragma once

#include "ftforce/scenario.hpp"
#include "ftforce/solver.hpp"

#include <limits>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

namespace ftforce::report {

/// The results of one fault set, one per strategy (in the order they were run). A result
/// with status < 0 is no answer: its numbers are not meaningful and `messages` (parallel to
/// `results`, empty strings for answers) says why.
struct FaultReport {
  FaultSet faults;
  std::vector<Result> results;
  std::vector<std::string> messages;
  /// Condition number of Pk (Solver::reduced_condition_number); NaN: no rank left, or no state.
  double condition_number = std::numeric_limits<double>::quiet_NaN();
};

/// One strategy's line of a fault summary (`ftforce faults`).
struct StrategySummary {
  Strategy strategy = Strategy::RobotFirst;
  int recoverable = 0;         ///< status ok: the jump is recovered and every limit holds
  int degraded = 0;            ///< status degraded or iteration_limit: a jump remains, or the iteration cap
  int over_torque_limit = 0;   ///< status over_torque_limit: a healthy motor's torque beyond its limit
  int failed = 0;              ///< status < 0: no answer
  bool has_worst = false;      ///< some fault set has an answer
  /// The answered fault set with the largest final jump norm, ties within the ranking's
  /// tolerance broken as analysis::rank_faults breaks them (so `faults` and `sweep` agree).
  FaultSet worst;
  double worst_final_jump = 0.0;
};

/// The summary of a fault table: counts and worst entries (analysis::summarise).
struct FaultSummary {
  int fault_sets = 0;
  bool has_worst_jump = false;
  FaultSet worst_jump_locked;        ///< the fault set with the largest ||W dF0||
  double worst_jump_at_fault = 0.0;
  std::vector<StrategySummary> strategies;  ///< in the order the strategies ran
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
  /// set_state's status. < 0: the state before the fault has no answer (`message` says
  /// why); the pre-fault numbers below are then not meaningful and every result carries
  /// this status.
  Status status = Status::Ok;
  std::string message;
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
  /// The Solver's tolerances (SolverOptions): a final jump counts as zero within
  /// jump_tolerance * (1 + ||W F|| + ||W dF0||); the ranking treats final jumps within
  /// max(tie_tolerance, jump_tolerance) times that scale as equal (analysis::rank_faults).
  double jump_tolerance = SolverOptions{}.jump_tolerance;
  double tie_tolerance = SolverOptions{}.tie_tolerance;
  std::vector<FaultReport> faults;
  std::vector<std::string> warnings;
  /// Set by `ftforce faults` (analysis::rank_faults): written as the JSON's `summary`.
  std::optional<FaultSummary> summary;
};

/// The pre-fault part of a report from a Solver; `state` gives the human's limits. After a
/// failed set_state (no has_state()), the state's numbers are left empty. `faults` is left
/// empty for the caller to fill.
[[nodiscard]] Report make_report(const Solver& solver, const Cooperation& state, std::string robot);

/// Why `status` (< 0) came back from set_state (`fault` null) or from solve of `fault` by
/// `strategy`: one line, without a source prefix, computed from the solver's accessors
/// (torque(), gravity_torque(), torque_min/max()) and the human limits in `state`.
[[nodiscard]] std::string explain(const Solver& solver, const Cooperation& state, Status status,
                                  const FaultSet* fault = nullptr, Strategy strategy = Strategy::RobotFirst);

/// True when the given manipulator force loses more than kResidualTolerance of its norm at
/// this pose: |F_given - P J_task^T F_given| > kResidualTolerance |F_given| (`made` is P J^T F_given).
[[nodiscard]] bool force_unreachable(const TaskVector& given, const TaskVector& made);

/// The one-line problem when `report.force_unreachable` ("manipulator.force: the arm cannot
/// make ..."), else empty; the warning's text, and the error's with --strict.
[[nodiscard]] std::string unreachable_force_problem(const Report& report);

/// Adds the warnings the numbers give (analysis::run calls it): a force the arm cannot make,
/// and condition numbers of J_task or of a fault's Pk above kConditionWarning.
void add_diagnostic_warnings(Report& report);

/// The fault set as joint numbers joined by '+' ("2+4"), as the sweep's columns write it.
[[nodiscard]] std::string locked_label(const FaultSet& faults);
/// Shortest decimal text that reads back as the same double; "inf", "-inf", "nan".
[[nodiscard]] std::string exact_number(double value);

/// The JSON document of `ftforce solve` (docs/scenario-format.md), full double precision,
/// ending in a newline. Infinite limits are written as null.
[[nodiscard]] std::string to_json(const Report& report, int indent = 2);
/// A JSON array of several reports (e.g. the paper's two cases).
[[nodiscard]] std::string to_json(const std::vector<Report>& reports, int indent = 2);
/// Fixed-width text: the state before the fault, then one block per fault and strategy.
[[nodiscard]] std::string to_table(const Report& report);
/// `ftforce faults`' table: one line per fault set in the report's order (the jump at the
/// fault, each strategy's final jump and status), then the summary when there is one.
[[nodiscard]] std::string to_ranking_table(const Report& report);
/// CSV: a header line, then one row per (fault, strategy), full double precision.
[[nodiscard]] std::string to_csv(const Report& report);
/// The CSV header's column names for this report's components and task joints.
[[nodiscard]] std::vector<std::string> csv_columns(const Report& report);

/// Tables a paper can take (src/report_tables.cpp; layouts in docs/scenario-format.md), units in
/// every header, 4 decimals: for `solve` the forces per task component and the torques per task
/// joint, before the fault and per fault set and strategy; for `faults` (a report with a
/// summary) the ranking, one row per fault set, and the summary per strategy. Markdown: GitHub
/// pipe tables after a line that says what they are. LaTeX: tabulars in booktabs style
/// (\toprule, \midrule, \bottomrule, defined as \hline by \providecommand where booktabs is not
/// loaded), the scenario, warnings and messages as % comments; the body is ASCII.
[[nodiscard]] std::string to_markdown(const Report& report);
[[nodiscard]] std::string to_latex(const Report& report);
/// The same from the text of a JSON document of `ftforce solve` or `ftforce faults` (to_json's,
/// as Python's ftforce.to_markdown / to_latex pass it). std::invalid_argument, naming the key
/// ("document.faults[0].locked: ..."), for a text that is not such a document.
[[nodiscard]] std::string document_to_markdown(const std::string& json);
[[nodiscard]] std::string document_to_latex(const std::string& json);

}  // namespace ftforce::report
