// ftforce/fault_controller.hpp — the control law of a fault in time: the motor torques of an
// arm that holds its task force, and after a detected fault compensates it through the
// real-time Solver (docs/simulation.md, "The controller"). The same class runs inside
// `ftforce simulate`; a real control loop can run it too.
// Room: simulation layer, its controller. Construction allocates and throws
// std::invalid_argument; detect(), update() and reset() are noexcept and never allocate.
// Touches chain, kinematics and solver; no MuJoCo.
#pragma once

#include "ftforce/chain.hpp"
#include "ftforce/fault.hpp"
#include "ftforce/kinematics.hpp"
#include "ftforce/solver.hpp"
#include "ftforce/task.hpp"

#include <Eigen/SVD>

#include <cstddef>
#include <cstdint>

namespace ftforce {

/// Fixed for the controller's life.
struct FaultControllerSettings {
  Strategy strategy = Strategy::RobotFirst;  ///< what the Solver runs after the detection
  /// The arm's weight acts: the motors add G(q) (from the chain's inertials) when
  /// gravity_compensation is on. false: G = 0.
  bool gravity = true;
  bool gravity_compensation = true;
  /// The failed motor gives nothing (its weight share G_k is lost as well as tau_k): the
  /// Solver compensates G_k + tau_k (it solves with the task torques tau + G(q before)).
  /// false: the paper's model, only tau_k is lost.
  bool weight_lost = false;
  /// s over which U is ramped in after the detection (0: at once).
  double ramp = 0.02;
  /// update() calls per Solver call after the detection (1: every call); the Solver's
  /// answer is held in between, as a digital controller's hold.
  std::size_t solve_every = 1;
  /// Null-space stabilisation of a redundant task: -1 on when the task joints have a
  /// self-motion (rank(J_task) < number of task joints), 0 off, 1 on.
  int null_space = -1;
  double null_stiffness = 500.0;  ///< N m/rad
  double null_damping = 20.0;     ///< N m s/rad
  /// Joints outside the task are held at their start by this stiffness (N m/rad); their
  /// damping is the drive's (not computed here).
  double hold_stiffness = 200.0;
  /// The controller's Solver counts singular values below this fraction of the largest as
  /// zero (or below the task's rank_tolerance when that is larger). A measured pose is off
  /// the planned one by noise: where the fault leaves Pk rank deficient at the plan (a
  /// redundant wrench task), its last singular value at the measured pose is of the size of
  /// that noise, and the task's 1e-10 would take it for a direction and ask for a U of 1e7
  /// N m (docs/simulation.md, "The controller").
  double rank_tolerance = 1e-6;
};

/// The measured state of one control step: positions and velocities of every joint.
struct ControlInput {
  double t = 0.0;   ///< s
  JointVector q;    ///< rad or m, dof entries
  JointVector qd;   ///< rad/s or m/s, dof entries
};

/// What one control step commands.
struct ControlOutput {
  JointVector torque;         ///< motor torque (N m) or force (N) of every joint, dof entries
  JointVector gravity;        ///< its G(q) part (zero without gravity or compensation)
  TaskVector human_target;    ///< the human force the strategy asks for (task order): hF before the detection
  double ramp = 0.0;          ///< the factor on U, 0 before the detection, 1 once ramped in
  bool compensating = false;  ///< the detection has come
  bool solved = false;        ///< the Solver ran in this step
  Status status = Status::Ok; ///< its answer when it ran; else Ok
};

/// Before the detection every motor gives G(q) + tau (tau: the task torques of the state
/// before the fault); joints outside the task are held at their start. From the detection
/// on, the healthy task joints give G(q) + tau + ramp * U + the null-space term, with U the
/// Solver's torque change for the fault at the measured pose; a failed joint's command is
/// left at G(q) + tau (its motor does not deliver it). When the Solver gives no answer, the
/// last one is kept.
class FaultController {
 public:
  /// `chain` gives the kinematics and, with gravity and compensation on, G(q) (it needs
  /// inertials then); `task` resolved (resolve_task); `before` the state before the fault
  /// (its manipulator force or torques and the human's force and limits). Throws
  /// std::invalid_argument when the state has no answer or a setting is out of range.
  FaultController(const Chain& chain, const ForceTask& task, const SolverOptions& options, const Cooperation& before,
                  const FaultControllerSettings& settings = {});

  /// The fault detector's report: `faults` failed (0-based chain joints, all in the task),
  /// known from time `t` (s) on. InvalidInput for an empty or foreign set or a
  /// non-finite time (nothing changes then).
  Status detect(const FaultSet& faults, double t) noexcept;
  /// One control step. InvalidInput for wrong sizes or non-finite values (the output is
  /// then the last one); else the step's status: the Solver's when it ran (an answer < 0
  /// keeps the previous U), Ok otherwise.
  Status update(const ControlInput& in, ControlOutput& out) noexcept;
  /// Back to before the detection (the Solver's warm starts forgotten).
  void reset() noexcept;

  [[nodiscard]] int dof() const noexcept { return n_; }
  [[nodiscard]] const Solver& solver() const noexcept { return solver_; }
  [[nodiscard]] const FaultControllerSettings& settings() const noexcept { return settings_; }
  /// The task torques tau of the state before the fault (task order).
  [[nodiscard]] const TaskJointVector& torque_before() const noexcept { return tau_; }
  /// The human force before the fault (task order).
  [[nodiscard]] const TaskVector& human_before() const noexcept { return human0_; }
  /// What the Solver is given at each call (with the measured q): the task torques tau (plus
  /// G before the fault when its weight share is lost) and the human's force and limits.
  [[nodiscard]] const Cooperation& solver_state() const noexcept { return control_state_; }
  /// The joint positions of the state before the fault, which the holds return to.
  [[nodiscard]] const JointVector& q_before() const noexcept { return q0_; }
  /// The task joints have a self-motion at the state before the fault.
  [[nodiscard]] bool redundant() const noexcept { return redundant_; }
  [[nodiscard]] bool null_space() const noexcept { return null_space_; }
  [[nodiscard]] bool detected() const noexcept { return detected_; }
  [[nodiscard]] const FaultSet& faults() const noexcept { return faults_; }
  /// The Solver's last answer (valid once a solve succeeded).
  [[nodiscard]] const Result& result() const noexcept { return result_; }
  /// The worst status any Solver call gave since the construction or reset: the most
  /// negative when one failed, else the largest.
  [[nodiscard]] Status worst_status() const noexcept { return static_cast<Status>(worst_); }

 private:
  Chain chain_;
  ForceTask task_;
  FaultControllerSettings settings_;
  Solver solver_;
  int n_ = 0, m_ = 0, nt_ = 0;
  std::array<int, kMaxDof> task_index_{};  // task-joint index of each chain joint, -1 outside the task
  bool gravity_model_ = false;             // G(q) is computed (gravity, compensation and inertials)
  JointVector q0_;
  TaskJointVector tau_;
  TaskVector human0_;
  Cooperation control_state_;              // what the Solver is given: tau (+ G before) and the human's
  bool redundant_ = false;
  bool null_space_ = false;

  // The run.
  bool detected_ = false;
  FaultSet faults_;
  double detected_at_ = 0.0;
  std::size_t compensating_steps_ = 0;
  TaskJointVector u_;
  TaskVector human_target_;
  Result result_;
  int worst_ = 0;

  // Workspace.
  Kinematics fk_;
  Jacobian jacobian_;
  TaskMatrix j_task_;
  Eigen::JacobiSVD<TaskMatrix> svd_;
  Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, 0, kMaxDof, kMaxDof> projector_;
  TaskJointVector e_, stab_;
  JointVector gravity_;
};

}  // namespace ftforce
