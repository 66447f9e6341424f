// ftforce/analysis.hpp — runs of a scenario: its fault sets at its pose (`ftforce solve`),
// every fault set ranked worst first with a summary (`ftforce faults`), and the fault
// table over many poses (`ftforce sweep`), in parallel and deterministic.
// Room: analysis layer (setup and batch work: allocates, may throw std::invalid_argument).
// It drives Solvers and hands Reports to ftforce/report.hpp, which formats them.
#pragma once

#include "ftforce/report.hpp"
#include "ftforce/scenario.hpp"
#include "ftforce/solver.hpp"

#include <atomic>
#include <cstddef>
#include <cstdint>
#include <functional>
#include <string>
#include <vector>

namespace ftforce::analysis {

/// Runs `faults` x `strategies` at `state` through `solver` (set_state once). Every result
/// keeps its own status; one with status < 0 gets its message (report::explain). A failed
/// set_state gives a report with that status and message, every result carrying it.
[[nodiscard]] report::Report run(Solver& solver, const Cooperation& state, const std::vector<FaultSet>& faults,
                                 const std::vector<Strategy>& strategies, std::string robot);

/// What a front end adds to the policies a scenario file sets (which the functions below
/// always apply, so that the CLI, Python and the simulation behave alike).
struct Policy {
  /// A manipulator.force the arm cannot make is an error (`--strict`, Python's strict=True),
  /// as the file's `on_unreachable: error`.
  bool strict = false;
};

/// The state before the fault under the scenario's policies: the Report of run() with no
/// fault set, carrying the scenario's warnings and the numbers' (report::add_diagnostic_warnings:
/// a force the arm cannot make, a condition number above 1e6). Throws ScenarioError where the
/// input is an error: a state whose finite numbers overflow (at the file's largest number,
/// Scenario::largest), and, with `on_unreachable: error` or policy.strict, a manipulator.force
/// the arm cannot make (at manipulator.force). For front ends that run the state their own
/// way (`ftforce simulate`); std::invalid_argument when the Solver rejects the task or options.
[[nodiscard]] report::Report before_fault(const Scenario& scenario, const Policy& policy = {});

/// A scenario's run at its pose: its fault sets by its strategies (`ftforce solve`), under its
/// policies: before_fault's errors and warnings. Throws std::invalid_argument when the Solver
/// rejects the task or options; never for a status.
[[nodiscard]] report::Report run(const Scenario& scenario, const Policy& policy = {});

/// True when some result (or the state) has no answer (status < 0).
[[nodiscard]] bool any_failed(const report::Report& report);

/// The counts and worst entries of a fault table (a plain loop over `report.faults`): per
/// strategy recoverable (status ok), degraded (degraded, iteration_limit), over_torque_limit
/// and failed (status < 0). The worst entry of a strategy is the first of its answered fault
/// sets (status >= 0) in rank_faults' order of its final jumps (ties within the tolerance
/// broken the same way), so it does not depend on the order of `report.faults`. The worst
/// jump at the fault is the largest ||W dF0||, the first by joint numbers among equals.
[[nodiscard]] report::FaultSummary summarise(const report::Report& report);

/// Sorts `report.faults` worst first and sets `report.summary` (`ftforce faults`): by the
/// optimal strategy's final_jump_norm where the report has it, else the first strategy's
/// (no answer counts as worst). Final jumps that are equal within the Solver's tolerance
/// rank as equal: sorted by the final jump, a run of fault sets whose final jumps are each
/// within t * (1 + ||W F|| + max(||W dF0||)) of the run's largest (t = max(tie_tolerance,
/// jump_tolerance), the pair's larger jump at the fault) is one tie; ties are ordered by the
/// norm of jump_at_fault (larger first), then by the joint numbers (lexicographic).
void rank_faults(report::Report& report);

// ---- poses -----------------------------------------------------------------------------------

/// One axis of a grid: joint (0-based), values from..to inclusive in the scenario's angle
/// unit, count >= 1 (count 1: `from` alone).
struct GridAxis {
  int joint = 0;
  double from = 0.0;
  double to = 0.0;
  int count = 1;
};
/// The number of poses of a grid (product of the counts); throws std::invalid_argument on
/// an empty grid, a count < 1, a joint twice or out of range, or more than 2^40 poses.
[[nodiscard]] std::size_t grid_size(const Chain& chain, const std::vector<GridAxis>& axes);
/// The value of axis `a` of grid pose `index` (row-major, the last axis fastest), in the
/// unit the grid was written in: `from` and `to` exactly at the ends, between them
/// from + (to - from) * k / (count - 1) (the ends weighted where to - from overflows) rounded
/// to 15 significant digits, as a person writes it (0:30:3 gives 15, not 14.999999999999998;
/// 0:0.3:4 gives 0.1, 0.2), unless that moves the value by more than a millionth of the step.
/// The sweep solves the pose at this value, so a row reruns from its own text.
[[nodiscard]] double grid_value(const std::vector<GridAxis>& axes, std::size_t a, std::size_t index);

/// The sampler's random numbers: splitmix64 (Steele, Lea, Flood 2014) on the counter
/// seed + c * 0x9E3779B97F4A7C15, c = pose * dof + joint + 1; a double u = (x >> 11) * 2^-53
/// in [0, 1); the value lo + u * (hi - lo). Integer arithmetic and one IEEE multiply-add
/// (no fused multiply-add) give the same poses on every machine.
[[nodiscard]] std::uint64_t splitmix64(std::uint64_t counter) noexcept;
/// The sampling range of each joint: its limits; [-pi, pi] for a revolute joint without
/// them. Throws std::invalid_argument naming a prismatic joint without limits.
void sample_ranges(const Chain& chain, std::vector<double>& lo, std::vector<double>& hi);
/// Pose `index` of the seeded uniform samples (library units: rad, m).
[[nodiscard]] JointVector sample_pose(const std::vector<double>& lo, const std::vector<double>& hi,
                                      std::uint64_t seed, std::size_t index);

// ---- the sweep ---------------------------------------------------------------------------------

/// The poses of a sweep, by index. `fill` writes pose `index`: `q` in library units (rad, m),
/// for the solve, and `q_out` in the scenario's units, for the output. Called from several
/// threads at once.
struct PoseSource {
  std::size_t count = 0;
  std::function<void(std::size_t index, JointVector& q, JointVector& q_out)> fill;
  /// Optional: the rest of pose `index`'s state, for sweeps whose forces change from pose to
  /// pose (a recorded task). Called after `fill` with the scenario's state at q; it may set
  /// the manipulator and human forces and the human limits (not q). Also called from several
  /// threads at once.
  std::function<void(std::size_t index, Cooperation& state)> fill_state;
};

/// The fault table at one pose: per fault set ||W dF0|| and per (fault set, strategy) the
/// final jump norm and status.
struct PoseOutcome {
  std::size_t index = 0;
  JointVector q_out;                  ///< the pose in the scenario's units
  Status status = Status::NoState;    ///< set_state's status
  int rank = 0;                       ///< rank of P (status >= 0)
  double task_force_norm = 0.0;       ///< ||W F|| before the fault (status >= 0), for the ranking's ties
  double jump_tolerance = SolverOptions{}.jump_tolerance;  ///< the Solver's (SolverOptions)
  double tie_tolerance = SolverOptions{}.tie_tolerance;    ///< the Solver's (SolverOptions)
  std::vector<double> jump_at_fault_norm;  ///< per fault set (status >= 0)
  std::vector<double> final_jump_norm;     ///< [fault * strategies + s] (status >= 0)
  std::vector<Status> statuses;            ///< [fault * strategies + s]: set_state's status when it failed
  /// The arm cannot make the scenario's manipulator.force at this pose (report::force_unreachable):
  /// a warning, or under the error policy the status ForceUnreachable.
  bool force_unreachable = false;
};

/// A pose's summary, as the sweep's rows report it (the same rules as summarise).
[[nodiscard]] report::FaultSummary summarise(const PoseOutcome& pose, const std::vector<FaultSet>& faults,
                                             const std::vector<Strategy>& strategies);

struct SweepOptions {
  /// Worker threads, each with its own Solver; <= 0: the machine's cores (default_threads()).
  /// More than max_threads() (ftforce/threads.hpp) is std::invalid_argument; a thread the
  /// system will not start is ThreadStartError, after the started ones are joined.
  int threads = 0;
  /// Called on the calling thread after poses are handed to `sink`: (done, total).
  std::function<void(std::size_t done, std::size_t total)> progress;
  /// Checked before each pose; once true, the sweep stops within a pose per thread.
  const std::atomic<bool>* stop = nullptr;
  /// With the scenario's `on_unreachable: error` (or policy.strict), a pose whose
  /// manipulator.force the arm cannot make has no answer: status ForceUnreachable.
  Policy policy;
};

/// Solves the scenario's fault sets (`faults`) by its strategies at every pose of `poses`:
/// the scenario's manipulator force, human force and limits, torque limits, with the
/// torques J_task^T F at each pose. `sink` receives the outcomes on the calling thread in
/// pose order, each once (memory stays flat in the number of poses), whatever the number
/// of threads. Returns the number of poses handed to `sink` (all, unless stopped). Throws
/// std::invalid_argument when the scenario gives torques instead of a manipulator force.
std::size_t sweep(const Scenario& scenario, const std::vector<FaultSet>& faults, const PoseSource& poses,
                  const std::function<void(const PoseOutcome&)>& sink, const SweepOptions& options = {});

}  // namespace ftforce::analysis
