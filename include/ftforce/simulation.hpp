// ftforce/simulation.hpp — the fault in time: a MuJoCo simulation of the arm holding its
// task force, the joint failing, the controller compensating through the real-time Solver
// and the human reacting (docs/simulation.md).
// Room: simulation layer (setup and batch work: allocates, throws SimulationError). MuJoCo
// is a private dependency; without it (FTFORCE_WITH_MUJOCO=OFF) available() is false and
// simulate() throws.
#pragma once

#include "ftforce/scenario.hpp"
#include "ftforce/simulation_settings.hpp"
#include "ftforce/solver.hpp"

#include <stdexcept>
#include <string>
#include <vector>

namespace ftforce::sim {

/// A simulation that cannot run (a bad model, a MuJoCo error, settings that do not fit the
/// task). what() is one line.
class SimulationError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// True when the library was built with MuJoCo.
bool available() noexcept;

/// One physics step. Vectors over the task components have m entries (task order), over
/// joints the chain's dof.
struct Sample {
  double t = 0.0;                ///< s
  Eigen::VectorXd force;         ///< the total task force F = robot's (from the hold) + human's
  Eigen::VectorXd human;         ///< the human's force
  Eigen::VectorXd torque;        ///< each joint's motor torque
  Eigen::VectorXd q;             ///< each joint's position
  Eigen::VectorXd lock_torque;   ///< each joint's brake reaction torque (0 unless braked)
};

/// What the run shows, beside what the static model predicts. Jumps are dF = F~ - F.
struct Summary {
  Eigen::VectorXd force_before;         ///< F just before the fault
  Eigen::VectorXd jump_at_fault;        ///< simulated, the last step before the first compensating torque
  Eigen::VectorXd static_jump_at_fault; ///< the static prediction for the kind: dF0; -P_k (tau_k + G_k) for torque_loss
  Eigen::VectorXd paper_jump_at_fault;  ///< the paper's dF0 = -P_k tau_k (as `ftforce solve`)
  Eigen::VectorXd final_jump;           ///< simulated, at the end
  Eigen::VectorXd static_final_jump;    ///< the strategy's final jump (as `ftforce solve`)
  /// The strategy's final jump for the torque the controller compensates (the lost
  /// G_k + tau_k for torque_loss under gravity compensation; else static_final_jump).
  Eigen::VectorXd predicted_final_jump;
  double peak_jump_norm = 0.0;          ///< max over t >= at of |F(t) - F before|
  double settling_time = 0.0;           ///< s after the fault until F stays within the band of F(end); NaN: never
  double band = 0.0;                    ///< the settling band, N
  double human_peak = 0.0;              ///< max over t of |human force|
  double brake_peak = 0.0;              ///< max |lock torque|, N m
  bool redundant = false;               ///< the task joints have a self-motion
  bool null_space = false;              ///< the null-space stabilisation was on
  Status solver_status = Status::Ok;    ///< the worst status the controller's Solver gave
  /// At the last step, world frame: the robot's wrench on the hold at the tool point as
  /// ftforce reads it (from the hold's generalized force, J^T w = -qfrc_hold; moments 0 for
  /// a point hold), and MuJoCo's own efc_force of the hold's rows (3 for point, 6 for weld;
  /// empty for a wall). Kept to show why the former: see docs/simulation.md.
  Eigen::VectorXd hold_wrench_world;
  Eigen::VectorXd hold_efc_force;
};

struct Outcome {
  std::vector<std::string> components;  ///< "fx", ... in task order
  std::vector<std::string> joints;      ///< joint names
  std::vector<Sample> samples;
  Summary summary;
  Settings settings;                    ///< as run (defaults resolved)
  std::vector<std::string> warnings;    ///< light links, MuJoCo warnings, solver statuses
};

/// The MJCF text the simulation loads for this chain, task joints and settings (for
/// inspection; light links already added where the chain has no inertials).
std::string mjcf(const Chain& chain, const ForceTask& task, const Cooperation& state, const Settings& settings);

/// Runs the simulation. `task` resolved (resolve_task), `state` as a Scenario holds it.
Outcome simulate(const Chain& chain, const ForceTask& task, const Cooperation& state, const SolverOptions& options,
                 const Settings& settings);
/// The scenario's simulation (its `simulation:` section; SimulationError without one).
Outcome simulate(const Scenario& scenario);

/// Output: CSV (one row per step, columns t, f_<c>, h_<c>, tau_<j>, q_<j>, lock_<j>; joints
/// 1-based), JSON ({"summary": ..., "series": {column: [...]}}), and the summary alone.
std::string to_csv(const Outcome& outcome);
std::string to_json(const Outcome& outcome);
std::string summary_json(const Outcome& outcome);
std::string summary_csv(const Outcome& outcome);

}  // namespace ftforce::sim
