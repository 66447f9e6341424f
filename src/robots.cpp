// robots.cpp — data of the built-in robots. Every table cites its source; the values are
// the published ones, unrounded (see docs/robots.md for the sources in full).
#include "ftforce/robots.hpp"
#include "text.hpp"

#include <cmath>
#include <numbers>
#include <stdexcept>

namespace ftforce::robots {
namespace {

constexpr double kPi = std::numbers::pi;
constexpr double kDeg = kPi / 180.0;

struct LinkData {
  double mass;
  Eigen::Vector3d com;
  // Ixx, Iyy, Izz, Ixy, Iyz, Ixz about the centre of mass, in the link frame.
  std::array<double, 6> inertia;
};

Inertial make_inertial(const LinkData& data) {
  Inertial in;
  in.mass = data.mass;
  in.com = data.com;
  const auto& i = data.inertia;
  in.inertia << i[0], i[3], i[5],  //
      i[3], i[1], i[4],            //
      i[5], i[4], i[2];
  return in;
}

struct JointData {
  DhRow row;
  const char* name;
  double q_min, q_max;    // rad
  double torque_limit;    // N m, symmetric; infinity when unknown
};

Chain build(const char* name, DhConvention convention, const std::vector<JointData>& joints_data,
            const std::vector<LinkData>& links, Transform tool, const char* description) {
  std::vector<Joint> joints;
  for (std::size_t i = 0; i < joints_data.size(); ++i) {
    const JointData& data = joints_data[i];
    Joint joint = dh_joint(convention, data.row, data.name);
    joint.q_min = data.q_min;
    joint.q_max = data.q_max;
    joint.torque_min = -data.torque_limit;
    joint.torque_max = data.torque_limit;
    if (!links.empty()) joint.inertial = make_inertial(links[i]);
    joints.push_back(joint);
  }
  return Chain(name, std::move(joints), Transform::Identity(), tool, description);
}

constexpr double kInf = std::numeric_limits<double>::infinity();

}  // namespace

Chain planar3() {
  // The paper, Table 1: S_i is d_i, D_i is a_i (standard DH, NOTES.md convention 1).
  const std::vector<JointData> joints = {
      {{JointType::Revolute, 0.50, 0.0, 0.05}, "joint1", -kInf, kInf, kInf},
      {{JointType::Revolute, 0.40, 0.0, 0.05}, "joint2", -kInf, kInf, kInf},
      {{JointType::Revolute, 0.30, 0.0, 0.05}, "joint3", -kInf, kInf, kInf},
  };
  return build("planar3", DhConvention::Standard, joints, {}, Transform::Identity(),
               "3-DOF planar arm of the paper's Table 1 (standard DH)");
}

Chain puma560() {
  // Corke, Robotics Toolbox for MATLAB, mdl_puma560.m (d1 = 0), exact values (NOTES.md 3).
  // Joint limits: the MATLAB toolbox's. No reliable source gives torque limits.
  const std::vector<JointData> joints = {
      {{JointType::Revolute, 0.0, kPi / 2, 0.0}, "joint1", -160 * kDeg, 160 * kDeg, kInf},
      {{JointType::Revolute, 0.4318, 0.0, 0.0}, "joint2", -45 * kDeg, 225 * kDeg, kInf},
      {{JointType::Revolute, 0.0203, -kPi / 2, 0.15005}, "joint3", -225 * kDeg, 45 * kDeg, kInf},
      {{JointType::Revolute, 0.0, kPi / 2, 0.4318}, "joint4", -110 * kDeg, 170 * kDeg, kInf},
      {{JointType::Revolute, 0.0, -kPi / 2, 0.0}, "joint5", -100 * kDeg, 100 * kDeg, kInf},
      {{JointType::Revolute, 0.0, 0.0, 0.0}, "joint6", -266 * kDeg, 266 * kDeg, kInf},
  };
  // Corke & Armstrong-Helouvry, ICRA 1994, as in mdl_puma560.m (m1 = 0 on purpose).
  const std::vector<LinkData> links = {
      {0.0, {0, 0, 0}, {0, 0.35, 0, 0, 0, 0}},
      {17.4, {-0.3638, 0.006, 0.2275}, {0.13, 0.524, 0.539, 0, 0, 0}},
      {4.8, {-0.0203, -0.0141, 0.070}, {0.066, 0.086, 0.0125, 0, 0, 0}},
      {0.82, {0, 0.019, 0}, {1.8e-3, 1.3e-3, 1.8e-3, 0, 0, 0}},
      {0.34, {0, 0, 0}, {0.3e-3, 0.4e-3, 0.3e-3, 0, 0, 0}},
      {0.09, {0, 0, 0.032}, {0.15e-3, 0.15e-3, 0.04e-3, 0, 0, 0}},
  };
  return build("puma560", DhConvention::Standard, joints, links, Transform::Identity(),
               "PUMA 560, Corke mdl_puma560 (standard DH, d1 = 0) with Armstrong/Corke dynamics");
}

Chain ur5e() {
  // Universal Robots, "DH Parameters for calculations of kinematics and dynamics" (2022);
  // torque limits from ur_description config/ur5e/joint_limits.yaml (UR5e manual v5.8).
  // Position limits +-360 deg as the manual states. UR gives no inertia tensors
  // ("negligible"), so they are zero; masses and centres of mass are UR's.
  const double q = 2 * kPi;
  const std::vector<JointData> joints = {
      {{JointType::Revolute, 0.0, kPi / 2, 0.1625}, "shoulder_pan_joint", -q, q, 150},
      {{JointType::Revolute, -0.425, 0.0, 0.0}, "shoulder_lift_joint", -q, q, 150},
      {{JointType::Revolute, -0.3922, 0.0, 0.0}, "elbow_joint", -q, q, 150},
      {{JointType::Revolute, 0.0, kPi / 2, 0.1333}, "wrist_1_joint", -q, q, 28},
      {{JointType::Revolute, 0.0, -kPi / 2, 0.0997}, "wrist_2_joint", -q, q, 28},
      {{JointType::Revolute, 0.0, 0.0, 0.0996}, "wrist_3_joint", -q, q, 28},
  };
  const std::vector<LinkData> links = {
      {3.761, {0, -0.02561, 0.00193}, {}},
      {8.058, {0.2125, 0, 0.11336}, {}},
      {2.846, {0.15, 0.0, 0.0265}, {}},
      {1.37, {0, -0.0018, 0.01634}, {}},
      {1.3, {0, 0.0018, 0.01634}, {}},
      {0.365, {0, 0, -0.001159}, {}},
  };
  return build("ur5e", DhConvention::Standard, joints, links, Transform::Identity(),
               "UR5e, Universal Robots' standard DH, masses and torque limits");
}

Chain panda() {
  // Franka docs control_parameters.rst (Craig's modified DH); the flange row (d = 0.107) is
  // the tool transform, so the tool frame is panda_link8. Limits:
  // control-parameters-joint-panda.csv. Inertials: franka_ros values as in erd_panda.urdf,
  // whose panda_link{i} frames are the MDH frames i.
  const std::vector<JointData> joints = {
      {{JointType::Revolute, 0.0, 0.0, 0.333}, "panda_joint1", -2.8973, 2.8973, 87},
      {{JointType::Revolute, 0.0, -kPi / 2, 0.0}, "panda_joint2", -1.7628, 1.7628, 87},
      {{JointType::Revolute, 0.0, kPi / 2, 0.316}, "panda_joint3", -2.8973, 2.8973, 87},
      {{JointType::Revolute, 0.0825, kPi / 2, 0.0}, "panda_joint4", -3.0718, -0.0698, 87},
      {{JointType::Revolute, -0.0825, -kPi / 2, 0.384}, "panda_joint5", -2.8973, 2.8973, 12},
      {{JointType::Revolute, 0.0, kPi / 2, 0.0}, "panda_joint6", -0.0175, 3.7525, 12},
      {{JointType::Revolute, 0.088, kPi / 2, 0.0}, "panda_joint7", -2.8973, 2.8973, 12},
  };
  const std::vector<LinkData> links = {
      {4.970684, {0.003875, 0.002081, -0.04762}, {0.70337, 0.70661, 0.009117, -0.000139, 0.019169, 0.006772}},
      {0.646926, {-0.003141, -0.02872, 0.003495}, {0.007962, 0.02811, 0.025995, -0.003925, 0.000704, 0.010254}},
      {3.228604, {2.7518e-02, 3.9252e-02, -6.6502e-02}, {0.037242, 0.036155, 0.01083, -0.004761, -0.012805, -0.011396}},
      {3.587895, {-5.317e-02, 1.04419e-01, 2.7454e-02}, {0.025853, 0.019552, 0.028323, 0.007796, 0.008641, -0.001332}},
      {1.225946, {-1.1953e-02, 4.1065e-02, -3.8437e-02}, {0.035549, 0.029474, 0.008627, -0.002117, 0.000229, -0.004037}},
      {1.666555, {6.0149e-02, -1.4117e-02, -1.0517e-02}, {0.001964, 0.004354, 0.005433, 0.000109, 0.000341, -0.001158}},
      {0.735522, {1.0517e-02, -4.252e-03, 6.1597e-02}, {0.012516, 0.010027, 0.004815, -0.000428, -0.000741, -0.001196}},
  };
  return build("panda", DhConvention::Modified, joints, links,
               Transform(Eigen::Translation3d(0.0, 0.0, 0.107)),
               "Franka Emika Panda, Franka's modified DH to the flange, limits and inertials");
}

Chain iiwa14() {
  // Modi1987/KST-Kuka-Sunrise-Toolbox constDhDataOf14R820.m (modified DH), d7 = 0.126 m to
  // the flange without media flange. Limits: Drake iiwa14_no_collision.urdf (KUKA data
  // sheets). The identified inertials in DH.md state no frame, so none are built in.
  const std::vector<JointData> joints = {
      {{JointType::Revolute, 0.0, 0.0, 0.36}, "iiwa_joint_1", -170 * kDeg, 170 * kDeg, 320},
      {{JointType::Revolute, 0.0, -kPi / 2, 0.0}, "iiwa_joint_2", -120 * kDeg, 120 * kDeg, 320},
      {{JointType::Revolute, 0.0, kPi / 2, 0.42}, "iiwa_joint_3", -170 * kDeg, 170 * kDeg, 176},
      {{JointType::Revolute, 0.0, kPi / 2, 0.0}, "iiwa_joint_4", -120 * kDeg, 120 * kDeg, 176},
      {{JointType::Revolute, 0.0, -kPi / 2, 0.4}, "iiwa_joint_5", -170 * kDeg, 170 * kDeg, 110},
      {{JointType::Revolute, 0.0, -kPi / 2, 0.0}, "iiwa_joint_6", -120 * kDeg, 120 * kDeg, 40},
      {{JointType::Revolute, 0.0, kPi / 2, 0.126}, "iiwa_joint_7", -175 * kDeg, 175 * kDeg, 40},
  };
  return build("iiwa14", DhConvention::Modified, joints, {}, Transform::Identity(),
               "KUKA LBR iiwa 14 R820, modified DH (KST toolbox) to the flange, limits");
}

const std::vector<std::string>& names() {
  static const std::vector<std::string> list = {"planar3", "puma560", "ur5e", "panda", "iiwa14"};
  return list;
}

Chain by_name(const std::string& name) {
  if (name == "planar3") return planar3();
  if (name == "puma560") return puma560();
  if (name == "ur5e") return ur5e();
  if (name == "panda") return panda();
  if (name == "iiwa14") return iiwa14();
  std::string valid;
  for (const std::string& n : names()) valid += (valid.empty() ? "" : ", ") + n;
  throw std::invalid_argument("unknown robot " + detail::in_quotes(name) + " (built-in robots: " + valid + ")");
}

}  // namespace ftforce::robots
