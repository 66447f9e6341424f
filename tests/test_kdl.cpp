// test_kdl.cpp — kinematics against Orocos KDL, an independent implementation.
// The KDL chains are built here from DH tables typed in from docs/robots.md (not
// from ftforce's Joint placements), so this also checks the numbers in src/robots.cpp:
//   standard DH: one segment per joint, Joint(RotZ|TransZ) then
//                KDL::Frame::DH(a, alpha, d, offset) (revolute: Rz(q) Rz(offset) Tz(d) Tx(a) Rx(alpha))
//                or DH(a, alpha, offset, theta) (prismatic: Tz(q) Rz(theta) Tz(offset) ... , Tz and Rz commute);
//   modified DH: a fixed segment KDL::Frame::DH_Craig1989(a, alpha, 0, 0), then the joint
//                segment with DH_Craig1989(0, 0, d, offset) (revolute) or (0, 0, offset, theta) (prismatic);
//   base and tool: fixed segments.
// The offsets go into the segment frames, not into KDL::Joint's `offset` argument: KDL's
// Segment constructor stores f_tip as joint.pose(0)^-1 * f_tip, so a KDL joint offset only
// re-labels the zero of q and never moves the tip (checked with KDL 1.5.1).
// Tool pose, link frames and the Jacobian (both frames) must agree to 1e-12.
#include "ftforce/chain.hpp"
#include "ftforce/kinematics.hpp"
#include "ftforce/robots.hpp"
#include "support/random.hpp"

#include <gtest/gtest.h>
#include <kdl/chain.hpp>
#include <kdl/chainfksolverpos_recursive.hpp>
#include <kdl/chainjnttojacsolver.hpp>
#include <kdl/frames.hpp>
#include <kdl/jacobian.hpp>
#include <kdl/jntarray.hpp>

#include <algorithm>
#include <cmath>
#include <numbers>
#include <string>
#include <vector>

namespace {

using ftforce::Chain;
using ftforce::DhConvention;
using ftforce::DhRow;
using ftforce::Frame;
using ftforce::JointType;
using ftforce::Transform;

constexpr double kPi = std::numbers::pi;
constexpr double kTolerance = 1e-12;

// A DH table as published, and what it is expected to equal among the built-in robots.
struct Table {
  std::string robot;
  DhConvention convention;
  std::vector<DhRow> rows;
  KDL::Frame tool = KDL::Frame::Identity();
};

DhRow revolute(double a, double alpha, double d) { return DhRow{JointType::Revolute, a, alpha, d, 0.0, 0.0}; }

// DH.md sections 1, 3, 4, 5 and the paper's Table 1; rows as (a, alpha, d).
std::vector<Table> published_tables() {
  const double h = kPi / 2;
  return {
      {"planar3", DhConvention::Standard,
       {revolute(0.5, 0, 0.05), revolute(0.4, 0, 0.05), revolute(0.3, 0, 0.05)}},
      {"puma560", DhConvention::Standard,
       {revolute(0, h, 0), revolute(0.4318, 0, 0), revolute(0.0203, -h, 0.15005), revolute(0, h, 0.4318),
        revolute(0, -h, 0), revolute(0, 0, 0)}},
      {"ur5e", DhConvention::Standard,
       {revolute(0, h, 0.1625), revolute(-0.425, 0, 0), revolute(-0.3922, 0, 0), revolute(0, h, 0.1333),
        revolute(0, -h, 0.0997), revolute(0, 0, 0.0996)}},
      {"panda", DhConvention::Modified,
       {revolute(0, 0, 0.333), revolute(0, -h, 0), revolute(0, h, 0.316), revolute(0.0825, h, 0),
        revolute(-0.0825, -h, 0.384), revolute(0, h, 0), revolute(0.088, h, 0)},
       KDL::Frame::DH_Craig1989(0, 0, 0.107, 0)},  // the flange row
      {"iiwa14", DhConvention::Modified,
       {revolute(0, 0, 0.36), revolute(0, -h, 0), revolute(0, h, 0.42), revolute(0, h, 0), revolute(0, -h, 0.4),
        revolute(0, -h, 0), revolute(0, h, 0.126)}},
  };
}

KDL::Frame to_kdl(const Transform& t) {
  const Eigen::Matrix3d& r = t.linear();
  return KDL::Frame(KDL::Rotation(r(0, 0), r(0, 1), r(0, 2), r(1, 0), r(1, 1), r(1, 2), r(2, 0), r(2, 1), r(2, 2)),
                    KDL::Vector(t.translation().x(), t.translation().y(), t.translation().z()));
}

// A KDL chain and, for each joint, the number of segments up to its DH link frame.
struct KdlModel {
  KDL::Chain chain;
  std::vector<int> link_segments;
};

KdlModel build_kdl(DhConvention convention, const std::vector<DhRow>& rows, const KDL::Frame& base,
                   const KDL::Frame& tool) {
  KdlModel model;
  model.chain.addSegment(KDL::Segment(KDL::Joint(KDL::Joint::Fixed), base));
  for (const DhRow& row : rows) {
    const bool rev = row.type == JointType::Revolute;
    const KDL::Joint joint(rev ? KDL::Joint::RotZ : KDL::Joint::TransZ);
    if (convention == DhConvention::Standard) {
      model.chain.addSegment(KDL::Segment(joint, rev ? KDL::Frame::DH(row.a, row.alpha, row.d, row.offset)
                                                     : KDL::Frame::DH(row.a, row.alpha, row.offset, row.theta)));
    } else {
      model.chain.addSegment(KDL::Segment(KDL::Joint(KDL::Joint::Fixed),
                                          KDL::Frame::DH_Craig1989(row.a, row.alpha, 0.0, 0.0)));
      model.chain.addSegment(KDL::Segment(joint, rev ? KDL::Frame::DH_Craig1989(0.0, 0.0, row.d, row.offset)
                                                     : KDL::Frame::DH_Craig1989(0.0, 0.0, row.offset, row.theta)));
    }
    model.link_segments.push_back(static_cast<int>(model.chain.getNrOfSegments()));
  }
  model.chain.addSegment(KDL::Segment(KDL::Joint(KDL::Joint::Fixed), tool));
  return model;
}

double frame_error(const KDL::Frame& k, const Transform& t) {
  double err = 0.0;
  for (int r = 0; r < 3; ++r) {
    err = std::max(err, std::abs(k.p(r) - t.translation()[r]));
    for (int c = 0; c < 3; ++c) err = std::max(err, std::abs(k.M(r, c) - t.linear()(r, c)));
  }
  return err;
}

// Tool pose, link frames and both Jacobians of `chain` against `model` at `count` random poses.
void expect_matches_kdl(const Chain& chain, const KdlModel& model, ftforce::test::Rng& rng, int count) {
  ASSERT_EQ(static_cast<int>(model.chain.getNrOfJoints()), chain.dof()) << chain.name();
  KDL::ChainFkSolverPos_recursive fk_solver(model.chain);
  KDL::ChainJntToJacSolver jac_solver(model.chain);
  KDL::JntArray qk(model.chain.getNrOfJoints());
  KDL::Jacobian jk(model.chain.getNrOfJoints());
  for (int c = 0; c < count; ++c) {
    const Eigen::VectorXd q = ftforce::test::random_pose(chain, rng);
    qk.data = q;
    KDL::Frame tool;
    ASSERT_GE(fk_solver.JntToCart(qk, tool), 0);
    ftforce::Kinematics fk;
    ftforce::forward_kinematics(chain, q, fk);
    ASSERT_LT(frame_error(tool, fk.tool), kTolerance) << chain.name() << " tool pose, q = " << q.transpose();
    ASSERT_LT(frame_error(tool, ftforce::tool_pose(chain, q)), kTolerance) << chain.name();
    for (int i = 0; i < chain.dof(); ++i) {
      KDL::Frame link;
      ASSERT_GE(fk_solver.JntToCart(qk, link, model.link_segments[static_cast<std::size_t>(i)]), 0);
      ASSERT_LT(frame_error(link, fk.link[static_cast<std::size_t>(i)]), kTolerance)
          << chain.name() << " link " << i + 1 << ", q = " << q.transpose();
    }

    ASSERT_GE(jac_solver.JntToJac(qk, jk), 0);
    const ftforce::Jacobian jb = ftforce::jacobian(chain, q, Frame::Base);
    ASSERT_LT((jb - jk.data).cwiseAbs().maxCoeff(), kTolerance)
        << chain.name() << " base Jacobian, q = " << q.transpose() << "\nftforce\n" << jb << "\nKDL\n" << jk.data;
    // Tool frame: same reference point (the tool origin), components in the tool axes.
    jk.changeBase(tool.M.Inverse());
    const ftforce::Jacobian jt = ftforce::jacobian(chain, q, Frame::Tool);
    ASSERT_LT((jt - jk.data).cwiseAbs().maxCoeff(), kTolerance)
        << chain.name() << " tool Jacobian, q = " << q.transpose() << "\nftforce\n" << jt << "\nKDL\n" << jk.data;
  }
}

TEST(KdlOracle, EveryBuiltInRobotMatchesItsPublishedTable) {
  SCOPED_TRACE(ftforce::test::describe_seed());
  const std::vector<Table> tables = published_tables();
  // Every built-in robot has a table here.
  ASSERT_EQ(tables.size(), ftforce::robots::names().size());
  for (const Table& table : tables) {
    const Chain chain = ftforce::robots::by_name(table.robot);
    ASSERT_EQ(chain.dof(), static_cast<int>(table.rows.size())) << table.robot;
    auto rng = ftforce::test::make_rng("KdlOracle." + table.robot);
    expect_matches_kdl(chain, build_kdl(table.convention, table.rows, KDL::Frame::Identity(), table.tool), rng,
                       ftforce::test::cases());
  }
}

// Random tables, both conventions, prismatic joints, offsets, random base and tool.
TEST(KdlOracle, RandomDhChainsBothConventions) {
  SCOPED_TRACE(ftforce::test::describe_seed());
  auto rng = ftforce::test::make_rng("KdlOracle.RandomDhChains");
  int prismatic = 0;
  for (const DhConvention convention : {DhConvention::Standard, DhConvention::Modified}) {
    for (int k = 0; k < 12; ++k) {
      const ftforce::test::DhChainSample sample = ftforce::test::random_dh_chain(rng, convention);
      prismatic += ftforce::test::prismatic_count(sample.rows);
      const KdlModel model = build_kdl(convention, sample.rows, to_kdl(sample.base), to_kdl(sample.tool));
      expect_matches_kdl(sample.chain, model, rng, ftforce::test::cases(200));
    }
  }
  EXPECT_GT(prismatic, 0);
}

// A tool transform added with with_tool (as a TCP) is a fixed segment after the flange.
TEST(KdlOracle, PandaWithHandTcp) {
  const Table table = published_tables()[3];
  ASSERT_EQ(table.robot, "panda");
  const Transform tcp = Transform(Eigen::Translation3d(0, 0, 0.103)) *
                        Transform(Eigen::AngleAxisd(-kPi / 4, Eigen::Vector3d::UnitZ()));
  const Chain flange = ftforce::robots::panda();
  const Chain chain = flange.with_tool(flange.tool() * tcp);
  auto rng = ftforce::test::make_rng("KdlOracle.PandaWithHandTcp");
  expect_matches_kdl(chain, build_kdl(table.convention, table.rows, KDL::Frame::Identity(), table.tool * to_kdl(tcp)),
                     rng, 200);
}

}  // namespace
