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

#include <atomic>
#include <functional>
#include <limits>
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

/// A run stopped by RunOptions::stop (Ctrl-C on the command line, in Python). what() is
/// one line naming the simulated time it stopped at.
class Interrupted : public std::runtime_error {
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

/// What the run notices as it goes (docs/simulation.md, "Events").
enum class EventKind {
  ContactLost,   ///< (wall) the tool left the wall: the contact's normal force went to 0
  HumanAtLimit,  ///< a component of the human's force reached a limit (index: the component)
  JointAtLimit,  ///< a joint left its position range (index: the joint)
  TorqueAtLimit, ///< a motor was asked for more than its limit and gave its limit (index: the joint)
  ToolMoved,     ///< the tool moved or turned more than Settings::motion_tolerance from its start
};
const char* to_string(EventKind kind) noexcept;

/// The first time each condition came up (per component or joint).
struct Event {
  double time = 0.0;       ///< s
  EventKind kind = EventKind::ToolMoved;
  int index = -1;          ///< the component (task order) or joint (0-based) it concerns; -1 none
  std::string detail;      ///< one line, joints 1-based, values with their units
};

/// What the run shows, beside what the static model predicts. Jumps are dF = F~ - F. No
/// number adds N to N m: norms are over the force components (N) or over the moment
/// components (N m), apart; the weighted norm is the task's own (its weights).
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
  double peak_force_jump = 0.0;         ///< N: max over t >= at of |force part of F(t) - F before|
  double final_force_jump_norm = 0.0;   ///< N: |force part of the final jump|
  double peak_moment_jump = 0.0;        ///< N m, likewise (0 when the task has no moment)
  double final_moment_jump_norm = 0.0;  ///< N m
  bool has_moments = false;             ///< the task has moment components
  /// max over t >= at of ||W (F(t) - F before)|| with the task's weights; NaN without weights.
  double peak_weighted_jump = std::numeric_limits<double>::quiet_NaN();
  /// s after the fault from which F stays within the band of F(end) (force and moment parts
  /// each within theirs); NaN when it is not within it for the last tenth of the time after
  /// the fault (it has not settled).
  double settling_time = std::numeric_limits<double>::quiet_NaN();
  double band = 0.0;                    ///< the settling band of the force part, N
  double band_moment = 0.0;             ///< of the moment part, N m
  Eigen::VectorXd human_peak;           ///< per component, the human's force of largest magnitude (signed)
  Eigen::VectorXd human_min, human_max; ///< the human's limits per component (+-inf: none)
  double brake_peak = 0.0;              ///< max |lock torque|, N m
  bool redundant = false;               ///< the task joints have a self-motion
  bool null_space = false;              ///< the null-space stabilisation was on
  Status solver_status = Status::Ok;    ///< the worst status the controller's Solver gave
  std::vector<Event> events;            ///< in time order
  /// At the last step, world frame: the wrench on the hold at the tool point as ftforce
  /// reads it (from the hold's generalized force, J^T w = -qfrc_hold; moments 0 for a point
  /// hold), and MuJoCo's own efc_force of the hold's rows (3 for point, 6 for weld; empty
  /// for a wall). Kept to show why the former: see docs/simulation.md.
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

/// How a run is carried out (not what it simulates).
struct RunOptions {
  /// Keep every step in Outcome::samples (the series); false: only the summary, in memory
  /// bounded by the summary's record (at most 2^16 boxes of the task force), whatever the
  /// number of steps.
  bool keep_series = true;
  /// Read every step; when set, the run throws Interrupted.
  const std::atomic<bool>* stop = nullptr;
  /// Called about every 1000 steps on the running thread (e.g. to look for a signal and
  /// set *stop); may be empty.
  std::function<void()> progress;
};

/// The MJCF text the simulation loads for this chain, task joints and settings (for
/// inspection; light links already added where the chain has no inertials).
std::string mjcf(const Chain& chain, const ForceTask& task, const Cooperation& state, const Settings& settings);

/// Runs the simulation. `task` resolved (resolve_task), `state` as a Scenario holds it.
Outcome simulate(const Chain& chain, const ForceTask& task, const Cooperation& state, const SolverOptions& options,
                 const Settings& settings, const RunOptions& run = {});
/// The scenario's simulation (its `simulation:` section; SimulationError without one).
Outcome simulate(const Scenario& scenario, const RunOptions& run = {});

/// Output: CSV (one row per step, columns t, f_<c>, h_<c>, tau_<j>, q_<j>, lock_<j>; joints
/// 1-based), JSON ({"summary": ..., "series": {column: [...]}}), and the summary alone.
std::string to_csv(const Outcome& outcome);
std::string to_json(const Outcome& outcome);
std::string summary_json(const Outcome& outcome);
std::string summary_csv(const Outcome& outcome);

}  // namespace ftforce::sim
