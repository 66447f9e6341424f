// simulation.cpp — the fault in time with MuJoCo 2.2.2 (docs/simulation.md): one run put
// together from its pieces in src/sim/: the model (mjcf), the controller (FaultController,
// the library's), the hold sensor, the human and the summary; here the static model the run
// is compared with, the fault's injection into the motors, and the loop.
// Room: simulation layer. May touch MuJoCo (private), chain, kinematics, solver, scenario,
// and the pieces in src/sim/.
#include "ftforce/simulation.hpp"

#include "ftforce/analysis.hpp"
#include "ftforce/fault_controller.hpp"
#include "ftforce/kinematics.hpp"
#include "ftforce/report.hpp"
#include "sim/events.hpp"
#include "sim/hold_sensor.hpp"
#include "sim/human.hpp"
#include "sim/mjcf.hpp"
#include "sim/summary.hpp"

#include <mujoco/mujoco.h>

#include <Eigen/Geometry>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <limits>
#include <optional>
#include <stdexcept>
#include <string>

namespace ftforce::sim {
namespace {

using detail::task_has_moments;

Settings resolved(const Settings& in, const ForceTask& task) {
  Settings s = in;
  if (!s.hold_given) s.hold.type = task_has_moments(task) ? HoldType::Weld : HoldType::Point;
  return s;
}

std::string text(double v) {
  char buffer[32];
  std::snprintf(buffer, sizeof buffer, "%.6g", v);
  return buffer;
}

// The steps of a run and the first steps at which the fault and its detection act.
struct Schedule {
  std::size_t steps = 0;
  std::size_t fault_step = 0;
  std::size_t detect_step = 0;
};
// The first step k with k * timestep >= t (the loop's test, with its 1e-12 s slack).
std::size_t first_step(double t, double timestep) {
  return static_cast<std::size_t>(std::max(0.0, std::ceil((t - 1e-12) / timestep)));
}
Schedule schedule(const Settings& s) {
  Schedule out;
  out.steps = static_cast<std::size_t>(std::llround(s.duration / s.timestep));
  out.fault_step = first_step(s.fault.at, s.timestep);
  out.detect_step = first_step(s.fault.at + s.detection_delay, s.timestep);
  return out;
}

void check(const Settings& s, const Chain& chain, const ForceTask& task) {
  const auto bad = [](const std::string& what) { throw SimulationError("simulation: " + what); };
  if (!(s.timestep > 0.0) || !std::isfinite(s.timestep)) bad("timestep must be > 0 s");
  if (!(s.duration > 0.0) || !std::isfinite(s.duration)) bad("duration must be > 0 s");
  if (s.duration / s.timestep > 1.0e7) bad("duration / timestep exceeds 1e7 steps");
  std::size_t control_steps = 1;
  if (s.controller.rate != 0.0 && control_rate_fit(s.controller.rate, s.timestep, control_steps) != RateFit::Fits) {
    bad("controller.rate must be > 0 Hz with 1 / rate a whole number of timesteps");
  }
  if (s.fault.joints.empty()) bad("fault.joints is empty");
  for (int j : s.fault.joints.joints()) {
    if (std::find(task.joints.begin(), task.joints.end(), j) == task.joints.end()) {
      bad("fault joint " + std::to_string(j + 1) + " is not a task joint");
    }
  }
  if (!(s.fault.at > 0.0) || s.fault.at >= s.duration) bad("fault.at must lie in (0, duration)");
  if (!(s.detection_delay >= 0.0) || !std::isfinite(s.detection_delay)) bad("detection_delay must be >= 0 s");
  // The run has steps before the fault, at it and after the detection: else its numbers
  // would be those of a fault that never acted.
  const Schedule k = schedule(s);
  if (k.steps < 2) {
    bad("duration " + text(s.duration) + " s is shorter than two timesteps (" + text(s.timestep) +
        " s): the run needs a step before the fault and one after it");
  }
  const double last = static_cast<double>(k.steps - 1) * s.timestep;
  if (k.fault_step >= k.steps) {
    bad("fault.at " + text(s.fault.at) + " s comes after the last step (t = " + text(last) + " s of duration " +
        text(s.duration) + " s): the fault never acts");
  }
  if (k.detect_step >= k.steps) {
    bad("detection_delay " + text(s.detection_delay) + " s puts the detection at " +
        text(s.fault.at + s.detection_delay) + " s, after the last step (t = " + text(last) +
        " s): the controller never compensates; make the duration longer or the delay shorter");
  }
  if (s.hold.type == HoldType::Point && task_has_moments(task)) {
    bad("hold: point transmits no moment, and the task has moment components (use hold: weld)");
  }
  if (s.hold.type == HoldType::Wall && task_has_moments(task)) {
    bad("hold: wall transmits no moment, and the task has moment components (use hold: weld)");
  }
  if (chain.dof() > kMaxDof) bad("the chain has more joints than supported");
}

FaultControllerSettings controller_settings(const Settings& s) {
  FaultControllerSettings c;
  c.strategy = s.strategy;
  c.gravity = s.gravity;
  c.gravity_compensation = s.controller.gravity_compensation;
  c.weight_lost = s.fault.kind == FaultKind::TorqueLoss;
  c.ramp = s.controller.ramp;
  c.solve_every = 1;  // rate 0: every step; else check() has made sure it fits
  if (s.controller.rate != 0.0) (void)control_rate_fit(s.controller.rate, s.timestep, c.solve_every);
  c.null_space = s.controller.null_space;
  c.null_stiffness = s.controller.null_stiffness;
  c.null_damping = s.controller.null_damping;
  c.hold_stiffness = s.controller.hold_stiffness;
  return c;
}

// `ftforce solve`'s reason (which component or joint is beyond its limit) when the static
// solve at the start has no answer.
void throw_unless_answered(const Solver& paper, const Cooperation& state, Status status, const Settings& s) {
  if (static_cast<int>(status) < 0) {
    throw SimulationError("simulation: the static solve at the start fails: " +
                          report::explain(paper, state, status, &s.fault.joints, s.strategy));
  }
}

// What the static model predicts for this fault, beside the run: `ftforce solve`'s numbers
// (the paper's Solver on the scenario's chain at the start) and the controller's own answer
// at the start. `simulated` is the chain MuJoCo runs (its inertials give G).
// Returns the force the task commands before the fault (F = P tau + hF); adds `ftforce
// solve`'s warnings on the numbers (a force the arm cannot make, a pose near a singularity).
TaskVector static_model(const Chain& chain, const Chain& simulated, const ForceTask& task, const Cooperation& state,
                        const SolverOptions& options, const Settings& s, const FaultController& controller,
                        Summary& sum, std::vector<std::string>& warnings) {
  Solver paper(chain, task, options);
  Result paper_result;
  const Status paper_status = paper.solve(state, s.fault.joints, s.strategy, paper_result);
  throw_unless_answered(paper, state, paper_status, s);
  report::Report diagnosis = report::make_report(paper, state, chain.name());
  report::FaultReport fault;
  fault.faults = s.fault.joints;
  fault.condition_number = paper.reduced_condition_number();
  diagnosis.faults.push_back(fault);
  report::add_diagnostic_warnings(diagnosis);
  warnings.insert(warnings.end(), diagnosis.warnings.begin(), diagnosis.warnings.end());
  // The prediction for the kind: the final jump with the lost torque the loop compensates.
  Solver predictor = controller.solver();
  Result predicted;
  predictor.solve(controller.solver_state(), s.fault.joints, s.strategy, predicted);
  Eigen::VectorXd static_jump = paper_result.jump_at_fault;
  if (s.fault.kind == FaultKind::TorqueLoss && s.gravity) {
    // -P_k (tau_k + G_k): with or without compensation the dead motor loses its weight share.
    const JointVector g0 = gravity_torque(simulated, state.q);
    for (std::size_t i = 0; i < task.joints.size(); ++i) {
      const int j = task.joints[i];
      if (s.fault.joints.contains(j)) static_jump -= paper.task_pinv().col(static_cast<Eigen::Index>(i)) * g0[j];
    }
  }
  sum.paper_jump_at_fault = paper_result.jump_at_fault;
  sum.static_jump_at_fault = static_jump;
  sum.static_final_jump = paper_result.final_jump;
  sum.predicted_final_jump = predicted.final_jump;
  sum.redundant = controller.redundant();
  sum.null_space = controller.null_space();
  return paper.task_force();
}

// A hold that does not carry the commanded force before the fault (a weld on a force task
// also takes the moments the task leaves free; a weld at a wrist singularity): every jump is
// measured from the force it does carry, which the user must know.
void check_force_before(const ForceTask& task, const Settings& s, const TaskVector& commanded,
                        const Eigen::VectorXd& measured, std::vector<std::string>& warnings) {
  double f2 = 0.0, m2 = 0.0, fc = 0.0, mc = 0.0;
  for (Eigen::Index i = 0; i < commanded.size(); ++i) {
    const bool moment = static_cast<int>(task.components[static_cast<std::size_t>(i)]) >= 3;
    const double e = measured[i] - commanded[i];
    (moment ? m2 : f2) += e * e;
    (moment ? mc : fc) += commanded[i] * commanded[i];
  }
  const double force_off = std::sqrt(f2), moment_off = std::sqrt(m2);
  if (force_off <= 0.01 * std::sqrt(fc) + 0.01 && moment_off <= 0.01 * std::sqrt(mc) + 0.001) return;
  std::string measured_text, commanded_text;
  for (Eigen::Index i = 0; i < commanded.size(); ++i) {
    measured_text += (i ? ", " : "") + text(measured[i]);
    commanded_text += (i ? ", " : "") + text(commanded[i]);
  }
  std::string message = "before the fault the hold carries [" + measured_text + "] where the task commands [" +
                        commanded_text + "] (" + text(force_off) + " N" +
                        (task_has_moments(task) ? ", " + text(moment_off) + " N m" : std::string()) +
                        " away); the jumps are measured from what it carries: ";
  if (s.hold.type == HoldType::Weld && !task_has_moments(task)) {
    message += "a weld also takes the moments a force task leaves free (use hold: point)";
  } else {
    message += "the hold's constraint is not fixed by the joint torques at this pose (a weld at a wrist "
               "singularity?), or the arm is still moving at the fault";
  }
  warnings.push_back(message);
}

// The motors' torque limits (dof entries): the scenario's torque_limit for the task joints
// (as the Solver takes them), else the robot model's; none with torque_limit: none.
void motor_limits(const Chain& chain, const ForceTask& task, const SolverOptions& options, JointVector& lo,
                  JointVector& hi) {
  const double inf = std::numeric_limits<double>::infinity();
  lo.setConstant(chain.dof(), -inf);
  hi.setConstant(chain.dof(), inf);
  if (options.no_torque_limits) return;
  for (int j = 0; j < chain.dof(); ++j) {
    lo[j] = chain.joint(j).torque_min;
    hi[j] = chain.joint(j).torque_max;
  }
  const std::size_t nt = task.joints.size();
  if (static_cast<std::size_t>(options.torque_min.size()) == nt && static_cast<std::size_t>(options.torque_max.size()) == nt) {
    for (std::size_t i = 0; i < nt; ++i) {
      lo[task.joints[i]] = options.torque_min[static_cast<Eigen::Index>(i)];
      hi[task.joints[i]] = options.torque_max[static_cast<Eigen::Index>(i)];
    }
  }
}

// Throws Interrupted when the run's stop flag is set.
void poll(const RunOptions& run, std::size_t step, double t, double duration) {
  if (run.progress && step % 1000 == 0) run.progress();
  if (run.stop != nullptr && run.stop->load(std::memory_order_relaxed)) {
    throw Interrupted("simulation: interrupted at t = " + text(t) + " s of " + text(duration) + " s");
  }
}

// Every step: MuJoCo's warnings (it resets the state on a bad acceleration and carries on),
// and the finiteness and size of what the run reads. A run that goes unstable stops here.
class StabilityWatch {
 public:
  StabilityWatch(const mjData* d, const std::vector<std::string>& messages, const Settings& s)
      : messages_(messages), seen_(messages.size()), settings_(s) {
    for (int i = 0; i < mjNWARNING; ++i) counts_[static_cast<std::size_t>(i)] = d->warning[i].number;
  }
  void check(const mjData* d, int nv, double t, const TaskVector& force) const {
    std::string what;
    if (messages_.size() > seen_) {
      what = "MuJoCo: " + messages_[seen_].substr(messages_[seen_].rfind("MuJoCo: ", 0) == 0 ? 8 : 0);
    }
    for (int i = 0; i < mjNWARNING && what.empty(); ++i) {
      if (d->warning[i].number != counts_[static_cast<std::size_t>(i)]) what = "MuJoCo warning " + std::to_string(i);
    }
    for (int j = 0; j < nv && what.empty(); ++j) {
      if (!std::isfinite(d->qpos[j]) || !std::isfinite(d->qvel[j])) {
        what = "joint " + std::to_string(j + 1) + "'s position or velocity is not finite";
      } else if (std::abs(d->qvel[j]) > kMaxJointSpeed) {
        what = "joint " + std::to_string(j + 1) + " moves at " + text(d->qvel[j]) + " rad/s";
      }
    }
    if (what.empty() && !force.allFinite()) what = "the task force is not finite";
    if (what.empty()) return;
    for (char& c : what) {
      if (c == '\n' || c == '\r') c = ' ';
    }
    throw SimulationError("simulation: unstable at t = " + text(t) + " s (" + what + "): try a smaller timestep (now " +
                          text(settings_.timestep) + " s) or a lower hold or brake stiffness");
  }

 private:
  // Faster than any arm moves (about 10,000 rpm): only a diverging integration gets there.
  static constexpr double kMaxJointSpeed = 1.0e3;
  const std::vector<std::string>& messages_;
  std::size_t seen_;
  std::array<int, mjNWARNING> counts_{};
  const Settings& settings_;
};

}  // namespace

bool available() noexcept { return true; }

std::string mjcf(const Chain& chain, const ForceTask& task, const Cooperation& state, const Settings& settings) {
  const Chain model = detail::simulated_chain(chain, nullptr);
  const Settings s = resolved(settings, task);
  std::vector<std::string> warnings;
  const detail::WarningScope scope(warnings);
  std::string xml;
  (void)detail::compile(model, task, state.q, s, &xml);
  return xml;
}

Outcome simulate(const Chain& input_chain, const ForceTask& task, const Cooperation& state,
                 const SolverOptions& options, const Settings& settings_in, const RunOptions& run) {
  Outcome out;
  out.settings = resolved(settings_in, task);
  const Settings& s = out.settings;
  check(s, input_chain, task);
  const Chain chain = detail::simulated_chain(input_chain, &out.warnings);
  const int n = chain.dof();
  const int mt = static_cast<int>(task.components.size());
  for (Component c : task.components) out.components.emplace_back(ftforce::to_string(c));
  for (const Joint& joint : chain.joints()) out.joints.push_back(joint.name);
  if (state.q.size() != n) throw SimulationError("simulation: the state's q has the wrong size");

  // The controller: the library's FaultController on the simulated chain (its G).
  std::optional<FaultController> built;
  try {
    built.emplace(chain, task, options, state, controller_settings(s));
  } catch (const std::invalid_argument& e) {
    // The controller names only the status; the static solve says why, as `ftforce solve` does.
    Solver paper(input_chain, task, options);
    Result paper_result;
    throw_unless_answered(paper, state, paper.solve(state, s.fault.joints, s.strategy, paper_result), s);
    throw SimulationError(std::string("simulation: ") + e.what());
  }
  FaultController& controller = *built;
  const TaskVector commanded =
      static_model(input_chain, chain, task, state, options, s, controller, out.summary, out.warnings);
  const double t_detect = s.fault.at + s.detection_delay;
  (void)controller.detect(s.fault.joints, t_detect);

  // ---- MuJoCo ----
  std::vector<std::string> mujoco_warnings;
  const detail::WarningScope scope(mujoco_warnings);
  const JointVector q0 = state.q;
  const detail::CompiledModel compiled = detail::compile(chain, task, q0, s);
  mjModel* m = compiled.model.get();
  const detail::DataPtr data(mj_makeData(m));
  mjData* d = data.get();
  if (m->nv != n) throw SimulationError("simulation: the generated model has the wrong number of joints");
  detail::HoldSensor sensor(m, s.hold.type, task);
  std::array<int, kMaxDof> brake_eq{};
  for (int i = 0; i < n; ++i) {
    brake_eq[static_cast<std::size_t>(i)] = mj_name2id(m, mjOBJ_EQUALITY, ("brake" + std::to_string(i + 1)).c_str());
  }
  for (int i = 0; i < n; ++i) d->qpos[i] = q0[i];
  mj_forward(m, d);
  for (const std::string& w : mujoco_warnings) out.warnings.push_back(w);
  mujoco_warnings.clear();
  const StabilityWatch watch(d, mujoco_warnings, s);

  const std::size_t steps = schedule(s).steps;
  if (first_step(s.fault.at + s.human.reaction_time, s.timestep) >= steps) {
    out.warnings.push_back("human.reaction_time " + text(s.human.reaction_time) + " s puts the human's reaction at " +
                           text(s.fault.at + s.human.reaction_time) +
                           " s, after the last step: their target stays the force before the fault");
  }
  // A switch-on that outlasts the run: the summary's end is then a partial compensation.
  const double last_t = static_cast<double>(steps - 1) * s.timestep;
  const double detected_t = static_cast<double>(schedule(s).detect_step) * s.timestep;
  if (s.controller.ramp > 0.0 && detected_t + s.controller.ramp > last_t + 0.5 * s.timestep) {
    out.warnings.push_back("controller.ramp " + text(s.controller.ramp) + " s outlasts the run after the detection (" +
                           text(last_t - detected_t) +
                           " s): the compensation never reaches its full torque; make the duration longer or the "
                           "ramp shorter");
  }
  TaskVector weights = TaskVector::Ones(mt);
  if (task.weights.size() == static_cast<std::size_t>(mt)) {
    for (int i = 0; i < mt; ++i) weights[i] = task.weights[static_cast<std::size_t>(i)];
  }
  detail::SummaryAccumulator summary(task, weights, steps, s.fault.at, t_detect);
  detail::HumanModel human(task, controller.human_before(), state.human_min, state.human_max, s.human, s.fault.at,
                           s.timestep);
  JointVector torque_min, torque_max;
  motor_limits(input_chain, task, options, torque_min, torque_max);
  const Transform tool0 = tool_pose(chain, state.q);
  detail::EventMonitor events(chain, task, s, torque_min, torque_max, tool0);
  if (run.keep_series) out.samples.reserve(steps);

  ControlInput in;
  in.q.setZero(n);
  in.qd.setZero(n);
  ControlOutput command;
  JointVector torque(n);
  TaskVector force(mt);
  detail::Vector6 motion, rate, human_wrench;
  bool fault_on = false;
  Status reported = Status::Ok;  // the worst failure already warned about
  const bool tool_frame = task.frame == Frame::Tool;

  for (std::size_t step = 0; step < steps; ++step) {
    const double t = static_cast<double>(step) * s.timestep;
    poll(run, step, t, s.duration);
    d->time = t;
    if (t >= s.fault.at - 1e-12 && !fault_on) {
      fault_on = true;
      if (s.fault.kind == FaultKind::Brake) {
        for (int j = 0; j < n; ++j) {
          if (!s.fault.joints.contains(j)) continue;
          const int e = brake_eq[static_cast<std::size_t>(j)];
          // Joint equality in 2.2.2: q1 - qpos0_1 = polycoef[0]; lock where the joint is now.
          m->eq_data[e * mjNEQDATA + 0] = d->qpos[j] - m->qpos0[j];
          m->eq_active[e] = 1;
        }
      }
    }
    mj_step1(m, d);
    sensor.kinematics(m, d);
    in.t = t;
    for (int i = 0; i < n; ++i) {
      in.q[i] = d->qpos[i];
      in.qd[i] = d->qvel[i];
    }
    const Status st = controller.update(in, command);
    if (command.solved && static_cast<int>(st) < 0 && static_cast<int>(st) < static_cast<int>(reported)) {
      out.warnings.push_back(std::string("the controller's Solver answered ") + ftforce::to_string(st) +
                             " at t = " + text(t) + " s; it keeps the last answer");
      reported = st;
    }
    // The plant: a failed motor gives its weight share only (task_torque_loss) or nothing;
    // every motor gives at most its limit.
    for (int j = 0; j < n; ++j) {
      double motor = command.torque[j];
      if (fault_on && s.fault.joints.contains(j)) {
        motor = s.fault.kind == FaultKind::TaskTorqueLoss ? command.gravity[j] : 0.0;
      }
      torque[j] = events.motor(t, j, motor);
      d->qfrc_applied[j] = torque[j];
    }
    // The human's hand on the tool: their force, from the tool's motion since the start.
    const Eigen::Matrix3d& rot = sensor.tool_rotation();
    const Eigen::Vector3d moved = sensor.tool_position() - tool0.translation();
    const Eigen::AngleAxisd turned(rot * tool0.linear().transpose());
    const detail::Vector6 velocity = sensor.tool_velocity(d);
    motion.head<3>() = moved;
    motion.tail<3>() = turned.angle() * turned.axis();
    rate = velocity;
    if (tool_frame) {
      motion.head<3>() = rot.transpose() * motion.head<3>();
      motion.tail<3>() = rot.transpose() * motion.tail<3>();
      rate.head<3>() = rot.transpose() * velocity.head<3>();
      rate.tail<3>() = rot.transpose() * velocity.tail<3>();
    }
    human.update(t, motion, rate, command.human_target);
    human_wrench.setZero();
    for (int i = 0; i < mt; ++i) human_wrench[static_cast<int>(task.components[static_cast<std::size_t>(i)])] = human.force()[i];
    if (tool_frame) {
      human_wrench.head<3>() = rot * human_wrench.head<3>();
      human_wrench.tail<3>() = rot * human_wrench.tail<3>();
    }
    sensor.add_wrench(human_wrench, d->qfrc_applied);
    mj_step2(m, d);
    // The wrench on the hold is the task force: the motors' and the human's hand together.
    sensor.read(m, d);
    sensor.task_force(force);
    watch.check(d, n, t, force);

    if (fault_on) events.human(t, human.at_limit(), human.wanted(), state.human_min, state.human_max);
    events.joints(t, in.q);
    events.tool(t, sensor.tool_position(), rot);
    if (s.hold.type == HoldType::Wall) events.contact(t, sensor.in_contact());
    if (step + 1 == steps) {
      out.summary.hold_wrench_world = sensor.wrench_world();
      const std::vector<double> raw = sensor.hold_efc_force(d);
      out.summary.hold_efc_force = Eigen::Map<const Eigen::VectorXd>(raw.data(), static_cast<Eigen::Index>(raw.size()));
    }
    summary.add(t, force, human.force(), sensor.lock_torque());
    if (run.keep_series) {
      Sample sample;
      sample.t = t;
      sample.force = force;
      sample.human = human.force();
      sample.torque = torque;
      sample.q = in.q;
      sample.lock_torque = sensor.lock_torque();
      out.samples.push_back(std::move(sample));
    }
  }

  // ---- summary ----
  Summary& sum = out.summary;
  sum.solver_status = controller.worst_status();
  Eigen::VectorXd force_part = sum.static_jump_at_fault, moment_part = sum.static_jump_at_fault;
  for (int i = 0; i < mt; ++i) (static_cast<int>(task.components[static_cast<std::size_t>(i)]) >= 3 ? force_part : moment_part)[i] = 0.0;
  const double band = s.band_relative * force_part.norm() + s.band_absolute;
  const double band_moment = s.band_relative * moment_part.norm() + s.band_absolute_moment;
  summary.finish(band, band_moment, sum);
  sum.human_min = state.human_min;
  sum.human_max = state.human_max;
  sum.events = events.events();
  check_force_before(task, s, commanded, sum.force_before, out.warnings);
  constexpr std::size_t kEventWarnings = 10;
  for (std::size_t i = 0; i < sum.events.size() && i < kEventWarnings; ++i) {
    out.warnings.push_back("t = " + text(sum.events[i].time) + " s: " + to_string(sum.events[i].kind) + ": " +
                           sum.events[i].detail);
  }
  if (sum.events.size() > kEventWarnings) {
    out.warnings.push_back(std::to_string(sum.events.size() - kEventWarnings) + " more events in the summary");
  }
  return out;
}

Outcome simulate(const Scenario& scenario, const RunOptions& run) {
  if (!scenario.simulation) throw SimulationError(scenario.source + ": the scenario has no 'simulation:' section");
  // The scenario's policies, by the library's own function (as `ftforce solve` and Python
  // apply them): `on_unreachable: error` makes a force the arm cannot make a ScenarioError at
  // manipulator.force, and so is a state whose numbers overflow. Its warnings are not taken:
  // static_model gives the same ones for the run's fault (with its condition number).
  (void)analysis::before_fault(scenario);
  return simulate(scenario.chain, scenario.task, scenario.state, scenario.options, *scenario.simulation, run);
}

}  // namespace ftforce::sim
