// src/sim/mjcf.hpp — the MuJoCo model of a simulation (private to the simulation layer): the
// chain the simulation runs (light links where the robot has no inertials), the MJCF text of
// the arm, its hold and its brakes, and the loaded mjModel with ftforce's MuJoCo handlers.
// Room: simulation layer, its model. Touches MuJoCo, chain, kinematics, simulation_settings.
#pragma once

#include "ftforce/chain.hpp"
#include "ftforce/kinematics.hpp"
#include "ftforce/simulation_settings.hpp"
#include "ftforce/task.hpp"

#include <mujoco/mujoco.h>

#include <array>
#include <memory>
#include <string>
#include <vector>

namespace ftforce::sim::detail {

struct ModelDeleter {
  void operator()(mjModel* m) const noexcept { mj_deleteModel(m); }
};
struct DataDeleter {
  void operator()(mjData* d) const noexcept { mj_deleteData(d); }
};
using ModelPtr = std::unique_ptr<mjModel, ModelDeleter>;
using DataPtr = std::unique_ptr<mjData, DataDeleter>;

/// Rotor inertia of every joint (kg m^2): keeps light distal links stable at 1 kHz; no
/// static effect.
inline constexpr double kArmature = 0.01;
/// The radius of the tool's sphere against a wall (m).
inline constexpr double kTipRadius = 0.01;

/// The chain the simulation and its controller use: `chain`, with the documented light link
/// (0.1 kg at the link frame's origin) for every link without inertials, and a warning
/// saying so added to `warnings` (when not null).
Chain simulated_chain(const Chain& chain, std::vector<std::string>* warnings);

/// True when the task has a moment component (mx, my, mz).
bool task_has_moments(const ForceTask& task);

/// MuJoCo's parameters of one soft constraint row made from an SI spring (docs/simulation.md,
/// "The hold"). MuJoCo 2.2.2 (direct solref, flat solimp at d, R = (1 - d) / d * A with A
/// the row's inverse weight, K = solref_k / d^2, B = solref_b / d) makes the row a spring of
/// stiffness K d / R and damping B / R whose mode moves the apparent mass 1 / ((1 - d) A) at
/// omega^2 = K d^2, and passes the share d of a force change at once. d is the least that
/// keeps omega at most kResolved per timestep: a spring the step resolves is simulated as the
/// spring it is (d small); a stiffer one keeps its stiffness, and its mode is slowed to
/// kResolved / timestep by a larger apparent mass (d up to 0.9999).
struct SoftConstraint {
  double impedance = 0.99;     ///< d
  double solref_k = 0.0;       ///< solref = [-solref_k, -solref_b]
  double solref_b = 0.0;
  double apparent_mass = 0.0;  ///< kg (kg m^2 for a rotation), 1 / ((1 - d) A)
  double frequency = 0.0;      ///< rad/s, of the row's mode as simulated
};
inline constexpr double kResolved = 0.2;  ///< rad of the mode per timestep at most
SoftConstraint soft_constraint(double stiffness, double damping_ratio, double inverse_weight, double timestep);

/// Every soft constraint of a model, from the settings' SI values and the inverse weights of
/// its compiled form (which do not depend on these parameters).
struct ModelSoftness {
  SoftConstraint hold;         ///< the hold's translation rows (point, weld) or the wall's contact
  double torquescale = 1.0;    ///< (weld) scales the rotation rows' Jacobian to the rotational stiffness
  std::array<SoftConstraint, kMaxDof> brake{};
};
ModelSoftness model_softness(const mjModel* m, const Settings& settings);

/// The MJCF of `chain` (a simulated_chain) at the start pose q0, with the settings' hold at
/// the tool pose `tool_world`, one inactive brake per joint, the joint damping of the
/// controller's settings (the drives' velocity loops), and the soft constraints of
/// `softness` (placeholders when null: for the first compile, which gives the inverse
/// weights).
std::string build_mjcf(const Chain& chain, const ForceTask& task, const JointVector& q0, const Settings& settings,
                       const Transform& tool_world, const ModelSoftness* softness);

/// The compiled model of the settings: compiled once for MuJoCo's inverse weights, its soft
/// constraints computed from them, compiled again with them. `xml` (when not null) gets the
/// final MJCF text.
struct CompiledModel {
  ModelPtr model;
  ModelSoftness softness;
};
CompiledModel compile(const Chain& chain, const ForceTask& task, const JointVector& q0, const Settings& settings,
                      std::string* xml = nullptr);

/// The compiled model of an MJCF text. MuJoCo's warnings of the calling thread go to the
/// sink of a WarningScope; its errors are thrown as SimulationError.
ModelPtr load(const std::string& xml);

/// While it lives, MuJoCo's warnings on this thread are appended to `sink` (at most 20).
class WarningScope {
 public:
  explicit WarningScope(std::vector<std::string>& sink) noexcept;
  ~WarningScope();
  WarningScope(const WarningScope&) = delete;
  WarningScope& operator=(const WarningScope&) = delete;

 private:
  std::vector<std::string>* previous_;
};

}  // namespace ftforce::sim::detail
