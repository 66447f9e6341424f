// test_kinematics.cpp — forward kinematics, the geometric Jacobian and the gravity torque,
// each against a reference computed here independently of src/kinematics.cpp:
//   - link frames vs the DH matrices written out in closed form (both conventions);
//   - Jacobians vs central finite differences of forward kinematics (both frames);
//   - gravity torque vs central finite differences of the potential energy;
//   - the paper's Tables 2 and 6 (NOTES.md 2-3), the RTB Panda oracle (DH.md 6) and the
//     PUMA 560 gravity load at qz derived by hand.
// Random cases: tests/support/random.hpp (FTFORCE_SEED, FTFORCE_CASES).
#include "ftforce/chain.hpp"
#include "ftforce/kinematics.hpp"
#include "ftforce/robots.hpp"
#include "support/random.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <stdexcept>
#include <string>
#include <vector>

namespace {

using ftforce::Chain;
using ftforce::DhConvention;
using ftforce::DhRow;
using ftforce::Frame;
using ftforce::JointType;
using ftforce::Transform;
using ftforce::test::DhChainSample;

constexpr double kPi = std::numbers::pi;
constexpr double kDeg = kPi / 180.0;

// Central differences of forward kinematics use this step (rad or m). The truncation error
// is O(h^2) ~ 1e-12 and the rounding error O(eps / h) ~ 1e-10, far inside kFdTolerance.
constexpr double kFdStep = 1e-6;
constexpr double kFdTolerance = 1e-6;
// Number of random DH chains per convention in the property tests (each gets cases() poses).
constexpr int kRandomChains = 12;

// The DH link matrix in closed form, as the textbooks print it (not composed from
// elementary transforms, so it does not share code or structure with dh_joint).
// Standard (Paul):  Rz(theta) Tz(d) Tx(a) Rx(alpha).   Modified (Craig): Rx(alpha) Tx(a) Rz(theta) Tz(d).
Eigen::Matrix4d dh_matrix(DhConvention convention, double a, double alpha, double d, double theta) {
  const double ct = std::cos(theta), st = std::sin(theta);
  const double ca = std::cos(alpha), sa = std::sin(alpha);
  Eigen::Matrix4d m;
  if (convention == DhConvention::Standard) {
    m << ct, -st * ca, st * sa, a * ct,  //
        st, ct * ca, -ct * sa, a * st,   //
        0, sa, ca, d,                    //
        0, 0, 0, 1;
  } else {
    m << ct, -st, 0, a,                  //
        st * ca, ct * ca, -sa, -sa * d,  //
        st * sa, ct * sa, ca, ca * d,    //
        0, 0, 0, 1;
  }
  return m;
}

// A_i at joint value q: the variable enters theta (revolute) or d (prismatic), plus the offset.
Eigen::Matrix4d dh_link(DhConvention convention, const DhRow& row, double q) {
  if (row.type == JointType::Revolute) return dh_matrix(convention, row.a, row.alpha, row.d, q + row.offset);
  return dh_matrix(convention, row.a, row.alpha, q + row.offset, row.theta);
}

// vee of the skew-symmetric part of W (W = dR/dq R^T is skew for an exact derivative).
Eigen::Vector3d vee(const Eigen::Matrix3d& w) {
  return 0.5 * Eigen::Vector3d(w(2, 1) - w(1, 2), w(0, 2) - w(2, 0), w(1, 0) - w(0, 1));
}

// The geometric Jacobian by central differences of the tool pose:
// linear rows d(tool position)/dq, angular rows vee(dR/dq R^T), both in the base frame;
// Frame::Tool rotates both by R^T.
ftforce::Jacobian fd_jacobian(const Chain& chain, const Eigen::VectorXd& q, Frame frame) {
  const Transform pose = ftforce::tool_pose(chain, q);
  ftforce::Jacobian j(6, chain.dof());
  for (int i = 0; i < chain.dof(); ++i) {
    Eigen::VectorXd plus = q, minus = q;
    plus[i] += kFdStep;
    minus[i] -= kFdStep;
    const Transform tp = ftforce::tool_pose(chain, plus);
    const Transform tm = ftforce::tool_pose(chain, minus);
    const Eigen::Vector3d v = (tp.translation() - tm.translation()) / (2 * kFdStep);
    const Eigen::Matrix3d dr = (tp.linear() - tm.linear()) / (2 * kFdStep);
    const Eigen::Vector3d w = vee(dr * pose.linear().transpose());
    j.block<3, 1>(0, i) = v;
    j.block<3, 1>(3, i) = w;
  }
  if (frame == Frame::Tool) {
    const Eigen::Matrix3d rt = pose.linear().transpose();
    j.topRows<3>() = (rt * j.topRows<3>()).eval();
    j.bottomRows<3>() = (rt * j.bottomRows<3>()).eval();
  }
  return j;
}

// Potential energy V = -sum m_i g . c_i, c_i = link[i] * com_i (world), computed from the
// link frames only (the gravity code's accumulation is not reused).
double potential_energy(const Chain& chain, const Eigen::VectorXd& q) {
  ftforce::Kinematics fk;
  ftforce::forward_kinematics(chain, q, fk);
  double v = 0.0;
  for (int i = 0; i < chain.dof(); ++i) {
    const ftforce::Inertial& in = chain.joint(i).inertial.value();
    const Eigen::Vector3d c = fk.link[static_cast<std::size_t>(i)] * in.com;
    v -= in.mass * chain.gravity().dot(c);
  }
  return v;
}

Eigen::VectorXd fd_gravity(const Chain& chain, const Eigen::VectorXd& q) {
  Eigen::VectorXd g(chain.dof());
  for (int i = 0; i < chain.dof(); ++i) {
    Eigen::VectorXd plus = q, minus = q;
    plus[i] += kFdStep;
    minus[i] -= kFdStep;
    g[i] = (potential_energy(chain, plus) - potential_energy(chain, minus)) / (2 * kFdStep);
  }
  return g;
}

Eigen::VectorXd deg(std::initializer_list<double> degrees) {
  Eigen::VectorXd q(static_cast<Eigen::Index>(degrees.size()));
  Eigen::Index k = 0;
  for (const double d : degrees) q[k++] = d * kDeg;
  return q;
}

// Checks the Jacobian of `chain` against finite differences at `count` random poses.
void expect_jacobian_matches_fd(const Chain& chain, ftforce::test::Rng& rng, int count) {
  for (int c = 0; c < count; ++c) {
    const Eigen::VectorXd q = ftforce::test::random_pose(chain, rng);
    for (const Frame frame : {Frame::Base, Frame::Tool}) {
      const ftforce::Jacobian j = ftforce::jacobian(chain, q, frame);
      const ftforce::Jacobian ref = fd_jacobian(chain, q, frame);
      ASSERT_EQ(j.rows(), 6);
      ASSERT_EQ(j.cols(), chain.dof());
      const double err = (j - ref).cwiseAbs().maxCoeff();
      ASSERT_LT(err, kFdTolerance) << chain.name() << " frame " << ftforce::to_string(frame) << " case " << c
                                   << "\nq = " << q.transpose() << "\nJ =\n" << j << "\nfd =\n" << ref;
    }
  }
}

// --- forward kinematics ------------------------------------------------------------------

TEST(ForwardKinematics, LinkFramesAreProductsOfDhMatrices) {
  SCOPED_TRACE(ftforce::test::describe_seed());
  auto rng = ftforce::test::make_rng("ForwardKinematics.LinkFramesAreProductsOfDhMatrices");
  const int count = ftforce::test::cases();
  int prismatic = 0;
  for (const DhConvention convention : {DhConvention::Standard, DhConvention::Modified}) {
    for (int k = 0; k < kRandomChains; ++k) {
      const DhChainSample sample = ftforce::test::random_dh_chain(rng, convention);
      prismatic += ftforce::test::prismatic_count(sample.rows);
      for (int c = 0; c < count; ++c) {
        const Eigen::VectorXd q = ftforce::test::random_pose(sample.chain, rng);
        ftforce::Kinematics fk;
        ftforce::forward_kinematics(sample.chain, q, fk);
        ASSERT_EQ(fk.dof, sample.chain.dof());
        Eigen::Matrix4d product = sample.base.matrix();
        for (int i = 0; i < sample.chain.dof(); ++i) {
          product = product * dh_link(convention, sample.rows[static_cast<std::size_t>(i)], q[i]);
          const double err = (fk.link[static_cast<std::size_t>(i)].matrix() - product).cwiseAbs().maxCoeff();
          ASSERT_LT(err, 1e-12) << to_string(convention) << " chain " << k << " link " << i + 1
                                << " q = " << q.transpose();
        }
        const Eigen::Matrix4d tool = product * sample.tool.matrix();
        ASSERT_LT((fk.tool.matrix() - tool).cwiseAbs().maxCoeff(), 1e-12);
        ASSERT_LT((ftforce::tool_pose(sample.chain, q).matrix() - tool).cwiseAbs().maxCoeff(), 1e-12);
      }
    }
  }
  EXPECT_GT(prismatic, 0) << "the random chains must include prismatic joints";
}

// The motion frame of joint i has its z axis on the joint axis: in a DH chain that is z of
// frame i-1 (standard) or of frame i (modified), and the origin lies on that axis.
TEST(ForwardKinematics, MotionFramesLieOnTheJointAxes) {
  auto rng = ftforce::test::make_rng("ForwardKinematics.MotionFramesLieOnTheJointAxes");
  for (const DhConvention convention : {DhConvention::Standard, DhConvention::Modified}) {
    for (int k = 0; k < kRandomChains; ++k) {
      const DhChainSample sample = ftforce::test::random_dh_chain(rng, convention);
      const Eigen::VectorXd q = ftforce::test::random_pose(sample.chain, rng);
      ftforce::Kinematics fk;
      ftforce::forward_kinematics(sample.chain, q, fk);
      for (int i = 0; i < sample.chain.dof(); ++i) {
        const std::size_t u = static_cast<std::size_t>(i);
        const Transform axis_frame = convention == DhConvention::Modified ? fk.link[u]
                                     : i == 0                             ? sample.base
                                                                          : fk.link[u - 1];
        const Eigen::Vector3d z = axis_frame.linear().col(2);
        EXPECT_LT((fk.motion[u].linear().col(2) - z).norm(), 1e-12);
        // origin offset from the axis frame's origin is along z only
        const Eigen::Vector3d r = fk.motion[u].translation() - axis_frame.translation();
        EXPECT_LT((r - r.dot(z) * z).norm(), 1e-12);
      }
    }
  }
}

// --- Jacobian vs finite differences ------------------------------------------------------------

TEST(JacobianFiniteDifferences, EveryBuiltInRobotBothFrames) {
  SCOPED_TRACE(ftforce::test::describe_seed());
  const int count = ftforce::test::cases();
  ASSERT_EQ(ftforce::robots::names().size(), 5u);
  for (const std::string& name : ftforce::robots::names()) {
    auto rng = ftforce::test::make_rng("JacobianFiniteDifferences." + name);
    expect_jacobian_matches_fd(ftforce::robots::by_name(name), rng, count);
  }
}

TEST(JacobianFiniteDifferences, RandomStandardDhChainsWithPrismaticJoints) {
  SCOPED_TRACE(ftforce::test::describe_seed());
  auto rng = ftforce::test::make_rng("JacobianFiniteDifferences.RandomStandard");
  int prismatic = 0;
  for (int k = 0; k < kRandomChains; ++k) {
    const DhChainSample sample = ftforce::test::random_dh_chain(rng, DhConvention::Standard);
    prismatic += ftforce::test::prismatic_count(sample.rows);
    expect_jacobian_matches_fd(sample.chain, rng, ftforce::test::cases());
  }
  EXPECT_GT(prismatic, 0);
}

TEST(JacobianFiniteDifferences, RandomModifiedDhChainsWithPrismaticJoints) {
  SCOPED_TRACE(ftforce::test::describe_seed());
  auto rng = ftforce::test::make_rng("JacobianFiniteDifferences.RandomModified");
  int prismatic = 0;
  for (int k = 0; k < kRandomChains; ++k) {
    const DhChainSample sample = ftforce::test::random_dh_chain(rng, DhConvention::Modified);
    prismatic += ftforce::test::prismatic_count(sample.rows);
    expect_jacobian_matches_fd(sample.chain, rng, ftforce::test::cases());
  }
  EXPECT_GT(prismatic, 0);
}

// A chain of prismatic joints only: the angular rows must be exactly zero.
TEST(JacobianFiniteDifferences, AllPrismaticChainHasNoAngularPart) {
  auto rng = ftforce::test::make_rng("JacobianFiniteDifferences.AllPrismatic");
  ftforce::test::DhChainOptions options;
  options.prismatic_probability = 1.0;
  for (const DhConvention convention : {DhConvention::Standard, DhConvention::Modified}) {
    const DhChainSample sample = ftforce::test::random_dh_chain(rng, convention, options);
    ASSERT_EQ(ftforce::test::prismatic_count(sample.rows), sample.chain.dof());
    const Eigen::VectorXd q = ftforce::test::random_pose(sample.chain, rng);
    const ftforce::Jacobian j = ftforce::jacobian(sample.chain, q, Frame::Base);
    EXPECT_EQ(j.bottomRows<3>().cwiseAbs().maxCoeff(), 0.0);
    expect_jacobian_matches_fd(sample.chain, rng, 50);
  }
}

// The noexcept workspace API and the convenience form agree, and the tool-frame Jacobian is
// the base-frame one rotated by R^T (same reference point).
TEST(Jacobian, WorkspaceFormEqualsConvenienceForm) {
  auto rng = ftforce::test::make_rng("Jacobian.WorkspaceFormEqualsConvenienceForm");
  for (const std::string& name : ftforce::robots::names()) {
    const Chain chain = ftforce::robots::by_name(name);
    const Eigen::VectorXd q = ftforce::test::random_pose(chain, rng);
    ftforce::Kinematics fk;
    ftforce::forward_kinematics(chain, q, fk);
    ftforce::Jacobian jb, jt;
    ftforce::jacobian(chain, fk, Frame::Base, jb);
    ftforce::jacobian(chain, fk, Frame::Tool, jt);
    EXPECT_EQ(jb, ftforce::jacobian(chain, q, Frame::Base)) << name;
    EXPECT_EQ(jt, ftforce::jacobian(chain, q, Frame::Tool)) << name;
    const Eigen::Matrix3d r = fk.tool.linear();
    EXPECT_LT((r * jt.topRows<3>() - jb.topRows<3>()).cwiseAbs().maxCoeff(), 1e-12) << name;
    EXPECT_LT((r * jt.bottomRows<3>() - jb.bottomRows<3>()).cwiseAbs().maxCoeff(), 1e-12) << name;
    EXPECT_GT((jt - jb).cwiseAbs().maxCoeff(), 1e-3) << name << ": frames must differ at a random pose";
  }
}

// --- the paper (NOTES.md 2 and 3) ----------------------------------------------------------

// Table 2: planar3 at q = [25, 90, 80] deg, mF = [45, 70, 0] in the tool frame.
TEST(PaperKinematics, Planar3TorquesFromToolFrameJacobian) {
  const Chain chain = ftforce::robots::planar3();
  const Eigen::VectorXd q = deg({25, 90, 80});
  const Eigen::Vector3d force(45, 70, 0);
  const Eigen::Vector3d tau = ftforce::jacobian(chain, q, Frame::Tool).topRows<3>().transpose() * force;
  EXPECT_NEAR(tau[0], 13.0275, 1e-4);
  EXPECT_NEAR(tau[1], 43.5887, 1e-4);
  EXPECT_NEAR(tau[2], 21.0000, 1e-4);
  // The base-frame Jacobian gives the numbers NOTES.md calls wrong: the frame matters.
  const Eigen::Vector3d wrong = ftforce::jacobian(chain, q, Frame::Base).topRows<3>().transpose() * force;
  EXPECT_NEAR(wrong[0], -22.73, 5e-3);
  EXPECT_NEAR(wrong[1], -44.94, 5e-3);
  EXPECT_NEAR(wrong[2], -16.79, 5e-3);
}

// Table 6: puma560 at q = [25, 60, 10, 0, 0, 0] deg, joints 1-3, force rows, mF = [45, 70, 5].
TEST(PaperKinematics, Puma560ArmJointTorquesFromToolFrameJacobian) {
  const Chain chain = ftforce::robots::puma560();
  const Eigen::VectorXd q = deg({25, 60, 10, 0, 0, 0});
  const ftforce::Jacobian j = ftforce::jacobian(chain, q, Frame::Tool);
  const Eigen::Vector3d tau = j.topLeftCorner<3, 3>().transpose() * Eigen::Vector3d(45, 70, 5);
  EXPECT_NEAR(tau[0], -11.1997, 1e-4);
  EXPECT_NEAR(tau[1], -13.8291, 1e-4);
  EXPECT_NEAR(tau[2], -19.3295, 1e-4);
}

// RTB's own oracle (DH.md 6, test_DHRobot.py::test_fkine_panda): Franka MDH to the flange
// times the hand TCP transl(0, 0, 0.103) Rz(-pi/4), at q = [1..7] rad.
TEST(PaperKinematics, PandaWithHandTcpMatchesRoboticsToolboxOracle) {
  const Chain flange = ftforce::robots::panda();
  const Transform tcp = Transform(Eigen::Translation3d(0, 0, 0.103)) *
                        Transform(Eigen::AngleAxisd(-kPi / 4, Eigen::Vector3d::UnitZ()));
  const Chain chain = flange.with_tool(flange.tool() * tcp);
  Eigen::VectorXd q(7);
  q << 1, 2, 3, 4, 5, 6, 7;
  const Transform pose = ftforce::tool_pose(chain, q);
  const Eigen::Vector3d position(0.1372, 0.3246, 0.4436);
  Eigen::Matrix3d rotation;
  rotation << -0.8583, 0.1178, 0.4994,  //
      0.1980, 0.9739, 0.1106,           //
      -0.4734, 0.1938, -0.8593;
  EXPECT_LT((pose.translation() - position).cwiseAbs().maxCoeff(), 1e-4) << pose.translation().transpose();
  EXPECT_LT((pose.linear() - rotation).cwiseAbs().maxCoeff(), 1e-4) << "\n" << pose.linear();
}

// --- gravity torque ---------------------------------------------------------------------------

void expect_gravity_matches_energy_gradient(const Chain& chain, ftforce::test::Rng& rng, int count) {
  ASSERT_TRUE(chain.has_inertials()) << chain.name();
  for (int c = 0; c < count; ++c) {
    const Eigen::VectorXd q = ftforce::test::random_pose(chain, rng);
    const ftforce::JointVector g = ftforce::gravity_torque(chain, q);
    const Eigen::VectorXd ref = fd_gravity(chain, q);
    ASSERT_EQ(g.size(), chain.dof());
    ASSERT_LT((g - ref).cwiseAbs().maxCoeff(), 1e-6)
        << chain.name() << " case " << c << "\nq = " << q.transpose() << "\nG  = " << g.transpose()
        << "\nfd = " << ref.transpose();
  }
}

TEST(GravityTorque, EqualsPotentialEnergyGradientForRobotsWithInertials) {
  SCOPED_TRACE(ftforce::test::describe_seed());
  for (const char* name : {"puma560", "ur5e", "panda"}) {
    auto rng = ftforce::test::make_rng(std::string("GravityTorque.") + name);
    expect_gravity_matches_energy_gradient(ftforce::robots::by_name(name), rng, ftforce::test::cases());
  }
}

// Any base placement and any gravity direction: the gradient identity does not care.
TEST(GravityTorque, EqualsPotentialEnergyGradientWithMovedBaseAndTiltedGravity) {
  auto rng = ftforce::test::make_rng("GravityTorque.MovedBase");
  for (const char* name : {"puma560", "ur5e", "panda"}) {
    const Eigen::Vector3d gravity = ftforce::test::random_transform(rng).linear() * Eigen::Vector3d(0, 0, -9.81);
    const Chain chain = ftforce::robots::by_name(name)
                            .with_base(ftforce::test::random_transform(rng))
                            .with_gravity(gravity);
    expect_gravity_matches_energy_gradient(chain, rng, 200);
  }
}

// Random DH chains (prismatic joints included) with random link masses and centres of mass.
TEST(GravityTorque, EqualsPotentialEnergyGradientForRandomChainsWithPrismaticJoints) {
  SCOPED_TRACE(ftforce::test::describe_seed());
  auto rng = ftforce::test::make_rng("GravityTorque.RandomChains");
  int prismatic = 0;
  for (const DhConvention convention : {DhConvention::Standard, DhConvention::Modified}) {
    for (int k = 0; k < kRandomChains; ++k) {
      const DhChainSample sample = ftforce::test::random_dh_chain(rng, convention);
      prismatic += ftforce::test::prismatic_count(sample.rows);
      std::vector<ftforce::Joint> joints = sample.chain.joints();
      for (ftforce::Joint& joint : joints) {
        ftforce::Inertial in;
        in.mass = ftforce::test::detail::uniform(rng, 0.0, 10.0);
        in.com = ftforce::test::random_transform(rng, 0.3).translation();
        joint.inertial = in;
      }
      const Chain chain(sample.chain.name(), joints, sample.base, sample.tool);
      expect_gravity_matches_energy_gradient(chain, rng, ftforce::test::cases(200));
    }
  }
  EXPECT_GT(prismatic, 0);
}

// PUMA 560 at qz = 0, derived by hand from the DH table and Armstrong's masses (standard DH,
// gravity -z): frame 1 turns z onto -y, so joints 2 and 3 turn about -y through the points
// (0,0,0) and (a2,0,0); lifting a mass m at world x by a positive rotation raises it at the
// rate x, so G2 = g sum_{k>=2} m_k x_k and G3 = g sum_{k>=3} m_k (x_k - a2), where the world x
// of the centres of mass are link 2: a2 + r2x, link 3: a2 + a3 + r3x, links 4-6: a2 + a3.
// The other axes are vertical or see no lever arm, so G1 = G4 = G5 = G6 = 0. This is the
// motor torque that holds the arm (Corke's gravload(qz) = [0 37.4837 0.2489 0 0 0]).
TEST(GravityTorque, Puma560AtZeroPoseMatchesHandDerivation) {
  const double g = 9.81, a2 = 0.4318, a3 = 0.0203;
  const double m2 = 17.4, m3 = 4.8, m456 = 0.82 + 0.34 + 0.09;
  const double x2 = a2 - 0.3638, x3 = a2 + a3 - 0.0203, x456 = a2 + a3;
  const double g2 = g * (m2 * x2 + m3 * x3 + m456 * x456);
  const double g3 = g * (m3 * (x3 - a2) + m456 * (x456 - a2));
  const ftforce::JointVector tau = ftforce::gravity_torque(ftforce::robots::puma560(), Eigen::VectorXd::Zero(6));
  ASSERT_EQ(tau.size(), 6);
  EXPECT_NEAR(tau[0], 0.0, 1e-12);
  EXPECT_NEAR(tau[1], g2, 1e-12);
  EXPECT_NEAR(tau[2], g3, 1e-12);
  EXPECT_NEAR(tau[3], 0.0, 1e-12);
  EXPECT_NEAR(tau[4], 0.0, 1e-12);
  EXPECT_NEAR(tau[5], 0.0, 1e-12);
  EXPECT_NEAR(tau[1], 37.4837, 1e-4);  // positive: the motor pushes the arm up
  EXPECT_NEAR(tau[2], 0.2489, 1e-4);
}

TEST(GravityTorque, ModelsWithoutInertialsThrow) {
  for (const char* name : {"planar3", "iiwa14"}) {
    const Chain chain = ftforce::robots::by_name(name);
    EXPECT_FALSE(chain.has_inertials()) << name;
    const Eigen::VectorXd q = Eigen::VectorXd::Zero(chain.dof());
    try {
      (void)ftforce::gravity_torque(chain, q);
      ADD_FAILURE() << name << ": gravity_torque did not throw";
    } catch (const std::invalid_argument& e) {
      EXPECT_NE(std::string(e.what()).find(name), std::string::npos) << e.what();
      EXPECT_NE(std::string(e.what()).find("inertial"), std::string::npos) << e.what();
    }
  }
  for (const char* name : {"puma560", "ur5e", "panda"}) {
    EXPECT_TRUE(ftforce::robots::by_name(name).has_inertials()) << name;
  }
}

}  // namespace
