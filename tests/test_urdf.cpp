// test_urdf.cpp — URDF loading (ftforce/urdf.hpp) against the built-in robots, against an
// independent forward pass over the raw urdfdom tree, and its error messages.
#include "support/child.hpp"

#include "ftforce/kinematics.hpp"
#include "ftforce/robots.hpp"
#include "ftforce/urdf.hpp"

#include <gtest/gtest.h>
#include <urdf_parser/urdf_parser.h>


#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <functional>
#include <limits>
#include <map>
#include <random>
#include <stdexcept>
#include <string>
#include <vector>

namespace {

using ftforce::Chain;
using ftforce::Frame;
using ftforce::Transform;
namespace fu = ftforce::urdf;

constexpr double kInf = std::numeric_limits<double>::infinity();

// The published files bundled in the source tree's robots/ (robots/README.md).
std::string bundled_urdf(const std::string& file) { return std::string(FTFORCE_SOURCE_DIR) + "/robots/" + file; }

fu::LoadReport load(const std::string& file, const std::string& base = {}, const std::string& tip = {}) {
  return fu::load_file(bundled_urdf(file), fu::Options{base, tip});
}

// A random q inside `limits`' joint limits (finite ones; +-pi where a limit is infinite).
Eigen::VectorXd random_q(const Chain& limits, std::mt19937& rng) {
  Eigen::VectorXd q(limits.dof());
  for (int i = 0; i < limits.dof(); ++i) {
    const double lo = std::isfinite(limits.joint(i).q_min) ? limits.joint(i).q_min : -M_PI;
    const double hi = std::isfinite(limits.joint(i).q_max) ? limits.joint(i).q_max : M_PI;
    q[i] = std::uniform_real_distribution<double>(lo, hi)(rng);
  }
  return q;
}

// Largest differences of tool pose and both Jacobians over `samples` seeded random poses.
struct KinematicsGap {
  double pose = 0.0, jacobian_base = 0.0, jacobian_tool = 0.0;
};

KinematicsGap kinematics_gap(const Chain& a, const Chain& b, const Chain& limits, int samples = 1000) {
  std::mt19937 rng(20240611);
  KinematicsGap gap;
  for (int k = 0; k < samples; ++k) {
    const Eigen::VectorXd q = random_q(limits, rng);
    gap.pose = std::max(gap.pose, (ftforce::tool_pose(a, q).matrix() - ftforce::tool_pose(b, q).matrix())
                                      .cwiseAbs().maxCoeff());
    gap.jacobian_base = std::max(gap.jacobian_base, (ftforce::jacobian(a, q, Frame::Base) -
                                                     ftforce::jacobian(b, q, Frame::Base)).cwiseAbs().maxCoeff());
    gap.jacobian_tool = std::max(gap.jacobian_tool, (ftforce::jacobian(a, q, Frame::Tool) -
                                                     ftforce::jacobian(b, q, Frame::Tool)).cwiseAbs().maxCoeff());
  }
  return gap;
}

void expect_same_kinematics(const Chain& a, const Chain& b, const Chain& limits, double tolerance) {
  ASSERT_EQ(a.dof(), b.dof());
  const KinematicsGap gap = kinematics_gap(a, b, limits);
  EXPECT_LT(gap.pose, tolerance) << "tool pose";
  EXPECT_LT(gap.jacobian_base, tolerance) << "Jacobian, base frame";
  EXPECT_LT(gap.jacobian_tool, tolerance) << "Jacobian, tool frame";
}

// ---- an independent reading of the raw tree (urdfdom only, none of the loader's code) ----

using RawModel = ::urdf::ModelInterfaceSharedPtr;

RawModel raw_file(const std::string& file) {
  RawModel model = ::urdf::parseURDFFile(bundled_urdf(file));
  if (!model) throw std::runtime_error("urdfdom cannot parse " + file);
  return model;
}

Transform raw_pose(const ::urdf::Pose& pose) {
  Transform t = Transform::Identity();
  t.linear() = Eigen::Quaterniond(pose.rotation.w, pose.rotation.x, pose.rotation.y, pose.rotation.z)
                   .normalized().toRotationMatrix();
  t.translation() << pose.position.x, pose.position.y, pose.position.z;
  return t;
}

// World pose of every link reached from the root through fixed joints and the chain's own
// joints (at q, by name); subtrees behind other moving joints are not visited.
std::map<std::string, Transform> raw_link_poses(const ::urdf::ModelInterface& model, const Chain& chain,
                                                const Eigen::VectorXd& q) {
  std::map<std::string, Transform> poses;
  std::function<void(const ::urdf::LinkConstSharedPtr&, const Transform&)> visit =
      [&](const ::urdf::LinkConstSharedPtr& link, const Transform& pose) {
        poses[link->name] = pose;
        for (const auto& joint : link->child_joints) {
          const Transform origin = raw_pose(joint->parent_to_joint_origin_transform);
          Transform motion = Transform::Identity();
          if (joint->type != ::urdf::Joint::FIXED) {
            const int i = chain.joint_index(joint->name);
            if (i < 0) continue;
            const Eigen::Vector3d axis = Eigen::Vector3d(joint->axis.x, joint->axis.y, joint->axis.z).normalized();
            if (joint->type == ::urdf::Joint::PRISMATIC) {
              motion = Transform(Eigen::Translation3d(q[i] * axis));
            } else {
              motion = Transform(Eigen::AngleAxisd(q[i], axis));
            }
          }
          visit(model.getLink(joint->child_link_name), pose * origin * motion);
        }
      };
  visit(model.getRoot(), Transform::Identity());
  return poses;
}

// Potential energy V = -sum m g . c over the links raw_link_poses reaches.
double raw_potential(const ::urdf::ModelInterface& model, const Chain& chain, const Eigen::VectorXd& q) {
  double v = 0.0;
  for (const auto& [name, pose] : raw_link_poses(model, chain, q)) {
    const auto link = model.getLink(name);
    if (!link->inertial) continue;
    const Eigen::Vector3d com = pose * raw_pose(link->inertial->origin).translation();
    v -= link->inertial->mass * chain.gravity().dot(com);
  }
  return v;
}

// The chain's link frames and tool frame must be the URDF link frames (child link of each
// joint, the tip link), seen from the base link.
void expect_link_frames_match(const ::urdf::ModelInterface& model, const fu::LoadReport& report,
                              double tolerance, int samples = 200) {
  const Chain& chain = report.chain;
  std::mt19937 rng(7);
  double worst = 0.0;
  for (int k = 0; k < samples; ++k) {
    const Eigen::VectorXd q = random_q(chain, rng);
    const auto poses = raw_link_poses(model, chain, q);
    const Transform from_base = poses.at(report.base_link).inverse();
    ftforce::Kinematics fk;
    ftforce::forward_kinematics(chain, q, fk);
    for (int i = 0; i < chain.dof(); ++i) {
      const std::string child = model.getJoint(chain.joint(i).name)->child_link_name;
      worst = std::max(worst, ((from_base * poses.at(child)).matrix() - fk.link[static_cast<std::size_t>(i)].matrix())
                                  .cwiseAbs().maxCoeff());
    }
    worst = std::max(worst, ((from_base * poses.at(report.tip_link)).matrix() - fk.tool.matrix()).cwiseAbs().maxCoeff());
  }
  EXPECT_LT(worst, tolerance) << report.chain.description();
}

bool has_warning(const fu::LoadReport& report, const std::string& part) {
  for (const std::string& w : report.warnings) {
    if (w.find(part) != std::string::npos) return true;
  }
  return false;
}

std::string warnings_text(const fu::LoadReport& report) {
  std::string out;
  for (const std::string& w : report.warnings) out += w + "\n";
  return out;
}

// The message of what `action` throws as E; fails the test if it throws nothing or another type.
template <class E>
std::string message_of(const std::function<void()>& action) {
  try {
    action();
  } catch (const E& e) {
    return e.what();
  } catch (const std::exception& e) {
    ADD_FAILURE() << "threw another type: " << e.what();
    return {};
  }
  ADD_FAILURE() << "did not throw";
  return {};
}

// What `action` throws, computed in a child process with a time limit (support/child.hpp):
// "runtime_error: <what()>", "invalid_argument: <what()>", "no exception", or how the child
// died. For inputs that used to hang the loader (joint cycles) or crash inside urdfdom ('%'
// in a value).
std::string outcome_in_child(const std::function<void()>& action, unsigned seconds = 10) {
  return ftforce::test::in_child(
      [&]() -> std::string {
        try {
          action();
        } catch (const std::invalid_argument& e) {
          return std::string("invalid_argument: ") + e.what();
        } catch (const std::runtime_error& e) {
          return std::string("runtime_error: ") + e.what();
        } catch (const std::exception& e) {
          return std::string("another exception: ") + e.what();
        }
        return "no exception";
      },
      seconds);
}

#define EXPECT_CONTAINS(text, part) EXPECT_NE(std::string(text).find(part), std::string::npos) << "in: " << (text)

// ---- synthetic URDF text ----

std::string robot(const std::string& body) { return "<?xml version=\"1.0\"?>\n<robot name=\"test\">" + body + "</robot>"; }
std::string link(const std::string& name) { return "<link name=\"" + name + "\"/>"; }
const std::string kLimit = "<limit effort=\"10\" lower=\"-1\" upper=\"1\" velocity=\"1\"/>";
std::string joint(const std::string& name, const std::string& type, const std::string& parent, const std::string& child,
                  const std::string& axis = "0 0 1", const std::string& extra = kLimit,
                  const std::string& origin = "<origin xyz=\"0 0 0.1\" rpy=\"0 0 0\"/>") {
  return "<joint name=\"" + name + "\" type=\"" + type + "\"><parent link=\"" + parent + "\"/><child link=\"" + child +
         "\"/>" + origin + (axis.empty() ? "" : "<axis xyz=\"" + axis + "\"/>") + extra + "</joint>";
}

// n revolute joints l0 -> l1 -> ... -> ln.
std::string serial(int n) {
  std::string body = link("l0");
  for (int i = 1; i <= n; ++i) {
    // Names built by append: GCC 12 warns (-Wrestrict, a false positive) on "l" + to_string().
    std::string parent = "l", child = "l", name = "j";
    parent += std::to_string(i - 1);
    child += std::to_string(i);
    name += std::to_string(i);
    body += link(child);
    body += joint(name, "revolute", parent, child);
  }
  return robot(body);
}

// ---- the published files -------------------------------------------------------------------------

TEST(UrdfPanda, ErdMatchesBuiltinKinematics) {
  const fu::LoadReport report = load("erd_panda.urdf", "panda_link0", "panda_link8");
  const Chain builtin = ftforce::robots::panda();
  EXPECT_EQ(report.chain.name(), "panda");
  EXPECT_EQ(report.chain.dof(), 7);
  EXPECT_TRUE(report.chain.base().isApprox(Transform::Identity(), 0.0));
  for (int i = 0; i < 7; ++i) EXPECT_EQ(report.chain.joint(i).name, builtin.joint(i).name);
  expect_same_kinematics(report.chain, builtin, builtin, 1e-9);
  // Every panda_link{i} is Craig's DH frame i, so the link frames agree too.
  std::mt19937 rng(3);
  double worst = 0.0;
  for (int k = 0; k < 200; ++k) {
    const Eigen::VectorXd q = random_q(builtin, rng);
    ftforce::Kinematics a, b;
    ftforce::forward_kinematics(report.chain, q, a);
    ftforce::forward_kinematics(builtin, q, b);
    for (std::size_t i = 0; i < 7; ++i) worst = std::max(worst, (a.link[i].matrix() - b.link[i].matrix()).cwiseAbs().maxCoeff());
  }
  EXPECT_LT(worst, 1e-9);
  EXPECT_EQ(report.chain.description(), "URDF " + bundled_urdf("erd_panda.urdf") + ": panda_link0 -> panda_link8");
}

TEST(UrdfPanda, ErdLimitsMatchBuiltin) {
  const Chain chain = load("erd_panda.urdf", "panda_link0", "panda_link8").chain;
  const Chain builtin = ftforce::robots::panda();
  const double torque[7] = {87, 87, 87, 87, 12, 12, 12};
  for (int i = 0; i < 7; ++i) {
    SCOPED_TRACE(chain.joint(i).name);
    EXPECT_EQ(chain.joint(i).torque_max, torque[i]);
    EXPECT_EQ(chain.joint(i).torque_min, -torque[i]);
    EXPECT_EQ(chain.joint(i).torque_max, builtin.joint(i).torque_max);
    EXPECT_EQ(chain.joint(i).torque_min, builtin.joint(i).torque_min);
    EXPECT_EQ(chain.joint(i).q_min, builtin.joint(i).q_min);
    EXPECT_EQ(chain.joint(i).q_max, builtin.joint(i).q_max);
    EXPECT_EQ(chain.joint(i).type, ftforce::JointType::Revolute);
  }
}

TEST(UrdfPanda, ErdInertialsMergeTheFixedHand) {
  const fu::LoadReport report = load("erd_panda.urdf", "panda_link0", "panda_link8");
  const Chain& chain = report.chain;
  const Chain builtin = ftforce::robots::panda();
  ASSERT_TRUE(chain.has_inertials());
  // Links 1..6 carry nothing else: they are the built-in (franka_ros) values.
  for (int i = 0; i < 6; ++i) {
    SCOPED_TRACE(chain.joint(i).name);
    EXPECT_DOUBLE_EQ(chain.joint(i).inertial->mass, builtin.joint(i).inertial->mass);
    EXPECT_LT((chain.joint(i).inertial->com - builtin.joint(i).inertial->com).norm(), 1e-15);
    EXPECT_LT((chain.joint(i).inertial->inertia - builtin.joint(i).inertial->inertia).cwiseAbs().maxCoeff(), 1e-15);
  }
  // Link 7 also carries panda_link8 (0 kg) and panda_hand (0.73 kg), fixed to it; the
  // fingers sit behind prismatic joints and are left out, with a warning.
  EXPECT_NEAR(chain.joint(6).inertial->mass, 0.735522 + 0.73, 1e-12);
  // The hand's centre of mass in link 7: Tz(0.107) Rz(-pi/4) (-0.01, 0, 0.03).
  const Eigen::Vector3d hand = Eigen::Vector3d(0, 0, 0.107) + Eigen::AngleAxisd(-M_PI / 4, Eigen::Vector3d::UnitZ()) *
                                                                  Eigen::Vector3d(-0.01, 0, 0.03);
  const Eigen::Vector3d com = (0.735522 * Eigen::Vector3d(1.0517e-02, -4.252e-03, 6.1597e-02) + 0.73 * hand) / 1.465522;
  EXPECT_LT((chain.joint(6).inertial->com - com).norm(), 1e-12);
  EXPECT_TRUE(has_warning(report, "panda_finger_joint1")) << warnings_text(report);
  EXPECT_TRUE(has_warning(report, "panda_finger_joint2")) << warnings_text(report);
}

TEST(UrdfPanda, ErdGravityIsThePotentialGradient) {
  const Chain chain = load("erd_panda.urdf", "panda_link0", "panda_link8").chain;
  ASSERT_TRUE(chain.has_inertials());
  const RawModel raw = raw_file("erd_panda.urdf");
  std::mt19937 rng(11);
  const double h = 1e-6;
  double worst = 0.0, largest = 0.0;
  for (int k = 0; k < 50; ++k) {
    const Eigen::VectorXd q = random_q(chain, rng);
    const ftforce::JointVector g = ftforce::gravity_torque(chain, q);
    for (int i = 0; i < chain.dof(); ++i) {
      Eigen::VectorXd plus = q, minus = q;
      plus[i] += h;
      minus[i] -= h;
      const double gradient = (raw_potential(*raw, chain, plus) - raw_potential(*raw, chain, minus)) / (2 * h);
      worst = std::max(worst, std::abs(g[i] - gradient));
      largest = std::max(largest, std::abs(gradient));
    }
  }
  EXPECT_LT(worst, 1e-6);
  EXPECT_GT(largest, 1.0);  // the comparison is not between zeros
}

TEST(UrdfPanda, ErdDefaultTipListsTheCandidates) {
  const std::string message =
      message_of<std::invalid_argument>([] { (void)fu::load_file(bundled_urdf("erd_panda.urdf")); });
  EXPECT_CONTAINS(message, "erd_panda.urdf");
  EXPECT_CONTAINS(message, "ambiguous");
  EXPECT_CONTAINS(message, "panda_leftfinger");
  EXPECT_CONTAINS(message, "panda_rightfinger");
  EXPECT_CONTAINS(message, "panda_hand_tcp");
  EXPECT_CONTAINS(message, "panda_link8");  // offered as a link before the branch
}

TEST(UrdfPanda, DrakeArmMatchesBuiltinKinematics) {
  const fu::LoadReport report = load("drake_panda_arm.urdf");  // defaults: panda_link0 -> panda_link8
  EXPECT_EQ(report.base_link, "panda_link0");
  EXPECT_EQ(report.tip_link, "panda_link8");
  const Chain builtin = ftforce::robots::panda();
  expect_same_kinematics(report.chain, builtin, builtin, 1e-9);
  EXPECT_TRUE(report.chain.has_inertials());  // panda_link8 has none, but it is fixed to link 7
  EXPECT_EQ(report.chain.joint(4).torque_max, 12.0);
}

TEST(UrdfUr5e, MatchesBuiltinFromTheBaseBesideTheArm) {
  // `base` hangs off `base_link` by a fixed joint, beside the arm: not an ancestor of tool0.
  const fu::LoadReport report = load("ur-noetic_ur5e.urdf", "base", "tool0");
  const Chain builtin = ftforce::robots::ur5e();
  EXPECT_EQ(report.chain.name(), "ur5e_robot");
  expect_same_kinematics(report.chain, builtin, builtin, 1e-8);  // the file's angles have ten digits
  const double torque[6] = {150, 150, 150, 28, 28, 28};
  for (int i = 0; i < 6; ++i) {
    EXPECT_EQ(report.chain.joint(i).name, builtin.joint(i).name);
    EXPECT_EQ(report.chain.joint(i).torque_max, torque[i]);
    EXPECT_EQ(report.chain.joint(i).torque_min, -torque[i]);
  }
  EXPECT_TRUE(report.chain.has_inertials());
  // From the root `base_link` (REP-103, base = Rz(pi) of it) the same arm is turned by pi.
  const fu::LoadReport from_root = load("ur-noetic_ur5e.urdf");
  EXPECT_EQ(from_root.base_link, "base_link");
  EXPECT_EQ(from_root.tip_link, "tool0");
  const Chain turned = builtin.with_base(Transform(Eigen::AngleAxisd(M_PI, Eigen::Vector3d::UnitZ())));
  expect_same_kinematics(from_root.chain, turned, builtin, 1e-8);
}

TEST(UrdfIiwa, DrakeMatchesBuiltin) {
  const fu::LoadReport report = load("drake_iiwa14_no_collision.urdf", "base", "iiwa_link_ee_kuka");
  const Chain builtin = ftforce::robots::iiwa14();
  expect_same_kinematics(report.chain, builtin, builtin, 1e-9);
  const double torque[7] = {320, 320, 176, 176, 110, 40, 40};
  for (int i = 0; i < 7; ++i) {
    SCOPED_TRACE(report.chain.joint(i).name);
    EXPECT_EQ(report.chain.joint(i).torque_max, torque[i]);
    EXPECT_EQ(report.chain.joint(i).torque_min, -torque[i]);
    EXPECT_NEAR(report.chain.joint(i).q_min, builtin.joint(i).q_min, 1e-9);  // the file: 11 digits
    EXPECT_NEAR(report.chain.joint(i).q_max, builtin.joint(i).q_max, 1e-9);
  }
  // Default tip: the fixed frames after iiwa_link_7 branch (ee_kuka, ee): link 7, warned.
  const fu::LoadReport by_default = load("drake_iiwa14_no_collision.urdf");
  EXPECT_EQ(by_default.tip_link, "iiwa_link_7");
  EXPECT_TRUE(has_warning(by_default, "iiwa_link_ee_kuka")) << warnings_text(by_default);
}

TEST(UrdfIiwa, BenchmarkWithoutLimitsLoadsWithAWarning) {
  const fu::LoadReport report = load("drake_benchmark_kuka_iiwa_robot.urdf");
  EXPECT_EQ(report.base_link, "base");
  EXPECT_EQ(report.tip_link, "iiwa_link_7");
  ASSERT_EQ(report.chain.dof(), 7);
  EXPECT_TRUE(has_warning(report, "no <limit>")) << warnings_text(report);
  EXPECT_TRUE(has_warning(report, "iiwa_joint_1")) << warnings_text(report);
  for (const ftforce::Joint& joint : report.chain.joints()) {
    SCOPED_TRACE(joint.name);
    EXPECT_EQ(joint.q_min, -kInf);
    EXPECT_EQ(joint.q_max, kInf);
    EXPECT_EQ(joint.torque_min, -kInf);
    EXPECT_EQ(joint.torque_max, kInf);
  }
  EXPECT_FALSE(report.chain.has_torque_limits());
  EXPECT_TRUE(report.chain.has_inertials());
  // Same geometry as the built-in iiwa14, to iiwa_link_7: 0.045 m short of the flange.
  const Chain builtin = ftforce::robots::iiwa14();
  const Chain short_tool = builtin.with_tool(Transform(Eigen::Translation3d(0.0, 0.0, -0.045)));
  expect_same_kinematics(report.chain, short_tool, builtin, 1e-9);
  EXPECT_GT(kinematics_gap(report.chain, builtin, builtin, 10).pose, 0.04);  // the shortening is real
}

TEST(UrdfPuma, RtbLoadsAsSixJoints) {
  const fu::LoadReport report = load("rtb_puma560_robot.urdf");
  EXPECT_EQ(report.base_link, "link1");
  EXPECT_EQ(report.tip_link, "link7");
  EXPECT_EQ(report.chain.dof(), 6);
  EXPECT_EQ(report.chain.name(), "Puma560");
  EXPECT_FALSE(report.chain.has_inertials());
  EXPECT_TRUE(has_warning(report, "no <inertial>")) << warnings_text(report);
  EXPECT_EQ(report.chain.joint(0).torque_max, 1000.0);
  expect_link_frames_match(*raw_file("rtb_puma560_robot.urdf"), report, 1e-12);
}

TEST(UrdfFiles, OthersLoadAndKeepTheUrdfLinkFrames) {
  struct Case {
    const char* file;
    const char* base;
    const char* tip;
    int dof;
    double torque;  // joint 1; infinity for none
  };
  const Case cases[] = {
      {"bullet_kuka_iiwa_model.urdf", "", "", 7, 300},
      {"tesseract_lbr_iiwa_14_r820.urdf", "", "", 7, kInf},
      {"tesseract_iiwa7.urdf", "", "", 7, kInf},
      {"erd_ur5_robot.urdf", "base", "tool0", 6, 150},
      {"erd_ur5_joint_limited_robot.urdf", "base", "tool0", 6, 150},
      {"ur-noetic_ur5.urdf", "base", "tool0", 6, 150},
      {"ur-noetic_ur5e.urdf", "", "", 6, 150},
      {"drake_iiwa14_no_collision.urdf", "base", "iiwa_link_ee", 7, 320},
      {"erd_panda.urdf", "panda_link0", "panda_hand_tcp", 7, 87},
  };
  for (const Case& c : cases) {
    SCOPED_TRACE(c.file);
    const fu::LoadReport report = load(c.file, c.base, c.tip);
    EXPECT_EQ(report.chain.dof(), c.dof);
    EXPECT_EQ(report.chain.joint(0).torque_max, c.torque);
    expect_link_frames_match(*raw_file(c.file), report, 1e-12);
  }
  // Tesseract's effort="0" means unspecified: no torque limits, with a warning.
  const fu::LoadReport tesseract = load("tesseract_lbr_iiwa_14_r820.urdf");
  EXPECT_EQ(tesseract.tip_link, "tool0");
  EXPECT_FALSE(tesseract.chain.has_torque_limits());
  EXPECT_TRUE(has_warning(tesseract, "effort=\"0\"")) << warnings_text(tesseract);
  EXPECT_EQ(tesseract.chain.joint(1).q_max, 2.0942);  // position limits are still read
  // Its axes include 0 -1 0: a real-world model about 0.8 mm off the ideal DH.
  const Chain iiwa = ftforce::robots::iiwa14();
  const double gap = kinematics_gap(tesseract.chain, iiwa, iiwa, 100).pose;
  EXPECT_GT(gap, 1e-4);
  EXPECT_LT(gap, 2e-3);
  // Bullet's iiwa: the same DH with the tool 0.045 m short (angles with 12 digits).
  const Chain bullet = load("bullet_kuka_iiwa_model.urdf").chain;
  expect_same_kinematics(bullet, iiwa.with_tool(Transform(Eigen::Translation3d(0.0, 0.0, -0.045))), iiwa, 1e-9);
}

// ---- synthetic models ----------------------------------------------------------------------------

TEST(UrdfJoints, ArbitraryAxesAreTheMotionFrameZ) {
  const std::string xml = robot(
      link("a") + link("b") + link("c") + link("d") + link("e") +
      joint("tilted", "revolute", "a", "b", "1 1 0", kLimit, "<origin xyz=\"0.1 0.2 0.3\" rpy=\"0.3 -0.2 0.1\"/>") +
      joint("slide", "prismatic", "b", "c", "0 2 0", kLimit, "<origin xyz=\"0 0 0.2\" rpy=\"0 0.5 0\"/>") +
      joint("down", "revolute", "c", "d", "0 0 -1") +
      joint("odd", "continuous", "d", "e", "0.2 -0.3 -0.9", "", "<origin xyz=\"0.05 0 0\" rpy=\"1 2 3\"/>"));
  const fu::LoadReport report = fu::load_string(xml);
  ASSERT_EQ(report.chain.dof(), 4);
  EXPECT_EQ(report.chain.joint(1).type, ftforce::JointType::Prismatic);
  const RawModel raw = ::urdf::parseURDF(xml);
  ASSERT_TRUE(raw);
  expect_link_frames_match(*raw, report, 1e-12);
  // Each motion frame's z axis is the normalised URDF axis.
  ftforce::Kinematics fk;
  ftforce::forward_kinematics(report.chain, Eigen::VectorXd::Zero(4), fk);
  const Eigen::Matrix3d r0 = Eigen::AngleAxisd(0.1, Eigen::Vector3d::UnitZ()).toRotationMatrix() *
                             Eigen::AngleAxisd(-0.2, Eigen::Vector3d::UnitY()).toRotationMatrix() *
                             Eigen::AngleAxisd(0.3, Eigen::Vector3d::UnitX()).toRotationMatrix();
  EXPECT_LT((fk.motion[0].linear().col(2) - r0 * Eigen::Vector3d(1, 1, 0).normalized()).norm(), 1e-12);
  EXPECT_LT((fk.motion[0].translation() - Eigen::Vector3d(0.1, 0.2, 0.3)).norm(), 1e-15);
}

TEST(UrdfJoints, BaseBesideTheChainComposesInverseFixedTransforms) {
  // side2 -> side -> a by fixed joints, then the arm a -> b -> c: side2 is not above c.
  const std::string xml = robot(
      link("a") + link("b") + link("c") + link("side") + link("side2") +
      joint("j1", "revolute", "a", "b", "0 1 0", kLimit, "<origin xyz=\"0 0 0.3\" rpy=\"0.2 0 0\"/>") +
      joint("j2", "revolute", "b", "c", "1 0 0", kLimit, "<origin xyz=\"0.4 0 0\" rpy=\"0 0 0.7\"/>") +
      joint("mount", "fixed", "a", "side", "", "", "<origin xyz=\"0.1 -0.2 0.05\" rpy=\"0.3 -0.4 1.1\"/>") +
      joint("mount2", "fixed", "side", "side2", "", "", "<origin xyz=\"0 0.5 0\" rpy=\"-0.6 0.1 0\"/>"));
  const fu::LoadReport report = fu::load_string(xml, {"side2", "c"});
  EXPECT_EQ(report.base_link, "side2");
  ASSERT_EQ(report.chain.dof(), 2);
  EXPECT_TRUE(report.chain.base().isApprox(Transform::Identity(), 0.0));
  const RawModel raw = ::urdf::parseURDF(xml);
  ASSERT_TRUE(raw);
  expect_link_frames_match(*raw, report, 1e-12);
  // With the default tip, from the side link: the top of its rigid body is a.
  EXPECT_EQ(fu::load_string(xml, {"side2", ""}).tip_link, "c");
}

TEST(UrdfJoints, ContinuousJointHasNoPositionLimits) {
  const std::string xml = robot(link("a") + link("b") + link("c") +
                                joint("spin", "continuous", "a", "b", "0 0 1", "<limit effort=\"5\" velocity=\"1\"/>") +
                                joint("free", "continuous", "b", "c", "0 1 0", ""));
  const fu::LoadReport report = fu::load_string(xml);
  ASSERT_EQ(report.chain.dof(), 2);
  for (const ftforce::Joint& joint : report.chain.joints()) {
    EXPECT_EQ(joint.type, ftforce::JointType::Revolute);
    EXPECT_EQ(joint.q_min, -kInf);
    EXPECT_EQ(joint.q_max, kInf);
  }
  EXPECT_EQ(report.chain.joint(0).torque_max, 5.0);
  EXPECT_EQ(report.chain.joint(0).torque_min, -5.0);
  EXPECT_EQ(report.chain.joint(1).torque_max, kInf);
  EXPECT_FALSE(has_warning(report, "<limit>")) << warnings_text(report);  // legal for continuous joints
}

TEST(UrdfInertials, MergedWithTheParallelAxisTheorem) {
  const std::string xml = robot(
      link("a") +
      "<link name=\"b\"><inertial><origin xyz=\"0 0 0\" rpy=\"0 0 1.5707963267948966\"/><mass value=\"1\"/>"
      "<inertia ixx=\"1\" ixy=\"0\" ixz=\"0\" iyy=\"2\" iyz=\"0\" izz=\"3\"/></inertial></link>"
      "<link name=\"c\"><inertial><mass value=\"3\"/>"
      "<inertia ixx=\"0\" ixy=\"0\" ixz=\"0\" iyy=\"0\" iyz=\"0\" izz=\"0\"/></inertial></link>" +
      joint("j", "revolute", "a", "b") +
      joint("weld", "fixed", "b", "c", "", "", "<origin xyz=\"1 0 0\" rpy=\"0 0 0\"/>"));
  const Chain chain = fu::load_string(xml, {"a", "b"}).chain;
  ASSERT_TRUE(chain.has_inertials());
  const ftforce::Inertial& in = *chain.joint(0).inertial;
  EXPECT_DOUBLE_EQ(in.mass, 4.0);
  EXPECT_LT((in.com - Eigen::Vector3d(0.75, 0, 0)).norm(), 1e-15);
  // diag(1,2,3) turned by Rz(pi/2) is diag(2,1,3); the offsets add 0.5625 + 0.1875 about y, z.
  const Eigen::Matrix3d expected = Eigen::Vector3d(2.0, 1.75, 3.75).asDiagonal();
  EXPECT_LT((in.inertia - expected).cwiseAbs().maxCoeff(), 1e-12) << in.inertia;
}

TEST(UrdfInertials, OneMissingLinkMeansNone) {
  const std::string xml = robot(
      link("a") + "<link name=\"b\"><inertial><mass value=\"1\"/><inertia ixx=\"1\" ixy=\"0\" ixz=\"0\" iyy=\"1\" "
                  "iyz=\"0\" izz=\"1\"/></inertial></link>" +
      link("c") + joint("j1", "revolute", "a", "b") + joint("j2", "revolute", "b", "c"));
  const fu::LoadReport report = fu::load_string(xml);
  EXPECT_FALSE(report.chain.has_inertials());
  EXPECT_FALSE(report.chain.joint(0).inertial.has_value());
  EXPECT_TRUE(has_warning(report, "link c")) << warnings_text(report);
}

// ---- errors --------------------------------------------------------------------------------------

TEST(UrdfErrors, MissingFile) {
  const std::string path = bundled_urdf("no_such_robot.urdf");
  const std::string message = message_of<std::runtime_error>([&] { (void)fu::load_file(path); });
  EXPECT_CONTAINS(message, path);
  EXPECT_CONTAINS(message, "no such file");
}

TEST(UrdfErrors, MalformedXml) {
  const std::string message = message_of<std::runtime_error>(
      [] { (void)fu::load_string("<robot name=\"r\"><link name=\"a\"></robot>", {}, "broken.urdf"); });
  EXPECT_CONTAINS(message, "broken.urdf");
  EXPECT_CONTAINS(message, "XML does not parse");
  EXPECT_EQ(message.find('\n'), std::string::npos);
}

TEST(UrdfErrors, InvalidUrdfIsOneLine) {
  // Well-formed XML, but the joint names a link that does not exist.
  const std::string message = message_of<std::runtime_error>(
      [] { (void)fu::load_string(robot(link("a") + joint("j", "revolute", "a", "ghost")), {}, "ghost.urdf"); });
  EXPECT_CONTAINS(message, "ghost.urdf");
  EXPECT_CONTAINS(message, "not a valid URDF");
  EXPECT_CONTAINS(message, "ghost");
  EXPECT_EQ(message.find('\n'), std::string::npos);
}

TEST(UrdfErrors, UnknownBaseLink) {
  const std::string message = message_of<std::invalid_argument>(
      [] { (void)load("erd_panda.urdf", "panda_link_0", "panda_link8"); });
  EXPECT_CONTAINS(message, "unknown base link 'panda_link_0'");
  EXPECT_CONTAINS(message, "panda_link0");  // suggested
}

TEST(UrdfErrors, UnknownTipLink) {
  const std::string message = message_of<std::invalid_argument>([] { (void)load("erd_panda.urdf", "", "flange"); });
  EXPECT_CONTAINS(message, "erd_panda.urdf");
  EXPECT_CONTAINS(message, "unknown tip link 'flange'");
}

// The project's one edit distance counts a swap of neighbours as one edit, as a typist makes
// it: two swaps are two edits (within a third of the name), not four substitutions.
TEST(UrdfErrors, UnknownLinkWithSwappedLettersIsSuggested) {
  const std::string message = message_of<std::invalid_argument>([] { (void)load("erd_panda.urdf", "", "pnada_hnad"); });
  EXPECT_CONTAINS(message, "unknown tip link 'pnada_hnad' (did you mean: panda_hand?)");
}

TEST(UrdfErrors, NoPathAcrossBranches) {
  const std::string message = message_of<std::invalid_argument>(
      [] { (void)load("erd_panda.urdf", "panda_leftfinger", "panda_rightfinger"); });
  EXPECT_CONTAINS(message, "no path");
  EXPECT_CONTAINS(message, "panda_finger_joint1");
}

TEST(UrdfErrors, MimicJointInChain) {
  const std::string message =
      message_of<std::invalid_argument>([] { (void)load("erd_panda.urdf", "panda_hand", "panda_rightfinger"); });
  EXPECT_CONTAINS(message, "panda_finger_joint2");
  EXPECT_CONTAINS(message, "mimic");
  // The same joint off the chain is ignored: the other finger loads.
  EXPECT_EQ(load("erd_panda.urdf", "panda_hand", "panda_leftfinger").chain.dof(), 1);
}

TEST(UrdfErrors, FloatingJointInChain) {
  const std::string xml = robot(link("world") + link("a") + link("b") +
                                joint("free_flyer", "floating", "world", "a", "", "") + joint("j", "revolute", "a", "b"));
  const std::string message = message_of<std::invalid_argument>([&] { (void)fu::load_string(xml); });
  EXPECT_CONTAINS(message, "free_flyer");
  EXPECT_CONTAINS(message, "floating");
  EXPECT_EQ(fu::load_string(xml, {"a", "b"}).chain.dof(), 1);  // above it, fine
}

TEST(UrdfErrors, MoreThanSevenMovingJoints) {
  EXPECT_EQ(fu::load_string(serial(7)).chain.dof(), 7);
  const std::string message = message_of<std::invalid_argument>([] { (void)fu::load_string(serial(8)); });
  EXPECT_CONTAINS(message, "8 moving joints");
  EXPECT_CONTAINS(message, "at most 7");
}

TEST(UrdfErrors, ZeroAxis) {
  const std::string xml = robot(link("a") + link("b") + joint("nowhere", "revolute", "a", "b", "0 0 0"));
  const std::string message = message_of<std::invalid_argument>([&] { (void)fu::load_string(xml); });
  EXPECT_CONTAINS(message, "nowhere");
  EXPECT_CONTAINS(message, "zero");
}

TEST(UrdfErrors, OnlyFixedJoints) {
  const std::string xml = robot(link("a") + link("b") + joint("weld", "fixed", "a", "b", "", ""));
  const std::string message = message_of<std::invalid_argument>([&] { (void)fu::load_string(xml, {"a", "b"}); });
  EXPECT_CONTAINS(message, "no moving joint");
}

// ---- bad input found by fuzzing (docs/testing.md, "Fuzzing") ----

const std::string kCycleNote = " (a joint cycle, or a joint whose parent is its child)";

TEST(UrdfErrors, LinksOnAJointCycleAreRefusedNamingThem) {
  // Finding 3: urdfdom accepts root -> x beside b -> c -> b (every link but the root has a
  // parent); the loader followed c's parents forever, for any tip.
  const std::string cycle = robot(link("root") + link("x") + link("b") + link("c") + joint("rx", "revolute", "root", "x") +
                                  joint("bc", "revolute", "b", "c") + joint("cb", "fixed", "c", "b", "", ""));
  for (const char* tip : {"", "c", "x"}) {
    EXPECT_EQ(outcome_in_child([&] { (void)fu::load_string(cycle, {"", tip}, "cycle.urdf"); }),
              "runtime_error: cycle.urdf: not a valid URDF: links b, c are not connected to the root link 'root'" +
                  kCycleNote)
        << "tip '" << tip << "'";
  }
  // A joint whose parent is its child.
  const std::string self = robot(link("base") + link("a") + link("t") + joint("j1", "continuous", "base", "a", "1 0 0", "") +
                                 joint("loop", "continuous", "t", "t", "1 0 0", ""));
  EXPECT_EQ(outcome_in_child([&] { (void)fu::load_string(self, {"", "t"}, "loop.urdf"); }),
            "runtime_error: loop.urdf: not a valid URDF: link t is not connected to the root link 'base'" + kCycleNote);
}

TEST(UrdfErrors, LinkThatIsTheChildOfTwoJointsIsRefused) {
  // urdfdom keeps the last parent; the walks down the tree met x twice (exponential time for
  // a ladder of such diamonds).
  const std::string xml = robot(link("root") + link("x") + link("y") + joint("j1", "fixed", "root", "x", "", "") +
                                joint("j2", "fixed", "root", "y", "", "") + joint("j3", "revolute", "y", "x"));
  const std::string message = message_of<std::runtime_error>([&] { (void)fu::load_string(xml, {}, "two.urdf"); });
  EXPECT_EQ(message, "two.urdf: not a valid URDF: link 'x' is the child of two joints, 'j1' and 'j3' (a URDF is a tree)");
}

TEST(UrdfErrors, ControlCharactersInNamesAreEscaped) {
  // Finding 5: names are the file's text, and &#10; is a newline; every message and warning
  // stays one line, the names escaped (\n, \t, \xNN).
  const std::string branch = robot(link("root") + link("a&#10;left") + link("b&#10;right") +
                                   joint("ja", "revolute", "root", "a&#10;left") +
                                   joint("jb", "revolute", "root", "b&#10;right"));
  const std::string message = message_of<std::invalid_argument>([&] { (void)fu::load_string(branch, {}, "names.urdf"); });
  EXPECT_EQ(message.find_first_of("\r\n"), std::string::npos) << message;
  EXPECT_CONTAINS(message, "candidate tip links: a\\nleft, b\\nright;");
  const std::string tip = message_of<std::invalid_argument>([&] { (void)fu::load_string(branch, {"", "a\tleft\x01"}); });
  EXPECT_CONTAINS(tip, "unknown tip link 'a\\tleft\\x01'");
  // A warning that names a joint (no <limit>).
  const fu::LoadReport report =
      fu::load_string(robot(link("a") + link("b") + joint("j&#10;1", "revolute", "a", "b", "0 0 1", "")));
  EXPECT_TRUE(has_warning(report, "joint j\\n1 has no <limit>")) << warnings_text(report);
  for (const std::string& w : report.warnings) EXPECT_EQ(w.find('\n'), std::string::npos) << w;
  EXPECT_EQ(report.chain.joint(0).name, "j\n1");  // the name itself is kept
}

TEST(UrdfJoints, TinyAndHugeAxesKeepTheirDirection) {
  // Finding 7: the axis was normalised by norm(), which underflows for 1e-200 (refused as
  // zero) and overflows for 1e200. Only the direction counts.
  const auto chain_with_axis = [](const std::string& axis) {
    return fu::load_string(robot(link("a") + link("b") + joint("j", "revolute", "a", "b", axis))).chain;
  };
  const std::vector<std::pair<std::string, std::string>> same = {
      {"1e-200 0 0", "1 0 0"}, {"1e200 0 0", "1 0 0"},     {"5e-324 0 0", "1 0 0"},
      {"0 -1.7e308 0", "0 -1 0"}, {"1e-200 1e-200 0", "1 1 0"}, {"0 -3e200 4e200", "0 -3 4"}};
  for (const auto& [extreme, plain] : same) {
    const Chain a = chain_with_axis(extreme), b = chain_with_axis(plain);
    EXPECT_TRUE((a.joint(0).before.matrix().array() == b.joint(0).before.matrix().array()).all())
        << extreme << "\n" << a.joint(0).before.matrix() << "\n" << b.joint(0).before.matrix();
    EXPECT_TRUE((a.joint(0).after.matrix().array() == b.joint(0).after.matrix().array()).all()) << extreme;
  }
}

TEST(UrdfErrors, NegativeOrUnreadableMassNamesTheLink) {
  // Finding 7: a link of -4 kg welded to one of 5 kg made a 1 kg body with its centre of mass
  // 4 m away; urdfdom keeps a mass it cannot read ("nan", "1e999") as 0 kg.
  const auto with_mass = [](const std::string& value) {
    const std::string inertia = "<inertia ixx=\"1\" ixy=\"0\" ixz=\"0\" iyy=\"1\" iyz=\"0\" izz=\"1\"/>";
    return robot(link("a") + "<link name=\"b\"><inertial><mass value=\"5\"/>" + inertia + "</inertial></link>" +
                 "<link name=\"c\"><inertial><origin xyz=\"1 0 0\"/><mass value=\"" + value + "\"/>" + inertia +
                 "</inertial></link>" + joint("j", "revolute", "a", "b") + joint("weld", "fixed", "b", "c", "", ""));
  };
  EXPECT_DOUBLE_EQ(fu::load_string(with_mass("4"), {"a", "b"}).chain.joint(0).inertial->mass, 9.0);
  EXPECT_DOUBLE_EQ(fu::load_string(with_mass("0"), {"a", "b"}).chain.joint(0).inertial->mass, 5.0);
  EXPECT_EQ(message_of<std::invalid_argument>([&] { (void)fu::load_string(with_mass("-4"), {"a", "b"}, "m.urdf"); }),
            "m.urdf: link 'c' (line 2) has a negative <mass> (-4 kg)");
  for (const char* value : {"nan", "inf", "-inf", "1e999", "abc", " 2 "}) {
    const std::string message =
        message_of<std::invalid_argument>([&] { (void)fu::load_string(with_mass(value), {"a", "b"}, "m.urdf"); });
    EXPECT_EQ(message, "m.urdf: link 'c' (line 2) has <mass value=\"" + std::string(value) +
                           "\">, which is not a finite number (urdfdom would take it as 0 kg)");
  }
}

TEST(UrdfErrors, PercentInAnAttributeValueIsRefused) {
  // Finding 8: urdfdom hands some values to printf as the format (a malformed <mass value>
  // or <origin xyz>): "%s" read and "%n" wrote through garbage pointers (SIGSEGV).
  const std::string mass =
      "<robot name=\"r\"><link name=\"base\"/><link name=\"a\"><inertial><mass "
      "value=\"%s%s%s%s%s%s%s%s%s%s%s%s%s%s%s%s\"/></inertial></link><joint name=\"j\" type=\"continuous\">"
      "<parent link=\"base\"/><child link=\"a\"/></joint></robot>";
  const std::string refused = "; refused, because urdfdom would use it as a printf format";
  EXPECT_EQ(outcome_in_child([&] { (void)fu::load_string(mass, {}, "format.urdf"); }),
            "runtime_error: format.urdf: attribute 'value' of <mass> (line 1) contains '%'" + refused);
  // Anywhere (a <visual> origin), and written as a character reference.
  for (const char* xyz : {"0 %n 0", "0 &#37;n 0"}) {
    const std::string visual = robot(link("a") + "<link name=\"b\"><visual><origin xyz=\"" + xyz +
                                     "\"/><geometry><box size=\"1 1 1\"/></geometry></visual></link>" +
                                     joint("j", "revolute", "a", "b"));
    EXPECT_EQ(outcome_in_child([&] { (void)fu::load_string(visual, {}, "visual.urdf"); }),
              "runtime_error: visual.urdf: attribute 'xyz' of <origin> (line 2) contains '%'" + refused)
        << xyz;
  }
}

}  // namespace
