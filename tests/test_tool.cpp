// test_tool.cpp — the Tool (TCP offset and payload) mounted on a Chain (chain.hpp).
// Room: ik's tests of Chain::with_tool(const Tool&) and xyz_rpy; reads chain, kinematics,
// robots, urdf and KDL (the oracle), touches nothing else.
//   - xyz_rpy against KDL::Rotation::RPY (fixed-axis X-Y-Z, URDF's convention);
//   - the TCP pose is the flange pose times the offset, the TCP Jacobian (both frames) equals
//     central finite differences of the TCP pose;
//   - the gravity torque with a payload equals central finite differences of the potential
//     energy of links and payload, computed from the chain *without* the payload;
//   - the gravity torque with a payload equals KDL's ChainIdSolver_RNE at rest, with the
//     TCP and the payload as two last fixed segments;
//   - bad tools are errors naming the field; a massless tool changes only the tool frame.
#include "ftforce/chain.hpp"
#include "ftforce/kinematics.hpp"
#include "ftforce/robots.hpp"
#include "ftforce/urdf.hpp"
#include "support/kdl_model.hpp"
#include "support/random.hpp"

#include <gtest/gtest.h>
#include <kdl/chain.hpp>
#include <kdl/chainidsolver_recursive_newton_euler.hpp>
#include <kdl/frames.hpp>
#include <kdl/jntarray.hpp>
#include <kdl/rigidbodyinertia.hpp>

#include <cmath>
#include <functional>
#include <limits>
#include <numbers>
#include <string>
#include <vector>

namespace {

using ftforce::Chain;
using ftforce::Frame;
using ftforce::Tool;
using ftforce::Transform;

constexpr double kPi = std::numbers::pi;

using ftforce::test::to_kdl;

// A random tool: an offset within 0.3 m, a payload of 0.1..5 kg at up to 0.2 m from the TCP.
Tool random_tool(ftforce::test::Rng& rng) {
  Tool tool;
  tool.offset = ftforce::test::random_transform(rng, 0.3);
  tool.mass = std::uniform_real_distribution<double>(0.1, 5.0)(rng);
  for (int k = 0; k < 3; ++k) tool.com[k] = std::uniform_real_distribution<double>(-0.2, 0.2)(rng);
  return tool;
}

// The robots with link inertials, built-in and from the bundled URDF files.
std::vector<Chain> robots_with_inertials() {
  std::vector<Chain> out{ftforce::robots::puma560(), ftforce::robots::ur5e(), ftforce::robots::panda()};
  out.push_back(ftforce::urdf::load_file(std::string(FTFORCE_SOURCE_DIR) + "/robots/ur-noetic_ur5.urdf", {"base", "tool0"}).chain);
  for (const Chain& chain : out) EXPECT_TRUE(chain.has_inertials()) << chain.name();
  return out;
}

TEST(Tool, XyzRpyIsUrdfsFixedAxisOrderAsKdlReadsIt) {
  auto rng = ftforce::test::make_rng("Tool.XyzRpy");
  for (int c = 0; c < ftforce::test::cases(200); ++c) {
    const Eigen::Vector3d rpy(std::uniform_real_distribution<double>(-kPi, kPi)(rng),
                              std::uniform_real_distribution<double>(-kPi / 2, kPi / 2)(rng),
                              std::uniform_real_distribution<double>(-kPi, kPi)(rng));
    const Eigen::Vector3d xyz = Eigen::Vector3d::Random();
    const Transform t = ftforce::xyz_rpy(xyz, rpy);
    const KDL::Rotation k = KDL::Rotation::RPY(rpy.x(), rpy.y(), rpy.z());
    for (int r = 0; r < 3; ++r) {
      for (int col = 0; col < 3; ++col) ASSERT_NEAR(t.linear()(r, col), k(r, col), 1e-15) << rpy.transpose();
    }
    ASSERT_EQ(t.translation(), xyz);
  }
  // A quarter turn about z alone sends x to y.
  const Transform yaw = ftforce::xyz_rpy(Eigen::Vector3d::Zero(), Eigen::Vector3d(0, 0, kPi / 2));
  EXPECT_NEAR((yaw.linear() * Eigen::Vector3d::UnitX() - Eigen::Vector3d::UnitY()).norm(), 0.0, 1e-15);
  EXPECT_THROW((void)ftforce::xyz_rpy(Eigen::Vector3d(NAN, 0, 0), Eigen::Vector3d::Zero()), std::invalid_argument);
  EXPECT_THROW((void)ftforce::xyz_rpy(Eigen::Vector3d::Zero(), Eigen::Vector3d(0, INFINITY, 0)),
               std::invalid_argument);
}

TEST(Tool, TcpPoseIsFlangeTimesOffsetAndMasslessToolKeepsTheInertials) {
  auto rng = ftforce::test::make_rng("Tool.TcpPose");
  for (const Chain& flange : robots_with_inertials()) {
    Tool tool = random_tool(rng);
    tool.mass = 0.0;
    const Chain chain = flange.with_tool(tool);
    for (int c = 0; c < 50; ++c) {
      const Eigen::VectorXd q = ftforce::test::random_pose(flange, rng);
      const Transform expected = ftforce::tool_pose(flange, q) * tool.offset;
      ASSERT_LT((ftforce::tool_pose(chain, q).matrix() - expected.matrix()).cwiseAbs().maxCoeff(), 1e-14);
      // No payload: the gravity torque is the bare arm's, bit for bit.
      ASSERT_EQ(ftforce::gravity_torque(chain, q), ftforce::gravity_torque(flange, q)) << flange.name();
    }
  }
}

// Rows [v; w] of the TCP from central differences of its pose: v = dp/dq, w from dR R^T.
ftforce::Jacobian finite_difference_jacobian(const Chain& chain, const Eigen::VectorXd& q, Frame frame) {
  const double h = 1e-6;
  ftforce::Jacobian j(6, chain.dof());
  const Transform at = ftforce::tool_pose(chain, q);
  for (int i = 0; i < chain.dof(); ++i) {
    Eigen::VectorXd plus = q, minus = q;
    plus[i] += h;
    minus[i] -= h;
    const Transform a = ftforce::tool_pose(chain, plus);
    const Transform b = ftforce::tool_pose(chain, minus);
    const Eigen::AngleAxisd turn(a.linear() * b.linear().transpose());
    Eigen::Vector3d v = (a.translation() - b.translation()) / (2 * h);
    Eigen::Vector3d w = turn.angle() * turn.axis() / (2 * h);
    if (frame == Frame::Tool) {
      v = at.linear().transpose() * v;
      w = at.linear().transpose() * w;
    }
    j.col(i) << v, w;
  }
  return j;
}

TEST(Tool, TcpJacobianEqualsFiniteDifferencesBothFrames) {
  SCOPED_TRACE(ftforce::test::describe_seed(200));
  auto rng = ftforce::test::make_rng("Tool.TcpJacobian");
  std::vector<Chain> flanges = robots_with_inertials();
  flanges.push_back(ftforce::robots::iiwa14());  // a tool needs no inertials when it has no mass
  for (const Chain& flange : flanges) {
    for (int c = 0; c < ftforce::test::cases(200); ++c) {
      Tool tool = random_tool(rng);
      if (!flange.has_inertials()) tool.mass = 0.0;
      const Chain chain = flange.with_tool(tool);
      const Eigen::VectorXd q = ftforce::test::random_pose(chain, rng);
      for (const Frame frame : {Frame::Base, Frame::Tool}) {
        const ftforce::Jacobian analytic = ftforce::jacobian(chain, q, frame);
        const ftforce::Jacobian numeric = finite_difference_jacobian(chain, q, frame);
        ASSERT_LT((analytic - numeric).cwiseAbs().maxCoeff(), 1e-8)
            << chain.name() << " " << to_string(frame) << ", q = " << q.transpose() << "\n"
            << analytic << "\n"
            << numeric;
      }
    }
  }
}

// V(q) of the links (the chain without the payload) plus the payload at the TCP.
double potential_energy(const Chain& flange, const Tool& tool, const Eigen::VectorXd& q) {
  ftforce::Kinematics fk;
  ftforce::forward_kinematics(flange, q, fk);
  double v = 0.0;
  for (int i = 0; i < flange.dof(); ++i) {
    const ftforce::Inertial& in = *flange.joint(i).inertial;
    v -= in.mass * flange.gravity().dot(fk.link[static_cast<std::size_t>(i)] * in.com);
  }
  const Transform tcp = fk.tool * tool.offset;
  return v - tool.mass * flange.gravity().dot(tcp * tool.com);
}

TEST(Tool, PayloadGravityTorqueEqualsPotentialEnergyGradient) {
  SCOPED_TRACE(ftforce::test::describe_seed(300));
  auto rng = ftforce::test::make_rng("Tool.PayloadEnergy");
  for (const Chain& base_chain : robots_with_inertials()) {
    for (const bool tilted : {false, true}) {
      // A moved base and a tilted gravity too: the payload term must use both.
      const Chain flange = tilted ? base_chain.with_base(ftforce::test::random_transform(rng, 0.5))
                                        .with_gravity(Eigen::Vector3d(1.5, -2.0, -9.0))
                                  : base_chain;
      for (int c = 0; c < ftforce::test::cases(300); ++c) {
        const Tool tool = random_tool(rng);
        const Chain chain = flange.with_tool(tool);
        const Eigen::VectorXd q = ftforce::test::random_pose(chain, rng);
        const ftforce::JointVector g = ftforce::gravity_torque(chain, q);
        const double h = 1e-6;
        for (int i = 0; i < chain.dof(); ++i) {
          Eigen::VectorXd plus = q, minus = q;
          plus[i] += h;
          minus[i] -= h;
          const double numeric = (potential_energy(flange, tool, plus) - potential_energy(flange, tool, minus)) / (2 * h);
          ASSERT_NEAR(g[i], numeric, 1e-6 * (1.0 + std::abs(numeric)))
              << chain.name() << " joint " << i + 1 << ", q = " << q.transpose();
        }
        // The payload is really in it: removing it changes the torque by its own gradient.
        const ftforce::JointVector bare = ftforce::gravity_torque(flange, q);
        ASSERT_GT((g - bare).norm(), 0.0) << chain.name();
      }
    }
  }
}

// The bare arm's KDL chain (kdl_model.hpp), then the TCP and the payload as two fixed
// segments: the payload's inertia sits in the last segment's tip frame, the TCP.
KDL::Chain kdl_dynamics_chain(const Chain& flange, const Tool& tool) {
  KDL::Chain k = ftforce::test::kdl_chain(flange);
  k.addSegment(KDL::Segment(KDL::Joint(KDL::Joint::Fixed), to_kdl(tool.offset)));
  k.addSegment(KDL::Segment(KDL::Joint(KDL::Joint::Fixed), KDL::Frame::Identity(),
                            KDL::RigidBodyInertia(tool.mass, to_kdl(tool.com))));
  return k;
}

TEST(Tool, PayloadGravityTorqueEqualsKdlRecursiveNewtonEulerAtRest) {
  SCOPED_TRACE(ftforce::test::describe_seed(300));
  auto rng = ftforce::test::make_rng("Tool.PayloadKdlRne");
  for (const Chain& flange : robots_with_inertials()) {
    for (int c = 0; c < ftforce::test::cases(300); ++c) {
      const Tool tool = random_tool(rng);
      const Chain chain = flange.with_tool(tool);
      const KDL::Chain model = kdl_dynamics_chain(flange, tool);
      ASSERT_EQ(static_cast<int>(model.getNrOfJoints()), chain.dof());
      KDL::ChainIdSolver_RNE rne(model, to_kdl(chain.gravity()));
      const Eigen::VectorXd q = ftforce::test::random_pose(chain, rng);
      KDL::JntArray qk(model.getNrOfJoints()), zero(model.getNrOfJoints()), torque(model.getNrOfJoints());
      qk.data = q;
      const KDL::Wrenches no_wrench(model.getNrOfSegments(), KDL::Wrench::Zero());
      ASSERT_GE(rne.CartToJnt(qk, zero, zero, no_wrench, torque), 0);
      const ftforce::JointVector g = ftforce::gravity_torque(chain, q);
      ASSERT_LT((g - torque.data).cwiseAbs().maxCoeff(), 1e-9 * (1.0 + torque.data.cwiseAbs().maxCoeff()))
          << chain.name() << ", q = " << q.transpose() << "\nftforce " << g.transpose() << "\nKDL     "
          << torque.data.transpose();
    }
  }
}

// One expected error: the message names the robot and the field.
void expect_error(const std::function<void()>& f, const std::string& field) {
  try {
    f();
    FAIL() << "no error for " << field;
  } catch (const std::invalid_argument& error) {
    EXPECT_NE(std::string(error.what()).find(field), std::string::npos) << error.what();
  }
}

TEST(Tool, BadToolsAreErrorsNamingTheField) {
  const Chain panda = ftforce::robots::panda();
  Tool nan_offset;
  nan_offset.offset.translation().x() = NAN;
  expect_error([&] { (void)panda.with_tool(nan_offset); }, "tool offset");
  Tool scaled;
  scaled.offset.linear() *= 2.0;
  expect_error([&] { (void)panda.with_tool(scaled); }, "tool offset");
  for (const double mass : {-1.0, std::nan(""), std::numeric_limits<double>::infinity()}) {
    Tool bad;
    bad.mass = mass;
    expect_error([&] { (void)panda.with_tool(bad); }, "tool payload mass");
  }
  Tool bad_com;
  bad_com.mass = 1.0;
  bad_com.com.y() = INFINITY;
  expect_error([&] { (void)panda.with_tool(bad_com); }, "tool payload centre of mass");
  // iiwa14 has no link inertials: a payload would be left out with the arm's own weight.
  Tool heavy;
  heavy.mass = 2.0;
  expect_error([&] { (void)ftforce::robots::iiwa14().with_tool(heavy); }, "link inertials");
  // Mounting twice adds both: the TCP moves twice, both masses count.
  Tool a = heavy, b = heavy;
  a.offset = ftforce::xyz_rpy(Eigen::Vector3d(0, 0, 0.1), Eigen::Vector3d::Zero());
  b.offset = ftforce::xyz_rpy(Eigen::Vector3d(0.05, 0, 0), Eigen::Vector3d::Zero());
  const Chain twice = panda.with_tool(a).with_tool(b);
  EXPECT_NEAR(twice.joints().back().inertial->mass, panda.joints().back().inertial->mass + 4.0, 1e-12);
  EXPECT_LT((twice.tool().matrix() - (panda.tool() * a.offset * b.offset).matrix()).norm(), 1e-15);
}

}  // namespace
