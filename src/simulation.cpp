// simulation.cpp — the fault in time with MuJoCo 2.2.2 (docs/simulation.md): the MJCF of a
// Chain, the hold, the fault kinds, the controller with the real-time Solver in the loop,
// the human's first-order response, and the summary against the static model.
// Room: simulation layer. May touch MuJoCo (private), chain, kinematics, solver, scenario.
// MuJoCo 2.2.2 specifics relied on (and checked by tests/test_simulation.cpp): eq_active
// lives in mjModel, so a brake is an inactive joint equality switched on at run time; the
// anchors of connect/weld are taken at qpos0, so every joint's `ref` is its start position.
#include "ftforce/simulation.hpp"

#include "ftforce/kinematics.hpp"
#include "ftforce/report.hpp"

#include <mujoco/mujoco.h>

#include <Eigen/Geometry>
#include <Eigen/SVD>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <limits>
#include <memory>
#include <mutex>
#include <sstream>

namespace ftforce::sim {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

// ---- MuJoCo's messages ---------------------------------------------------------------------
// Without handlers MuJoCo writes MUJOCO_LOG.TXT into the working folder on a warning and
// calls exit() on an error. The handlers are process-wide (MuJoCo has no other hook in
// 2.2.2): warnings are collected for the running simulation of this thread, errors become
// exceptions. Throwing through MuJoCo's C frames is what MuJoCo's own Python bindings do; it
// relies on the unwind tables x86-64 and aarch64 compilers emit for C by default.
thread_local std::vector<std::string>* t_warnings = nullptr;

void on_warning(const char* message) {
  if (t_warnings != nullptr && t_warnings->size() < 20) t_warnings->push_back(std::string("MuJoCo: ") + message);
}
[[noreturn]] void on_error(const char* message) { throw SimulationError(std::string("MuJoCo: ") + message); }

void install_handlers() {
  static std::once_flag once;
  std::call_once(once, [] {
    mju_user_warning = on_warning;
    mju_user_error = on_error;
  });
}

struct ModelDeleter {
  void operator()(mjModel* m) const noexcept { mj_deleteModel(m); }
};
struct DataDeleter {
  void operator()(mjData* d) const noexcept { mj_deleteData(d); }
};

// ---- MJCF --------------------------------------------------------------------------------

std::string num(double v) {
  char buffer[32];
  std::snprintf(buffer, sizeof buffer, "%.17g", v == 0.0 ? 0.0 : v);
  return buffer;
}
std::string vec(const Eigen::Vector3d& v) { return num(v.x()) + " " + num(v.y()) + " " + num(v.z()); }
std::string pose(const Transform& t) {
  const Eigen::Quaterniond q(t.linear());
  return "pos=\"" + vec(t.translation()) + "\" quat=\"" + num(q.w()) + " " + num(q.x()) + " " + num(q.y()) + " " +
         num(q.z()) + "\"";
}

// The documented light link of a model without inertials: 0.1 kg at the link frame's origin.
constexpr double kLightMass = 0.1;
constexpr double kLightInertia = 1.0e-4;
// Rotor inertia of every joint (kg m^2): keeps light distal links stable at 1 kHz; no static effect.
constexpr double kArmature = 0.01;

// The chain the simulation and its controller use: the scenario's, with light links where
// it has no inertials.
Chain simulated_chain(const Chain& chain, std::vector<std::string>* warnings) {
  if (chain.has_inertials()) return chain;
  std::vector<Joint> joints = chain.joints();
  for (Joint& joint : joints) {
    if (joint.inertial) continue;
    Inertial light;
    light.mass = kLightMass;
    light.inertia = Eigen::Matrix3d::Identity() * kLightInertia;
    joint.inertial = light;
  }
  if (warnings != nullptr) {
    warnings->push_back("robot '" + chain.name() +
                        "' has no inertials for some links: the simulation gives each a light link of 0.1 kg at its "
                        "link frame (docs/simulation.md)");
  }
  Chain out(chain.name(), std::move(joints), chain.base(), chain.tool(), chain.description());
  return out.with_gravity(chain.gravity());
}

bool task_has_moments(const ForceTask& task) {
  for (Component c : task.components) {
    if (static_cast<int>(c) >= 3) return true;
  }
  return false;
}

std::string softness(const Softness& s) {
  return "solref=\"" + num(-s.stiffness) + " " + num(-s.damping) + "\" solimp=\"0.99 0.999 0.001 0.5 2\"";
}

std::string build_mjcf(const Chain& chain, const ForceTask& task, const JointVector& q0, const Settings& settings,
                       const Transform& tool_world) {
  std::ostringstream x;
  const Eigen::Vector3d g = settings.gravity ? chain.gravity() : Eigen::Vector3d::Zero();
  x << "<mujoco model=\"ftforce\">\n"
    << "  <compiler angle=\"radian\" balanceinertia=\"true\" boundmass=\"1e-6\" boundinertia=\"1e-9\"/>\n"
    << "  <option timestep=\"" << num(settings.timestep) << "\" gravity=\"" << vec(g)
    << "\" integrator=\"Euler\" jacobian=\"dense\" cone=\"elliptic\"/>\n"
    << "  <worldbody>\n";
  if (settings.hold.type == HoldType::Wall) {
    // The plane through the contact point of the tool's sphere, facing the robot.
    const Eigen::Vector3d n = settings.hold.normal.normalized();
    const double radius = 0.01;
    Transform plane = Transform::Identity();
    plane.linear() = Eigen::Quaterniond::FromTwoVectors(Eigen::Vector3d::UnitZ(), n).toRotationMatrix();
    plane.translation() = tool_world.translation() - radius * n;
    x << "    <geom name=\"wall\" type=\"plane\" size=\"5 5 0.1\" " << pose(plane) << " condim=\"3\" friction=\""
      << num(settings.hold.friction) << " 0 0\" " << softness(settings.hold.softness) << "/>\n";
  }
  x << "    <body name=\"base\" " << pose(chain.base()) << ">\n";
  std::string indent = "      ";
  Transform placement = Transform::Identity();  // from the parent body's frame to this joint's 'before'
  for (int i = 0; i < chain.dof(); ++i) {
    const Joint& joint = chain.joint(i);
    const bool revolute = joint.type == JointType::Revolute;
    // The body frame is the motion frame at q = q0 (the joint's ref), so qpos is q itself.
    Transform motion0 = placement * joint.before;
    if (revolute) {
      motion0 = motion0 * Eigen::AngleAxisd(joint.offset + q0[i], Eigen::Vector3d::UnitZ());
    } else {
      motion0 = motion0 * Eigen::Translation3d(0.0, 0.0, joint.offset + q0[i]);
    }
    const bool in_task = std::find(task.joints.begin(), task.joints.end(), i) != task.joints.end();
    const double damping = in_task ? settings.controller.joint_damping
                                   : settings.controller.joint_damping + settings.controller.hold_damping;
    x << indent << "<body name=\"link" << i + 1 << "\" " << pose(motion0) << ">\n";
    x << indent << "  <joint name=\"j" << i + 1 << "\" type=\"" << (revolute ? "hinge" : "slide")
      << "\" axis=\"0 0 1\" ref=\"" << num(q0[i]) << "\" armature=\"" << num(kArmature) << "\" damping=\""
      << num(damping) << "\" limited=\"false\"/>\n";
    const Inertial& in = *joint.inertial;
    const Eigen::Matrix3d r = joint.after.linear();
    const Eigen::Vector3d com = joint.after * in.com;
    const Eigen::Matrix3d inertia = r * in.inertia * r.transpose();
    x << indent << "  <inertial pos=\"" << vec(com) << "\" mass=\"" << num(std::max(in.mass, 1e-6))
      << "\" fullinertia=\"" << num(std::max(inertia(0, 0), 1e-9)) << " " << num(std::max(inertia(1, 1), 1e-9)) << " "
      << num(std::max(inertia(2, 2), 1e-9)) << " " << num(inertia(0, 1)) << " " << num(inertia(0, 2)) << " "
      << num(inertia(1, 2)) << "\"/>\n";
    placement = joint.after;
    indent += "  ";
  }
  // The tool: a body fixed to the last link, holding the hold's anchor (its origin).
  x << indent << "<body name=\"tool\" " << pose(placement * chain.tool()) << ">\n";
  if (settings.hold.type == HoldType::Wall) {
    x << indent << "  <geom name=\"tip\" type=\"sphere\" size=\"0.01\" mass=\"0\" condim=\"3\" friction=\""
      << num(settings.hold.friction) << " 0 0\"/>\n";
  }
  x << indent << "</body>\n";
  for (int i = chain.dof() - 1; i >= 0; --i) {
    indent.resize(indent.size() - 2);
    x << indent << "</body>\n";
  }
  x << "    </body>\n  </worldbody>\n  <equality>\n";
  if (settings.hold.type == HoldType::Point) {
    x << "    <connect name=\"hold\" body1=\"tool\" body2=\"world\" anchor=\"0 0 0\" "
      << softness(settings.hold.softness) << "/>\n";
  } else if (settings.hold.type == HoldType::Weld) {
    x << "    <weld name=\"hold\" body1=\"tool\" body2=\"world\" " << softness(settings.hold.softness) << "/>\n";
  }
  for (int i = 0; i < chain.dof(); ++i) {
    x << "    <joint name=\"brake" << i + 1 << "\" joint1=\"j" << i + 1 << "\" polycoef=\"0 1 0 0 0\" active=\"false\" "
      << softness(settings.fault.brake) << "/>\n";
  }
  x << "  </equality>\n</mujoco>\n";
  return x.str();
}

std::unique_ptr<mjModel, ModelDeleter> load(const std::string& xml) {
  install_handlers();
  // MuJoCo 2.2.2 loads XML from a file name or a virtual file system: the text goes into a VFS.
  auto vfs = std::make_unique<mjVFS>();
  mj_defaultVFS(vfs.get());
  const char* name = "ftforce_model.xml";
  if (mj_makeEmptyFileVFS(vfs.get(), name, static_cast<int>(xml.size())) != 0) {
    throw SimulationError("MuJoCo: cannot make the model's virtual file");
  }
  const int index = mj_findFileVFS(vfs.get(), name);
  std::memcpy(vfs->filedata[index], xml.data(), xml.size());
  char error[1000] = "";
  mjModel* m = mj_loadXML(name, vfs.get(), error, sizeof error);
  mj_deleteVFS(vfs.get());
  if (m == nullptr) throw SimulationError(std::string("MuJoCo cannot load the generated model: ") + error);
  return std::unique_ptr<mjModel, ModelDeleter>(m);
}

// ---- the run -------------------------------------------------------------------------------

Settings resolved(const Settings& in, const ForceTask& task) {
  Settings s = in;
  if (!s.hold_given) s.hold.type = task_has_moments(task) ? HoldType::Weld : HoldType::Point;
  return s;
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
  if (s.hold.type == HoldType::Point && task_has_moments(task)) {
    bad("hold: point transmits no moment, and the task has moment components (use hold: weld)");
  }
  if (s.hold.type == HoldType::Wall && task_has_moments(task)) {
    bad("hold: wall transmits no moment, and the task has moment components (use hold: weld)");
  }
  if (chain.dof() > kMaxDof) bad("the chain has more joints than supported");
}

}  // namespace

bool available() noexcept { return true; }

std::string mjcf(const Chain& chain, const ForceTask& task, const Cooperation& state, const Settings& settings) {
  const Chain model = simulated_chain(chain, nullptr);
  const Settings s = resolved(settings, task);
  return build_mjcf(model, task, state.q, s, tool_pose(model, state.q));
}

Outcome simulate(const Chain& input_chain, const ForceTask& task, const Cooperation& state,
                 const SolverOptions& options, const Settings& settings_in) {
  Outcome out;
  out.settings = resolved(settings_in, task);
  const Settings& s = out.settings;
  check(s, input_chain, task);
  const Chain chain = simulated_chain(input_chain, &out.warnings);
  const int n = chain.dof();
  const int nt = static_cast<int>(task.joints.size());
  const int mt = static_cast<int>(task.components.size());
  for (Component c : task.components) out.components.emplace_back(ftforce::to_string(c));
  for (const Joint& joint : chain.joints()) out.joints.push_back(joint.name);
  if (state.q.size() != n) throw SimulationError("simulation: the state's q has the wrong size");

  // The static model at the start: what `ftforce solve` prints for this fault and strategy.
  Solver paper(input_chain, task, options);
  Result paper_result;
  const Status paper_status = paper.solve(state, s.fault.joints, s.strategy, paper_result);
  if (static_cast<int>(paper_status) < 0) {
    // Why, as `ftforce solve` says it (which component or joint is beyond its limit).
    throw SimulationError("simulation: the static solve at the start fails: " +
                          report::explain(paper, state, paper_status, paper.has_state() ? &s.fault.joints : nullptr,
                                          s.strategy));
  }
  const TaskJointVector tau = paper.torque();       // task torques before the fault (task order)
  const TaskVector human0 = paper.human_force();
  const bool gravity_comp = s.controller.gravity_compensation;
  const bool gravity_on = s.gravity;
  // G of the controller's model (the simulated chain's inertials), zero without gravity.
  const auto gravity_of = [&](const Eigen::VectorXd& q) -> Eigen::VectorXd {
    if (!gravity_on) return Eigen::VectorXd::Zero(n);
    return gravity_torque(chain, q);
  };
  const Eigen::VectorXd q0 = state.q;
  const Eigen::VectorXd g0 = gravity_of(q0);
  std::vector<int> task_index(static_cast<std::size_t>(n), -1);
  for (int i = 0; i < nt; ++i) task_index[static_cast<std::size_t>(task.joints[static_cast<std::size_t>(i)])] = i;

  // The controller's Solver. For torque_loss under gravity compensation the controller knows
  // the motor gives nothing, so the lost torque is G_k + tau_k: it solves with the task
  // torques tau + G (and bounds the motor torque tau + G + U directly).
  const bool lose_weight = s.fault.kind == FaultKind::TorqueLoss && gravity_comp && gravity_on;
  SolverOptions control_options = options;
  if (lose_weight) control_options.gravity = false;
  Solver control(input_chain, task, control_options);
  Cooperation control_state = state;
  control_state.manipulator_force.resize(0);
  control_state.torque = tau;
  if (lose_weight) {
    for (int i = 0; i < nt; ++i) control_state.torque[i] += g0[task.joints[static_cast<std::size_t>(i)]];
  }
  // The prediction for the kind: dF0 and the final jump with the lost torque the loop sees.
  Result predicted;
  control.solve(control_state, s.fault.joints, s.strategy, predicted);
  Eigen::VectorXd static_jump = paper_result.jump_at_fault;
  if (s.fault.kind == FaultKind::TorqueLoss && gravity_on) {
    // -P_k (tau_k + G_k): with or without compensation the dead motor loses its weight share.
    static_jump = paper_result.jump_at_fault;
    for (int j : s.fault.joints.joints()) {
      static_jump -= paper.task_pinv().col(task_index[static_cast<std::size_t>(j)]) * g0[j];
    }
  }
  out.summary.paper_jump_at_fault = paper_result.jump_at_fault;
  out.summary.static_jump_at_fault = static_jump;
  out.summary.static_final_jump = paper_result.final_jump;
  out.summary.predicted_final_jump = predicted.final_jump;

  // Redundancy: the task joints have a self-motion when rank(J_task) < nt.
  const int rank = paper.rank();
  out.summary.redundant = rank < nt;
  const bool null_space = s.controller.null_space < 0 ? out.summary.redundant : s.controller.null_space == 1;
  out.summary.null_space = null_space;

  // ---- MuJoCo ----
  std::vector<std::string> mujoco_warnings;
  t_warnings = &mujoco_warnings;
  struct Reset {
    ~Reset() { t_warnings = nullptr; }
  } reset;
  const Transform tool0 = tool_pose(chain, q0);
  const std::string xml = build_mjcf(chain, task, state.q, s, tool0);
  auto model = load(xml);
  mjModel* m = model.get();
  std::unique_ptr<mjData, DataDeleter> data(mj_makeData(m));
  mjData* d = data.get();
  if (m->nv != n) throw SimulationError("simulation: the generated model has the wrong number of joints");
  const int tool_body = mj_name2id(m, mjOBJ_BODY, "tool");
  const int hold_eq = mj_name2id(m, mjOBJ_EQUALITY, "hold");
  const int wall_geom = mj_name2id(m, mjOBJ_GEOM, "wall");
  std::vector<int> brake_eq(static_cast<std::size_t>(n));
  for (int i = 0; i < n; ++i) {
    brake_eq[static_cast<std::size_t>(i)] = mj_name2id(m, mjOBJ_EQUALITY, ("brake" + std::to_string(i + 1)).c_str());
  }
  for (int i = 0; i < n; ++i) d->qpos[i] = q0[i];
  mj_forward(m, d);

  const std::vector<int> faulted = s.fault.joints.joints();
  const auto is_faulted = [&](int j) { return s.fault.joints.contains(j); };
  const double t_detect = s.fault.at + s.detection_delay;
  const std::size_t steps = static_cast<std::size_t>(std::llround(s.duration / s.timestep));
  // Timesteps per control step: the Solver runs on the first compensating step and every
  // `control_every` after it; its answer is held in between (a digital controller's hold).
  std::size_t control_every = 1;  // rate 0: every step; else check() has made sure it fits
  if (s.controller.rate != 0.0) (void)control_rate_fit(s.controller.rate, s.timestep, control_every);
  std::size_t compensating_steps = 0;
  out.samples.reserve(steps);

  Eigen::MatrixXd jacp(3, n), jacr(3, n), j6(6, n);
  Eigen::VectorXd qfrc(n), torque(n), q(n), qd(n);
  Eigen::VectorXd human = Eigen::VectorXd(human0);
  Eigen::VectorXd human_target = human;
  TaskJointVector u = TaskJointVector::Zero(nt);
  Result result;
  bool fault_on = false;
  int worst_status = 0;
  std::size_t last_before_detect = 0;
  std::size_t last_before_fault = 0;
  const Eigen::VectorXd hmin = state.human_min, hmax = state.human_max;

  for (std::size_t step = 0; step < steps; ++step) {
    const double t = static_cast<double>(step) * s.timestep;
    d->time = t;
    const bool faulting = t >= s.fault.at - 1e-12;
    if (faulting && !fault_on) {
      fault_on = true;
      if (s.fault.kind == FaultKind::Brake) {
        for (int j : faulted) {
          const int e = brake_eq[static_cast<std::size_t>(j)];
          // Joint equality in 2.2.2: q1 - qpos0_1 = polycoef[0]; lock where the joint is now.
          m->eq_data[e * mjNEQDATA + 0] = d->qpos[j] - m->qpos0[j];
          m->eq_active[e] = 1;
        }
      }
    }
    mj_step1(m, d);
    for (int i = 0; i < n; ++i) {
      q[i] = d->qpos[i];
      qd[i] = d->qvel[i];
    }
    const Eigen::VectorXd g = gravity_comp ? gravity_of(q) : Eigen::VectorXd::Zero(n);
    const bool compensating = t >= t_detect - 1e-12;
    if (compensating && compensating_steps++ % control_every == 0) {
      control_state.q = q;
      Status st = control.set_state(control_state);
      if (static_cast<int>(st) >= 0) st = control.solve(s.fault.joints, s.strategy, result);
      if (static_cast<int>(st) < 0) {
        if (worst_status >= 0) out.warnings.push_back(std::string("the controller's Solver answered ") + ftforce::to_string(st) +
                                                      " at t = " + std::to_string(t) + " s; it keeps the last answer");
        worst_status = std::min(worst_status, static_cast<int>(st));
      } else {
        worst_status = worst_status < 0 ? worst_status : std::max(worst_status, static_cast<int>(st));
        u = result.torque_change;
        human_target = result.human_force;
      }
    }
    const double ramp = !compensating ? 0.0 : (s.controller.ramp > 0.0 ? std::min(1.0, (t - t_detect) / s.controller.ramp) : 1.0);
    // Null-space stabilisation: joint stiffness and damping projected onto the null space of
    // the task Jacobian (all task joints), applied by the healthy ones.
    Eigen::VectorXd stab = Eigen::VectorXd::Zero(nt);
    if (null_space) {
      const Jacobian jac = jacobian(chain, q, task.frame);
      Eigen::MatrixXd jt(mt, nt);
      for (int r = 0; r < mt; ++r) {
        for (int c = 0; c < nt; ++c) {
          jt(r, c) = jac(static_cast<int>(task.components[static_cast<std::size_t>(r)]), task.joints[static_cast<std::size_t>(c)]);
        }
      }
      Eigen::JacobiSVD<Eigen::MatrixXd> svd(jt, Eigen::ComputeFullV);
      const Eigen::VectorXd sv = svd.singularValues();
      Eigen::MatrixXd nproj = Eigen::MatrixXd::Identity(nt, nt);
      for (int k = 0; k < sv.size(); ++k) {
        if (sv[k] > task.rank_tolerance * sv[0]) nproj -= svd.matrixV().col(k) * svd.matrixV().col(k).transpose();
      }
      Eigen::VectorXd e(nt), ed(nt);
      for (int c = 0; c < nt; ++c) {
        const int j = task.joints[static_cast<std::size_t>(c)];
        e[c] = q[j] - q0[j];
        ed[c] = qd[j];
      }
      stab = -nproj * (s.controller.null_stiffness * e + s.controller.null_damping * ed);
    }
    for (int j = 0; j < n; ++j) {
      const int ti = task_index[static_cast<std::size_t>(j)];
      double motor = 0.0;
      if (ti < 0) {
        motor = g[j] - s.controller.hold_stiffness * (q[j] - q0[j]);
      } else if (fault_on && is_faulted(j)) {
        motor = s.fault.kind == FaultKind::TaskTorqueLoss ? g[j] : 0.0;
      } else {
        motor = g[j] + tau[ti] + ramp * u[ti] + stab[ti];
      }
      torque[j] = motor;
      d->qfrc_applied[j] = motor;
    }
    mj_step2(m, d);

    // The hold's generalized force on the arm, from its constraint rows (or contact rows).
    qfrc.setZero();
    const double* efc_j = d->efc_J;
    for (int r = 0; r < d->nefc; ++r) {
      bool hold_row = false;
      if (d->efc_type[r] == mjCNSTR_EQUALITY && d->efc_id[r] == hold_eq) hold_row = true;
      if (d->efc_type[r] >= mjCNSTR_CONTACT_FRICTIONLESS && wall_geom >= 0) {
        const mjContact& c = d->contact[d->efc_id[r]];
        hold_row = c.geom1 == wall_geom || c.geom2 == wall_geom;
      }
      if (!hold_row) continue;
      for (int c = 0; c < n; ++c) qfrc[c] += efc_j[r * n + c] * d->efc_force[r];
    }
    // The robot's wrench on the hold at the tool point (world frame): J^T w = -qfrc_hold.
    mj_jac(m, d, jacp.data(), jacr.data(), d->xpos + 3 * tool_body, tool_body);
    // mj_jac writes row-major 3 x nv; Eigen is column-major: read it transposed.
    Eigen::Map<Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>> jp(jacp.data(), 3, n);
    Eigen::Map<Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>> jr(jacr.data(), 3, n);
    Eigen::Matrix<double, 6, 1> wrench = Eigen::Matrix<double, 6, 1>::Zero();
    if (s.hold.type == HoldType::Weld) {
      j6.topRows(3) = jp;
      j6.bottomRows(3) = jr;
      wrench = j6.transpose().completeOrthogonalDecomposition().solve(-qfrc);
    } else {
      // Force only: the 3 x 3 normal equations (Jp has full row rank wherever the hold is
      // usable), a fixed-size solve instead of a decomposition on the heap every step.
      const Eigen::Matrix3d gram = jp * jp.transpose();
      wrench.head<3>() = gram.ldlt().solve(jp * (-qfrc));
    }
    // Into the task frame.
    Eigen::Matrix3d rot = Eigen::Matrix3d::Identity();
    if (task.frame == Frame::Tool) {
      for (int r = 0; r < 3; ++r) {
        for (int c = 0; c < 3; ++c) rot(r, c) = d->xmat[9 * tool_body + 3 * r + c];
      }
    }
    Eigen::Matrix<double, 6, 1> local;
    local.head<3>() = rot.transpose() * wrench.head<3>();
    local.tail<3>() = rot.transpose() * wrench.tail<3>();

    // The human: after the reaction time, first order toward the strategy's force, within limits.
    if (t >= s.fault.at + s.human.reaction_time - 1e-12) {
      const Eigen::VectorXd target = human_target.cwiseMax(hmin).cwiseMin(hmax);
      if (s.human.time_constant > 0.0) {
        human += (target - human) * std::min(1.0, s.timestep / s.human.time_constant);
      } else {
        human = target;
      }
    }

    if (step + 1 == steps) {
      out.summary.hold_wrench_world = wrench;
      std::vector<double> raw;
      for (int r = 0; r < d->nefc; ++r) {
        if (d->efc_type[r] == mjCNSTR_EQUALITY && d->efc_id[r] == hold_eq) raw.push_back(d->efc_force[r]);
      }
      out.summary.hold_efc_force = Eigen::Map<Eigen::VectorXd>(raw.data(), static_cast<Eigen::Index>(raw.size()));
    }
    Sample sample;
    sample.t = t;
    sample.force.resize(mt);
    for (int r = 0; r < mt; ++r) sample.force[r] = local[static_cast<int>(task.components[static_cast<std::size_t>(r)])] + human[r];
    sample.human = human;
    sample.torque = torque;
    sample.q = q;
    sample.lock_torque = Eigen::VectorXd::Zero(n);
    for (int r = 0; r < d->nefc; ++r) {
      if (d->efc_type[r] != mjCNSTR_EQUALITY) continue;
      for (int j = 0; j < n; ++j) {
        if (d->efc_id[r] == brake_eq[static_cast<std::size_t>(j)]) sample.lock_torque[j] = d->efc_force[r] * efc_j[r * n + j];
      }
    }
    for (int i = 0; i < mt; ++i) {
      if (!std::isfinite(sample.force[i])) throw SimulationError("simulation: the force became non-finite at t = " + std::to_string(t) + " s (unstable: try a smaller timestep or a softer hold)");
    }
    if (!faulting) last_before_fault = out.samples.size();
    if (!compensating) last_before_detect = out.samples.size();
    out.samples.push_back(std::move(sample));
  }
  for (const std::string& w : mujoco_warnings) out.warnings.push_back(w);

  // ---- summary ----
  Summary& sum = out.summary;
  sum.solver_status = static_cast<Status>(worst_status);
  const Eigen::VectorXd before = out.samples[last_before_fault].force;
  const Eigen::VectorXd end = out.samples.back().force;
  sum.force_before = before;
  sum.jump_at_fault = out.samples[last_before_detect].force - before;
  sum.final_jump = end - before;
  sum.band = s.band_relative * static_jump.norm() + s.band_absolute;
  sum.settling_time = kNaN;
  double settled_from = kNaN;
  for (std::size_t i = out.samples.size(); i-- > 0;) {
    const Sample& x = out.samples[i];
    if (x.t < s.fault.at - 1e-12) break;
    if ((x.force - end).norm() > sum.band) break;
    settled_from = x.t;
  }
  if (!std::isnan(settled_from)) sum.settling_time = settled_from - s.fault.at;
  for (const Sample& x : out.samples) {
    if (x.t >= s.fault.at - 1e-12) sum.peak_jump_norm = std::max(sum.peak_jump_norm, (x.force - before).norm());
    sum.human_peak = std::max(sum.human_peak, x.human.norm());
    sum.brake_peak = std::max(sum.brake_peak, x.lock_torque.cwiseAbs().maxCoeff());
  }
  return out;
}

Outcome simulate(const Scenario& scenario) {
  if (!scenario.simulation) throw SimulationError(scenario.source + ": the scenario has no 'simulation:' section");
  return simulate(scenario.chain, scenario.task, scenario.state, scenario.options, *scenario.simulation);
}

}  // namespace ftforce::sim
