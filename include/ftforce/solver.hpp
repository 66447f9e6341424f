// ftforce/solver.hpp — the real-time entry point: a Solver built once per robot and force
// task, whose solve() maps a locked-joint fault into the healthy joints' torques and the
// human's force.
// Room: allocation layer. Construction may allocate and throw; set_state() and solve() are
// noexcept, never allocate, and report problems through Status.
#pragma once

#include "ftforce/bvls.hpp"
#include "ftforce/chain.hpp"
#include "ftforce/fault.hpp"
#include "ftforce/kinematics.hpp"
#include "ftforce/task.hpp"

#include <Eigen/SVD>

#include <array>
#include <cstdint>
#include <optional>

namespace ftforce {

/// How the lost contribution of the locked joints is shared.
enum class Strategy {
  RobotFirst,  ///< paper's Strategy I (Eqs. 33-37): healthy joints by least squares, human takes the rest
  HumanFirst,  ///< paper's Strategy II (Eqs. 38-42): human within the limit, healthy joints the rest
  Optimal,     ///< Eq. (32) solved jointly under the human's and the motors' limits
};
const char* to_string(Strategy strategy) noexcept;
std::optional<Strategy> strategy_from_string(const char* name) noexcept;

/// For Strategy::Optimal: who gives way first among equally small final jumps.
enum class Prefer {
  Robot,  ///< least human change (the intent of Strategy I)
  Human,  ///< least torque change (the intent of Strategy II)
};
const char* to_string(Prefer prefer) noexcept;

/// "Outside a limit" means beyond limit -+ kBoundTolerance * (1 + |limit|), for the human's
/// limits and the motors' (torque_violation, OverTorqueLimit, InfeasibleBeforeFault): values
/// computed to rounding accuracy are not flagged.
inline constexpr double kBoundTolerance = 1e-9;

/// Outcome of set_state / solve. 0 ok (the jump is recovered and every limit holds), > 0 an
/// answer that misses something (a jump remains, the iteration cap, a torque beyond its limit),
/// < 0 no answer.
enum class Status : int {
  Ok = 0,                 ///< the final force jump is zero (within tolerance)
  Degraded = 1,           ///< a force jump remains: the limits or the rank prevent full recovery
  IterationLimit = 2,     ///< optimal solver stopped at its iteration cap; the answer is feasible
  /// (robot_first, human_first: they do not obey torque limits) the motor torque of a healthy
  /// joint leaves its limit beyond the bound tolerance (Result::torque_violation says which),
  /// whether or not the jump is recovered. The numbers stay, as information; never Ok.
  OverTorqueLimit = 3,
  InvalidInput = -1,      ///< sizes, NaN/inf, limits min > max, a locked joint outside the task,
                          ///< or finite inputs so large that the forces or torques overflow
  InfeasibleBeforeFault = -2,  ///< the pre-fault human force or motor torque already breaks its limits
  NoState = -3,           ///< solve() called before a successful set_state()
  /// Never from the Solver: analysis gives it to a pose whose manipulator.force the arm
  /// cannot make when the scenario says `on_unreachable: error` (or the front end is strict).
  ForceUnreachable = -4,
};
const char* to_string(Status status) noexcept;

/// The cooperation just before the fault. Sizes: q has dof entries; torque nt (the task's
/// joints, in task order); every force vector m (the task's components, in task order).
struct Cooperation {
  JointVector q;                 ///< joint positions, rad or m, all joints of the chain
  /// Torques of the task joints (N m). Used when manipulator_force is empty.
  TaskJointVector torque;
  /// The manipulator's force on the task components (N, N m); when given, the torques are
  /// torque = J_task^T manipulator_force, as the paper's tables compute them.
  TaskVector manipulator_force;
  TaskVector human_force;        ///< the human's force on the task components
  TaskVector human_min;          ///< lower bound on the human's total force, per component
  TaskVector human_max;          ///< upper bound on the human's total force, per component
};

/// Settings fixed for the Solver's life.
struct SolverOptions {
  /// Bounds on the motor torque of each task joint (nt, task order); empty = take the
  /// robot model's limits (infinite where it has none). Only Strategy::Optimal obeys them;
  /// the paper's strategies report violations.
  TaskJointVector torque_min;
  TaskJointVector torque_max;
  /// Ignore every torque limit (the scenario's `torque_limit: none`).
  bool no_torque_limits = false;
  /// Bound the motor torque G(q) + tau + U (true) or tau + U (false). Needs inertials;
  /// ignored (false) for a model without them.
  bool gravity = true;
  Prefer prefer = Prefer::Robot;
  /// A final jump with norm <= jump_tolerance * (1 + |F| + |dF0|) counts as zero.
  double jump_tolerance = 1e-9;
  /// Strategy::Optimal: final jumps within tie_tolerance * (1 + |F| + |dF0|) of the least
  /// one count as equally small when choosing who gives way. Without it the exact
  /// lexicographic choice can jump between the ends of a near-tie as the pose moves by
  /// 1e-8 rad (docs/architecture.md). 0: exact ties only. >= 0, finite.
  double tie_tolerance = 1e-7;
  /// Iteration cap of each bounded least-squares stage; <= 0 chooses a default.
  int max_iterations = 0;
  /// Use the fast paths (normal equations where well conditioned, see solver.cpp; the rank
  /// decisions are the SVD's). false: every pseudo-inverse by SVD, for tests and comparison.
  bool fast_paths = true;
};

/// Everything solve() reports. Sizes: vectors over task joints have nt entries (task order),
/// vectors over components m entries. Jumps are dF = F~ - F (after minus before).
struct Result {
  Status status = Status::NoState;
  Strategy strategy = Strategy::RobotFirst;
  FaultSet faults;
  int rank_after = 0;                 ///< rank of Pk, the reduced pseudo-inverse
  TaskVector jump_at_fault;           ///< dF0 = -P_k tau_k, before any compensation
  double jump_at_fault_norm = 0.0;    ///< ||W dF0|| (W: the task's weights, identity by default)
  TaskJointVector torque;             ///< tau + U after compensation (locked joints: tau, unchanged)
  TaskJointVector torque_change;      ///< U (zero for locked joints)
  std::uint32_t locked = 0;           ///< bit i: task joint i (task order) is locked
  TaskVector manipulator_force;       ///< Pk (tau + U)
  TaskVector human_force;             ///< hF + dh, the human's total force afterwards
  TaskVector human_change;            ///< dh
  TaskVector final_jump;              ///< dF after compensation
  double final_jump_norm = 0.0;       ///< ||W dF|| (W: the task's weights, identity by default)
  std::uint32_t human_saturated = 0;  ///< bit i: component i of the human force is at a limit and wanted more
  std::uint32_t human_active = 0;     ///< (optimal) bit i: human component i at a bound
  std::uint32_t torque_active = 0;    ///< (optimal) bit i: task joint i at a torque bound
  std::uint32_t torque_violation = 0; ///< bit i: task joint i's motor torque leaves its limits
  bool motor_torque_bounded = false;  ///< limits applied to G + tau + U (true) or tau + U
  int iterations = 0;                 ///< (optimal) active-set iterations, all stages
};

/// Solves fault compensation for one robot and one force task. Holds a copy of the chain
/// (no dangling reference to a temporary) and all buffers; reuse one Solver per control
/// loop. Not thread-safe: one Solver per thread.
class Solver {
 public:
  /// Validates the task and options against the chain; throws std::invalid_argument.
  Solver(Chain chain, const ForceTask& task, const SolverOptions& options = {});

  /// Computes kinematics, torques and P = pinv(J_task^T) for this state. noexcept, no heap.
  Status set_state(const Cooperation& in) noexcept;
  /// Compensates `faults` (0-based chain joints, all in the task) by `strategy` from the
  /// last state. noexcept, no heap.
  Status solve(const FaultSet& faults, Strategy strategy, Result& out) noexcept;
  /// set_state then solve.
  Status solve(const Cooperation& in, const FaultSet& faults, Strategy strategy, Result& out) noexcept;
  /// Forgets the working sets the optimum keeps from one solve to the next of the same
  /// fault set (its warm starts, which survive set_state). The optimum is the same either
  /// way (a warm answer that is not optimal, worse than doing nothing or far out is solved
  /// again cold in the same call; tests/test_history.cpp): the jump within the tie
  /// tolerance, the efforts within 1e-5 relative where cond(Pk) <= 1e6, but the last bits
  /// depend on the path the active set took: after this call they depend on the next state
  /// alone. noexcept, no heap.
  void forget_warm_starts() noexcept;

  [[nodiscard]] const Chain& chain() const noexcept { return chain_; }
  [[nodiscard]] const ForceTask& task() const noexcept { return task_; }
  [[nodiscard]] const SolverOptions& options() const noexcept { return options_; }
  [[nodiscard]] int task_size() const noexcept { return m_; }
  [[nodiscard]] int task_joint_count() const noexcept { return nt_; }
  /// The weights of the jump norms, one per task component (all 1 unless the task gives them).
  [[nodiscard]] const TaskVector& weights() const noexcept { return weights_; }
  /// ||W v|| for a vector over the task components; ||v|| when the weights are all 1.
  [[nodiscard]] double weighted_norm(const TaskVector& v) const noexcept {
    return weighted_ ? v.cwiseProduct(weights_).norm() : v.norm();
  }

  // State of the last successful set_state (valid while has_state()).
  [[nodiscard]] bool has_state() const noexcept { return has_state_; }
  [[nodiscard]] const Kinematics& kinematics() const noexcept { return fk_; }
  [[nodiscard]] const Jacobian& jacobian() const noexcept { return jacobian_; }   ///< 6 x n, task frame
  [[nodiscard]] const TaskMatrix& task_pinv() const noexcept { return p_; }       ///< P, m x nt
  [[nodiscard]] int rank() const noexcept { return rank_; }                       ///< rank of P
  [[nodiscard]] const TaskJointVector& torque() const noexcept { return tau_; }   ///< tau (nt)
  [[nodiscard]] const TaskVector& manipulator_force() const noexcept { return manipulator_force_; }  ///< P tau
  [[nodiscard]] const TaskVector& human_force() const noexcept { return human_force_; }
  [[nodiscard]] const TaskVector& task_force() const noexcept { return task_force_; }  ///< F = P tau + hF
  /// G(q) on the task joints when the bound is on the motor torque, else zero (nt).
  /// Computed on first use after set_state (it only matters against a finite torque limit).
  [[nodiscard]] const TaskJointVector& gravity_torque() const noexcept {
    if (!gravity_valid_) compute_gravity();
    return gravity_;
  }
  [[nodiscard]] bool motor_torque_bounded() const noexcept { return motor_bounded_; }
  [[nodiscard]] const TaskJointVector& torque_min() const noexcept { return torque_min_; }
  [[nodiscard]] const TaskJointVector& torque_max() const noexcept { return torque_max_; }
  /// True when the last set_state computed P through the normal equations (fast path), false
  /// when by SVD (near a singularity, rank deficient, or fast_paths off).
  [[nodiscard]] bool task_pinv_fast() const noexcept { return p_fast_; }
  /// True when the last solve's pinv(Pk) came from a fast path (LU for a square Pk, else the
  /// normal equations), false when by SVD.
  [[nodiscard]] bool reduced_pinv_fast() const noexcept { return pk_fast_; }
  /// Condition number of J_task at the last state: s_max / s_r, the largest over the
  /// smallest singular value that the rank decision of P keeps (r = rank()); the same as
  /// P's. NaN when rank() is 0 or there is no state. Large values (> 1e6) mean the pose is
  /// near a singularity and P, the torques and the jumps are unreliable. Computed on each
  /// call (an SVD of J_task, singular values only): noexcept, no heap.
  [[nodiscard]] double condition_number() const noexcept;
  /// Condition number of the reduced Pk of the last solve's fault set: s_max / s_r over the
  /// singular values its rank decision keeps (r = Result::rank_after). NaN when no column
  /// or no rank is left, or before any solve. noexcept, no heap.
  [[nodiscard]] double reduced_condition_number() const noexcept;
  /// Bit i: task joint i's motor torque breaks its limit before the fault (optimal then
  /// answers InfeasibleBeforeFault).
  [[nodiscard]] std::uint32_t prefault_torque_violation() const noexcept { return prefault_torque_violation_; }

 private:
  using TaskSquare = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, 0, kMaxTask, kMaxTask>;
  using HealthyPinv = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, 0, kMaxDof, kMaxTask>;
  /// Warm-start working sets, one per fault set (task-joint mask, nt <= kMaxDof).
  struct WarmTable {
    std::array<std::array<bvls::Bound, bvls::kMaxVariables>, (1u << kMaxDof)> active{};
    std::array<bool, (1u << kMaxDof)> valid{};
  };

  // P = pinv(J_task^T) through the small symmetric system when it is well conditioned;
  // false when the SVD must decide (see solver.cpp).
  bool fast_task_pinv() noexcept;
  void svd_task_pinv() noexcept;
  // Pseudo-inverse of the healthy columns of P, with the rank; fills pk_, pk_pinv_. Cached
  // per fault set until the next set_state.
  int reduce(std::uint32_t locked_task_mask) noexcept;
  bool fast_reduce() noexcept;
  double p_largest() noexcept;  // s_max(P), computed on demand in the fast path
  void paper_strategy(Strategy strategy, Result& out) noexcept;
  void optimal_strategy(Result& out) noexcept;
  bool optimal_robot_route(std::uint32_t locked) noexcept;
  bool optimal_human_route() noexcept;
  // Whether a warm-started box problem's answer (status s, in bvls_result_) may stand, or the
  // cold start must decide.
  bool warm_answer_holds(bvls::Status s, const bvls::Problem& pb) const noexcept;
  void optimal_stages(std::uint32_t locked, bool& capped, int& iterations) noexcept;
  // Stages 2 and 3 from stage 1's answer y1_, with the equality and bounds already in problem_.
  void later_stages(bool stage3_implied, bool& capped, int& iterations) noexcept;
  // Pivoted Gram-Schmidt on the rows of stage 1's matrix (problem_.C, before the later stages
  // replace it) over the variables not in `fixed`:
  // fills tie_rows_ with the rows that stay independent beyond the tie tolerance; returns
  // true when a row was dropped that is not dependent to rounding (a near-tie).
  bool independent_rows(std::uint32_t fixed) noexcept;
  void finish(Result& out) noexcept;
  void compute_gravity() const noexcept;

  Chain chain_;
  ForceTask task_;
  SolverOptions options_;
  int n_ = 0, m_ = 0, nt_ = 0;
  std::array<int, kMaxTask> rows_{};       // wrench row of each task component
  std::array<int, kMaxDof> columns_{};     // chain joint of each task joint
  TaskJointVector torque_min_, torque_max_;
  TaskJointVector torque_floor_, torque_ceiling_;  // the limits widened by bound_tolerance (constructor)
  bool motor_bounded_ = false;
  bool any_torque_limit_ = false;          // some task joint has a finite limit
  bool has_state_ = false;
  TaskVector weights_;                     // W's diagonal (m), all 1 by default
  bool weighted_ = false;                  // some weight differs from 1

  // State.
  Kinematics fk_;
  Jacobian jacobian_;
  TaskMatrix j_task_t_;        // nt x m would be J^T; we keep J_task (m x nt) here
  Eigen::JacobiSVD<TaskMatrix> svd_;
  TaskSquare gram_, gram_inv_;             // J J^T (m <= nt) or J^T J, and its inverse
  TaskMatrix p_;
  int rank_ = 0;
  bool p_fast_ = false;        // P came from the normal equations
  double p_scale_ = 0.0;       // largest singular value of P (valid when p_scale_valid_)
  bool p_scale_valid_ = false;
  double p_frobenius_ = 0.0;   // ||P||_F >= s_max(P)
  TaskJointVector tau_;
  mutable TaskJointVector gravity_;        // G(q) on the task joints, computed on demand
  mutable bool gravity_valid_ = false;
  TaskVector manipulator_force_, human_force_, human_min_, human_max_, task_force_;
  TaskVector human_floor_, human_ceiling_;  // the human's limits widened by bound_tolerance (set_state)

  // Per-fault workspace.
  std::array<int, kMaxDof> healthy_{};     // task-joint index of each healthy column
  int h_ = 0;
  TaskMatrix pk_;                          // m x h, the healthy columns of P
  Eigen::JacobiSVD<TaskMatrix> svd_k_;
  TaskSquare gram_k_, gram_k_inv_;         // Pk^T Pk (h < m) or Pk Pk^T (h > m), and its inverse
  HealthyPinv pk_pinv_;                    // h x m
  bool pk_fast_ = false;                   // pk_pinv_ came from a fast path (LU / normal equations)
  std::uint32_t reduced_mask_ = 0;         // fault set pk_ / pk_pinv_ belong to
  bool reduced_valid_ = false;
  int reduced_rank_ = 0;
  TaskVector jump0_;
  bvls::Problem problem_;
  bvls::Workspace bvls_ws_;
  bvls::Result bvls_result_;
  bvls::Vector x_stage_;                   // start point of each lexicographic stage
  bvls::Vector y1_;                        // stage 1's answer (scaled) and its working set
  std::array<bvls::Bound, bvls::kMaxVariables> y1_active_{};
  bvls::Vector x1_;                        // stage 1's answer unscaled, scale_ .* y1_
  bvls::Matrix stage1_c_;                  // stage 1's C and d, kept when a near-tie is tried
  bvls::RowVector stage1_d_;
  bvls::Matrix tie_work_;                  // independent_rows' scratch (m x n)
  std::array<int, kMaxTask> tie_rows_{};   // rows kept by independent_rows, in pivot order
  int tie_row_count_ = 0;
  bvls::RowVector tie_residual_;           // stage 1's residual at the tied answer
  bvls::Vector scale_;                     // column scaling of the variables, x = scale .* y
  bvls::Vector x_opt_;                     // the optimum [U; dh] of the last optimal solve
  bvls::Vector lo_, hi_;                   // bounds of y = [U; dh] / scale (optimal)
  TaskMatrix pk_scaled_;                   // Pk .* scale, rounding-noise columns zero
  std::uint32_t powerless_ = 0;            // healthy columns (k < h) that are rounding noise of P
  WarmTable warm_;                         // stage 1 of the general path
  WarmTable warm_robot_;                   // the robot's box problem of the fast route
  bvls::Vector route_start_;               // start of stage 1 from the route's answer
  std::array<bvls::Bound, bvls::kMaxVariables> route_active_{};
  bool route_start_valid_ = false;
  std::uint32_t prefault_torque_violation_ = 0;  // task joints whose G + tau breaks a limit
  mutable Eigen::JacobiSVD<TaskMatrix> svd_condition_;  // condition numbers, on demand
};

}  // namespace ftforce
