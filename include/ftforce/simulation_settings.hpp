// ftforce/simulation_settings.hpp — the settings of a physics simulation of a fault (the
// scenario's `simulation:` section, docs/scenario-format.md): plain values, no MuJoCo.
// Room: model of the simulation's inputs; read by scenario.cpp, used by simulation.cpp.
// Kept apart from simulation.hpp so that a scenario can be parsed in a build without MuJoCo.
#pragma once

#include "ftforce/fault.hpp"
#include "ftforce/solver.hpp"

#include <Eigen/Core>

#include <cmath>
#include <cstddef>

namespace ftforce::sim {

/// What the failing joint does from `Fault::at` on (docs/simulation.md).
enum class FaultKind {
  TaskTorqueLoss,  ///< the joint stops giving its task torque tau_k; its motor still holds G_k (the paper's model)
  TorqueLoss,      ///< the motor gives nothing: the joint loses G_k + tau_k
  Brake,           ///< the motor gives nothing and a brake holds the joint where it is
};
const char* to_string(FaultKind kind) noexcept;

/// How the tool is held (the jointly held object, a fixture, a wall).
enum class HoldType {
  Point,  ///< a ball joint at the tool point: transmits force only (force tasks)
  Weld,   ///< a fixture: transmits force and moment (wrench tasks)
  Wall,   ///< contact with a plane through the tool point, with friction
};
const char* to_string(HoldType type) noexcept;

/// How the tool is held, in SI units; docs/simulation.md ("The hold") gives the mapping onto
/// MuJoCo's soft constraints (solref, solimp, torquescale), which the tests check: a known
/// force on a point hold of stiffness k moves it F/k.
struct Hold {
  HoldType type = HoldType::Point;
  /// N/m: translational stiffness at the tool point (point and weld), or normal stiffness
  /// of the wall's contact.
  double stiffness = 1.0e8;
  /// N m/rad: (Weld) rotational stiffness about the tool point.
  double rotational_stiffness = 1.0e7;
  /// Of the hold's mode as simulated (1: critical, no ringing).
  double damping_ratio = 1.0;
  /// (Wall) the wall's outward normal in the base frame (towards the robot), unit length.
  Eigen::Vector3d normal = Eigen::Vector3d::UnitZ();
  /// (Wall) the friction coefficient of the contact.
  double friction = 1.0;
};

/// (kind: brake) The brake of a failed joint, in SI units, mapped onto MuJoCo as the hold is.
struct Brake {
  double stiffness = 1.0e6;    ///< N m/rad (N/m for a prismatic joint)
  double damping_ratio = 1.0;  ///< of the brake's mode as simulated
};

struct Fault {
  FaultSet joints;     ///< 0-based chain joints, all in the task
  double at = 0.5;     ///< s
  FaultKind kind = FaultKind::TaskTorqueLoss;
  Brake brake;         ///< (Brake) the brake's stiffness and damping
};

/// When the tool counts as moved (the event tool_moved): from its pose at the start.
struct MotionTolerance {
  double position = 0.01;                      ///< m
  double orientation = 2.0 * 3.14159265358979323846 / 180.0;  ///< rad (2 deg)
};

/// The human: an impedance around the tool's start pose whose intended force follows a
/// first-order loop toward their target (docs/simulation.md, "The human").
struct Human {
  double reaction_time = 0.2;   ///< s after the fault before the human's target becomes the strategy's
  double time_constant = 0.1;   ///< s, the first-order force loop (0: at once)
  double stiffness = 500.0;     ///< N/m, on the force components (a relaxed human arm)
  double damping = 20.0;        ///< N s/m
  double rotational_stiffness = 5.0;  ///< N m/rad, on the moment components (a wrist)
  double rotational_damping = 0.2;    ///< N m s/rad
};

struct Controller {
  /// The motors add G(q) from the model (the chain's inertials) to their torques.
  bool gravity_compensation = true;
  /// s over which the compensating torque U is ramped in (0: a step). The default keeps the
  /// switch-on from exciting the arm and the hold (docs/simulation.md, "The switch-on").
  double ramp = 0.02;
  /// Hz at which the controller's Solver runs (its U and human target are held between
  /// calls); 1 / rate must be a whole number of timesteps. 0: every timestep (1 kHz at the
  /// default timestep). G(q) and the joint-level PD terms act every timestep.
  double rate = 0.0;
  /// Null-space stabilisation of a redundant task: -1 on for redundant tasks (the default),
  /// 0 off, 1 on.
  int null_space = -1;
  double null_stiffness = 500.0;  ///< N m / rad (2000 is unstable at 1 kHz for the light planar3 links)
  double null_damping = 20.0;     ///< N m s / rad
  /// Joints outside the task (a wrist) are held at their start by this PD.
  double hold_stiffness = 200.0;  ///< N m / rad
  double hold_damping = 20.0;     ///< N m s / rad
  /// Viscous friction of every joint (no effect at rest), N m s / rad.
  double joint_damping = 0.5;
};

struct Settings {
  double duration = 2.0;   ///< s
  double timestep = 0.001; ///< s, physics and control step (the controller runs every step)
  bool gravity = true;     ///< the arm's weight acts (false: the world has no gravity)
  Hold hold;
  bool hold_given = false; ///< the file named a hold (else: point for force tasks, weld for wrench tasks)
  Fault fault;
  double detection_delay = 0.01;  ///< s from the fault to the controller's first compensating torque
  Strategy strategy = Strategy::RobotFirst;
  Human human;
  Controller controller;
  MotionTolerance motion_tolerance;
  /// Settling band: |F(t) - F(end)| <= band_relative * |static jump| + band_absolute over
  /// the force components (N), and likewise over the moment components with
  /// band_absolute_moment (N m).
  double band_relative = 0.02;
  double band_absolute = 0.01;         ///< N
  double band_absolute_moment = 0.001; ///< N m
};

/// How a control rate (Hz, Controller::rate when not 0) fits the physics step (s).
enum class RateFit {
  Fits,               ///< 1 / rate is a whole number of timesteps
  NotPositive,        ///< rate <= 0, NaN or infinite
  FasterThanPhysics,  ///< 1 / rate is shorter than one timestep
  NotWholeSteps,      ///< 1 / rate is not a whole number of timesteps
};
/// The fit, and in `steps` the timesteps per call of the Solver when it fits (else 1). One
/// rule for the scenario's messages, Settings' check and the simulation loop.
inline RateFit control_rate_fit(double rate, double timestep, std::size_t& steps) noexcept {
  steps = 1;
  if (!(rate > 0.0) || !std::isfinite(rate)) return RateFit::NotPositive;
  const double per_call = 1.0 / (rate * timestep);
  if (per_call < 1.0 - 1e-9) return RateFit::FasterThanPhysics;
  if (std::abs(per_call - std::round(per_call)) > 1e-9 * per_call) return RateFit::NotWholeSteps;
  steps = static_cast<std::size_t>(std::llround(per_call));
  return RateFit::Fits;
}

}  // namespace ftforce::sim
