// src/sim/mjcf.cpp — the MuJoCo model of a simulation (sim/mjcf.hpp): light links, the MJCF
// text, loading it through a virtual file, and MuJoCo's process-wide message handlers.
// Room: simulation layer, its model. Touches MuJoCo, chain, kinematics, simulation_settings.
// MuJoCo 2.2.2 specifics relied on (and checked by tests/test_simulation.cpp): eq_active
// lives in mjModel, so a brake is an inactive joint equality switched on at run time; the
// anchors of connect/weld are taken at qpos0, so every joint's `ref` is its start position.
#include "mjcf.hpp"

#include "ftforce/simulation.hpp"

#include <Eigen/Geometry>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <mutex>
#include <sstream>

namespace ftforce::sim::detail {
namespace {

// ---- MuJoCo's messages ---------------------------------------------------------------------
// Without handlers MuJoCo writes MUJOCO_LOG.TXT into the working folder on a warning and
// calls exit() on an error. The handlers are process-wide (MuJoCo has no other hook in
// 2.2.2): warnings are collected for the running simulation of this thread, errors become
// exceptions. Throwing through MuJoCo's C frames is what MuJoCo's own Python bindings do; it
// relies on the unwind tables x86-64 and aarch64 compilers emit for C by default.
thread_local std::vector<std::string>* t_warnings = nullptr;
constexpr std::size_t kMaxMujocoWarnings = 20;

void on_warning(const char* message) {
  if (t_warnings != nullptr && t_warnings->size() < kMaxMujocoWarnings) t_warnings->push_back(std::string("MuJoCo: ") + message);
}
[[noreturn]] void on_error(const char* message) { throw SimulationError(std::string("MuJoCo: ") + message); }

void install_handlers() {
  static std::once_flag once;
  std::call_once(once, [] {
    mju_user_warning = on_warning;
    mju_user_error = on_error;
  });
}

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

}  // namespace

WarningScope::WarningScope(std::vector<std::string>& sink) noexcept : previous_(t_warnings) { t_warnings = &sink; }
WarningScope::~WarningScope() { t_warnings = previous_; }

// The documented light link of a model without inertials: 0.1 kg at the link frame's origin.
constexpr double kLightMass = 0.1;
constexpr double kLightInertia = 1.0e-4;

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

SoftConstraint soft_constraint(double stiffness, double damping_ratio, double inverse_weight, double timestep) {
  SoftConstraint c;
  const double a = std::max(inverse_weight, 1e-12);
  const double resolved = kResolved / timestep;
  c.impedance = std::clamp(1.0 - resolved * resolved / (stiffness * a), 0.01, mjMAXIMP);
  const double d = c.impedance;
  const double r = (1.0 - d) / d * a;        // MuJoCo's R
  const double k = stiffness * r / d;        // its K: stiffness = K d / R
  c.frequency = d * std::sqrt(k);            // omega^2 = d K d
  const double b = 2.0 * damping_ratio * c.frequency / d;  // 2 zeta omega = d B
  c.solref_k = k * d * d;                    // K = solref_k / dmax^2
  c.solref_b = b * d;                        // B = solref_b / dmax
  c.apparent_mass = 1.0 / ((1.0 - d) * a);
  return c;
}

ModelSoftness model_softness(const mjModel* m, const Settings& s) {
  ModelSoftness out;
  const int tool = mj_name2id(m, mjOBJ_BODY, "tool");
  if (tool < 0) throw SimulationError("simulation: the generated model has no tool body");
  // The inverse weights MuJoCo gives the hold's rows (its diagApprox): read from a forward
  // pass, since versions differ (2.2.2 gives a weld's rotation rows the tool's translational
  // weight, later ones its rotational one). A wall's contact rows take the tool's
  // translational weight (the world's is 0).
  double translation = m->body_invweight0[2 * tool];
  double rotation = translation;
  if (s.hold.type != HoldType::Wall) {
    const int hold = mj_name2id(m, mjOBJ_EQUALITY, "hold");
    const DataPtr data(mj_makeData(m));
    mj_forward(m, data.get());
    std::vector<double> rows;
    for (int r = 0; r < data->nefc; ++r) {
      if (data->efc_type[r] == mjCNSTR_EQUALITY && data->efc_id[r] == hold) rows.push_back(data->efc_diagApprox[r]);
    }
    if (rows.size() != (s.hold.type == HoldType::Weld ? 6u : 3u)) {
      throw SimulationError("simulation: the generated model's hold has " + std::to_string(rows.size()) + " rows");
    }
    translation = rows[0];
    rotation = s.hold.type == HoldType::Weld ? rows[3] : rows[0];
  }
  out.hold = soft_constraint(s.hold.stiffness, s.hold.damping_ratio, translation, s.timestep);
  if (s.hold.type == HoldType::Weld) {
    // The rotation rows share solref and solimp: their stiffness per row is K d / R_rot. In
    // 2.2.2 a rotation row's error is half the angle and torquescale t scales its Jacobian
    // (0.5 t J_w) but not its error, so the moment about the tool point is t / 4 of the
    // row's stiffness per radian: t = 4 k_r / row (checked by the test of M / k_r).
    const double d = out.hold.impedance;
    const double row = out.hold.solref_k / (d * d) * d / ((1.0 - d) / d * std::max(rotation, 1e-12));
    out.torquescale = 4.0 * s.hold.rotational_stiffness / row;
  }
  for (int j = 0; j < m->nv && j < kMaxDof; ++j) {
    out.brake[static_cast<std::size_t>(j)] =
        soft_constraint(s.fault.brake.stiffness, s.fault.brake.damping_ratio, m->dof_invweight0[j], s.timestep);
  }
  return out;
}

namespace {

std::string softness(const SoftConstraint* c) {
  if (c == nullptr) return "solref=\"-1 -1\" solimp=\"0.99 0.99 0.001 0.5 2\"";  // the first compile's
  return "solref=\"" + num(-c->solref_k) + " " + num(-c->solref_b) + "\" solimp=\"" + num(c->impedance) + " " +
         num(c->impedance) + " 0.001 0.5 2\"";
}

}  // namespace

std::string build_mjcf(const Chain& chain, const ForceTask& task, const JointVector& q0, const Settings& settings,
                       const Transform& tool_world, const ModelSoftness* soft) {
  const SoftConstraint* hold = soft != nullptr ? &soft->hold : nullptr;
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
    const double radius = kTipRadius;
    Transform plane = Transform::Identity();
    plane.linear() = Eigen::Quaterniond::FromTwoVectors(Eigen::Vector3d::UnitZ(), n).toRotationMatrix();
    plane.translation() = tool_world.translation() - radius * n;
    x << "    <geom name=\"wall\" type=\"plane\" size=\"5 5 0.1\" " << pose(plane) << " condim=\"3\" friction=\""
      << num(settings.hold.friction) << " 0 0\" " << softness(hold) << "/>\n";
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
    x << indent << "  <geom name=\"tip\" type=\"sphere\" size=\"" << num(kTipRadius) << "\" mass=\"0\" condim=\"3\" friction=\""
      << num(settings.hold.friction) << " 0 0\" " << softness(hold) << "/>\n";
  }
  x << indent << "</body>\n";
  for (int i = chain.dof() - 1; i >= 0; --i) {
    indent.resize(indent.size() - 2);
    x << indent << "</body>\n";
  }
  x << "    </body>\n  </worldbody>\n  <equality>\n";
  if (settings.hold.type == HoldType::Point) {
    x << "    <connect name=\"hold\" body1=\"tool\" body2=\"world\" anchor=\"0 0 0\" " << softness(hold) << "/>\n";
  } else if (settings.hold.type == HoldType::Weld) {
    // The weld's anchor is in body2's frame (the world's): at the tool point, so that its
    // translation rows act there and its rotation rows give a moment about it.
    x << "    <weld name=\"hold\" body1=\"tool\" body2=\"world\" anchor=\"" << vec(tool_world.translation())
      << "\" torquescale=\"" << num(soft != nullptr ? soft->torquescale : 1.0) << "\" " << softness(hold) << "/>\n";
  }
  for (int i = 0; i < chain.dof(); ++i) {
    x << "    <joint name=\"brake" << i + 1 << "\" joint1=\"j" << i + 1 << "\" polycoef=\"0 1 0 0 0\" active=\"false\" "
      << softness(soft != nullptr ? &soft->brake[static_cast<std::size_t>(i)] : nullptr) << "/>\n";
  }
  x << "  </equality>\n</mujoco>\n";
  return x.str();
}

ModelPtr load(const std::string& xml) {
  install_handlers();
  // MuJoCo 2.2.2 loads XML from a file name or a virtual file system: the text goes into a VFS.
  struct VfsDeleter {
    void operator()(mjVFS* v) const noexcept {
      mj_deleteVFS(v);
      delete v;
    }
  };
  std::unique_ptr<mjVFS, VfsDeleter> vfs(new mjVFS);  // deleted on every path, MuJoCo's errors included
  mj_defaultVFS(vfs.get());
  const char* name = "ftforce_model.xml";
  if (mj_makeEmptyFileVFS(vfs.get(), name, static_cast<int>(xml.size())) != 0) {
    throw SimulationError("MuJoCo: cannot make the model's virtual file");
  }
  const int index = mj_findFileVFS(vfs.get(), name);
  std::memcpy(vfs->filedata[index], xml.data(), xml.size());
  char error[1000] = "";
  mjModel* m = mj_loadXML(name, vfs.get(), error, sizeof error);
  if (m == nullptr) throw SimulationError(std::string("MuJoCo cannot load the generated model: ") + error);
  return ModelPtr(m);
}

CompiledModel compile(const Chain& chain, const ForceTask& task, const JointVector& q0, const Settings& settings,
                      std::string* xml) {
  const Transform tool = tool_pose(chain, q0);
  const ModelPtr first = load(build_mjcf(chain, task, q0, settings, tool, nullptr));
  CompiledModel out;
  out.softness = model_softness(first.get(), settings);
  const std::string text = build_mjcf(chain, task, q0, settings, tool, &out.softness);
  out.model = load(text);
  if (xml != nullptr) *xml = text;
  return out;
}

}  // namespace ftforce::sim::detail
