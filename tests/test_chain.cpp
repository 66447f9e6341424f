// test_chain.cpp — building and validating the robot model (chain.hpp, robots.hpp).
// Every bad input must throw std::invalid_argument whose message names the field; each
// case starts from a chain that is checked to build, so a throw is caused by the one change.
#include "ftforce/chain.hpp"
#include "ftforce/kinematics.hpp"
#include "ftforce/robots.hpp"
#include "support/random.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <functional>
#include <iterator>
#include <limits>
#include <numbers>
#include <regex>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

namespace {

using ftforce::Chain;
using ftforce::DhConvention;
using ftforce::DhRow;
using ftforce::Joint;
using ftforce::JointType;
using ftforce::Transform;

constexpr double kPi = std::numbers::pi;
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
constexpr double kInf = std::numeric_limits<double>::infinity();

// Runs `build`, expects std::invalid_argument, and that its message contains every one of
// `fragments`.
void expect_invalid(const std::function<void()>& build, const std::vector<std::string>& fragments,
                    const std::string& label) {
  try {
    build();
    ADD_FAILURE() << label << ": no exception";
  } catch (const std::invalid_argument& e) {
    const std::string message = e.what();
    for (const std::string& fragment : fragments) {
      EXPECT_NE(message.find(fragment), std::string::npos)
          << label << ": message '" << message << "' does not name '" << fragment << "'";
    }
  } catch (const std::exception& e) {
    ADD_FAILURE() << label << ": wrong exception type: " << e.what();
  }
}

// Three valid joints with limits and inertials.
std::vector<Joint> valid_joints() {
  std::vector<Joint> joints;
  for (int i = 0; i < 3; ++i) {
    DhRow row;
    row.a = 0.3;
    row.alpha = kPi / 2;
    row.d = 0.1;
    Joint joint = ftforce::dh_joint(DhConvention::Standard, row, "j" + std::to_string(i + 1));
    joint.q_min = -1.0;
    joint.q_max = 1.0;
    joint.torque_min = -10.0;
    joint.torque_max = 10.0;
    ftforce::Inertial in;
    in.mass = 1.0;
    in.com = Eigen::Vector3d(0.1, 0.0, 0.0);
    in.inertia = Eigen::Matrix3d::Identity() * 0.01;
    joint.inertial = in;
    joints.push_back(joint);
  }
  return joints;
}

Chain build(const std::vector<Joint>& joints) { return Chain("test", joints); }

// A transform whose rotation part is not a rotation.
Transform scaled(double factor) {
  Transform t = Transform::Identity();
  t.linear() *= factor;
  return t;
}

Transform sheared() {
  Transform t = Transform::Identity();
  t.linear()(0, 1) = 0.2;
  return t;
}

Transform mirrored() {
  Transform t = Transform::Identity();
  t.linear()(2, 2) = -1.0;  // orthonormal, det -1
  return t;
}

Transform with_nan() {
  Transform t = Transform::Identity();
  t.translation().x() = kNaN;
  return t;
}

TEST(ChainValidation, ValidChainBuilds) {
  const Chain chain = build(valid_joints());
  EXPECT_EQ(chain.dof(), 3);
  EXPECT_EQ(chain.name(), "test");
  EXPECT_TRUE(chain.has_inertials());
  EXPECT_TRUE(chain.has_torque_limits());
  EXPECT_EQ(chain.joint_index("j2"), 1);
  EXPECT_EQ(chain.joint_index("nope"), -1);
  EXPECT_EQ(chain.gravity(), Eigen::Vector3d(0, 0, -9.81));
}

TEST(ChainValidation, EmptyJointsThrow) {
  expect_invalid([] { (void)Chain("test", {}); }, {"joints", "empty"}, "no joints");
  expect_invalid([] { (void)ftforce::dh::standard("test", {}); }, {"joints"}, "empty DH table");
}

TEST(ChainValidation, MoreThanSevenJointsThrow) {
  const auto named = [](const std::string& name) {
    Joint joint;
    joint.name = name;
    return joint;
  };
  std::vector<Joint> joints;
  for (int i = 0; i < ftforce::kMaxDof; ++i) joints.push_back(named("j" + std::to_string(i)));
  EXPECT_NO_THROW((void)build(joints));  // exactly kMaxDof is fine
  joints.push_back(named("extra"));
  expect_invalid([&] { (void)build(joints); }, {"joints", "8", "7"}, "8 joints");
  expect_invalid([] { (void)ftforce::dh::modified("test", std::vector<DhRow>(8)); }, {"joints", "8"},
                 "8 DH rows");
}

TEST(ChainValidation, NonFiniteDhValueThrowsNamingTheRow) {
  const std::vector<DhRow> good(3);
  EXPECT_NO_THROW((void)ftforce::dh::standard("test", good));
  for (const DhConvention convention : {DhConvention::Standard, DhConvention::Modified}) {
    for (double DhRow::*field : {&DhRow::a, &DhRow::alpha, &DhRow::d, &DhRow::theta, &DhRow::offset}) {
      for (const double bad : {kNaN, kInf}) {
        std::vector<DhRow> rows = good;
        rows[1].*field = bad;
        expect_invalid(
            [&] {
              (void)(convention == DhConvention::Standard ? ftforce::dh::standard("test", rows)
                                                          : ftforce::dh::modified("test", rows));
            },
            {"test", "DH row 2", "finite"}, std::string("DH field, ") + to_string(convention));
      }
    }
  }
}

TEST(ChainValidation, NonRigidToolOrBaseThrows) {
  const std::vector<Joint> joints = valid_joints();
  for (const Transform& bad : {scaled(2.0), scaled(0.999), sheared(), mirrored(), with_nan()}) {
    expect_invalid([&] { (void)Chain("test", joints, Transform::Identity(), bad); }, {"tool", "rigid"}, "tool");
    expect_invalid([&] { (void)Chain("test", joints, bad); }, {"base", "rigid"}, "base");
    expect_invalid([&] { (void)build(joints).with_tool(bad); }, {"tool"}, "with_tool");
    expect_invalid([&] { (void)build(joints).with_base(bad); }, {"base"}, "with_base");
    std::vector<Joint> bad_joint = joints;
    bad_joint[2].after = bad;
    expect_invalid([&] { (void)build(bad_joint); }, {"joint 3", "placement"}, "joint placement");
  }
  // A rigid transform (rotation + translation) is accepted.
  Transform rigid = Transform(Eigen::AngleAxisd(0.7, Eigen::Vector3d(1, 2, 3).normalized()));
  rigid.translation() << 0.1, -0.2, 0.3;
  EXPECT_NO_THROW((void)Chain("test", joints, rigid, rigid));
  expect_invalid([&] { (void)build(joints).with_gravity(Eigen::Vector3d(0, kNaN, 0)); }, {"gravity"},
                 "gravity");
}

TEST(ChainValidation, PositionLimitsMustBeAnInterval) {
  std::vector<Joint> joints = valid_joints();
  joints[1].q_min = 0.5;
  joints[1].q_max = 0.5;  // a single point is an interval
  EXPECT_NO_THROW((void)build(joints));
  joints[1].q_min = 0.6;
  expect_invalid([&] { (void)build(joints); }, {"joint 2", "position limits"}, "q_min > q_max");
  joints[1].q_min = kNaN;
  expect_invalid([&] { (void)build(joints); }, {"joint 2", "position limits"}, "q_min NaN");
}

TEST(ChainValidation, TorqueLimitsMustBeAnInterval) {
  std::vector<Joint> joints = valid_joints();
  joints[0].torque_min = 5.0;
  joints[0].torque_max = 4.0;
  expect_invalid([&] { (void)build(joints); }, {"joint 1", "torque limits"}, "torque_min > torque_max");
  joints[0].torque_max = kNaN;
  expect_invalid([&] { (void)build(joints); }, {"joint 1", "torque limits"}, "torque NaN");
}

TEST(ChainValidation, InertialMustBePhysical) {
  std::vector<Joint> joints = valid_joints();
  joints[2].inertial->mass = 0.0;  // massless links are allowed (PUMA link 1)
  EXPECT_NO_THROW((void)build(joints));
  joints[2].inertial->mass = -0.1;
  expect_invalid([&] { (void)build(joints); }, {"joint 3", "mass"}, "negative mass");
  joints[2].inertial->mass = kNaN;
  expect_invalid([&] { (void)build(joints); }, {"joint 3", "mass"}, "NaN mass");
  joints = valid_joints();
  joints[0].inertial->com.y() = kInf;
  expect_invalid([&] { (void)build(joints); }, {"joint 1", "centre of mass"}, "com");
  joints = valid_joints();
  joints[0].inertial->inertia(1, 1) = kNaN;
  expect_invalid([&] { (void)build(joints); }, {"joint 1", "inertia"}, "inertia");
}

TEST(ChainValidation, DuplicateJointNamesThrow) {
  std::vector<Joint> joints = valid_joints();
  joints[2].name = "j1";
  expect_invalid([&] { (void)build(joints); }, {"joint 3", "name", "'j1'"}, "duplicate name");
  // Unnamed joints get distinct default names.
  const Chain chain = ftforce::dh::standard("test", std::vector<DhRow>(3));
  EXPECT_EQ(chain.joint(0).name, "joint1");
  EXPECT_EQ(chain.joint(2).name, "joint3");
}

TEST(ChainValidation, OffsetMustBeFinite) {
  std::vector<Joint> joints = valid_joints();
  joints[1].offset = kInf;
  expect_invalid([&] { (void)build(joints); }, {"joint 2", "offset"}, "offset");
}

TEST(ChainValidation, ConvenienceFunctionsCheckQ) {
  const Chain chain = ftforce::robots::puma560();
  const Eigen::VectorXd good = Eigen::VectorXd::Zero(6);
  EXPECT_NO_THROW((void)ftforce::tool_pose(chain, good));
  for (const Eigen::Index n : {0, 5, 7}) {
    const Eigen::VectorXd q = Eigen::VectorXd::Zero(n);
    const std::vector<std::string> fragments = {"q has " + std::to_string(n) + " values", "puma560", "6 joints"};
    expect_invalid([&] { (void)ftforce::tool_pose(chain, q); }, fragments, "tool_pose size");
    expect_invalid([&] { (void)ftforce::jacobian(chain, q, ftforce::Frame::Tool); }, fragments, "jacobian size");
    expect_invalid([&] { (void)ftforce::gravity_torque(chain, q); }, fragments, "gravity size");
  }
  for (const double bad : {kNaN, kInf, -kInf}) {
    Eigen::VectorXd q = good;
    q[3] = bad;
    expect_invalid([&] { (void)ftforce::tool_pose(chain, q); }, {"q", "finite"}, "tool_pose NaN");
    expect_invalid([&] { (void)ftforce::jacobian(chain, q, ftforce::Frame::Base); }, {"q", "finite"},
                   "jacobian NaN");
    expect_invalid([&] { (void)ftforce::gravity_torque(chain, q); }, {"q", "finite"}, "gravity NaN");
  }
}

// --- DH conventions -------------------------------------------------------------------------

Transform rz(double angle) { return Transform(Eigen::AngleAxisd(angle, Eigen::Vector3d::UnitZ())); }
Transform rx(double angle) { return Transform(Eigen::AngleAxisd(angle, Eigen::Vector3d::UnitX())); }
Transform tz(double d) { return Transform(Eigen::Translation3d(0, 0, d)); }
Transform tx(double a) { return Transform(Eigen::Translation3d(a, 0, 0)); }

double max_abs_diff(const Transform& x, const Transform& y) { return (x.matrix() - y.matrix()).cwiseAbs().maxCoeff(); }

// One DH row with every field random and nonzero in general (type set by the caller).
DhRow random_row(ftforce::test::Rng& rng) {
  DhRow row;
  row.a = ftforce::test::detail::uniform(rng, -1, 1);
  row.alpha = ftforce::test::detail::uniform(rng, -kPi, kPi);
  row.d = ftforce::test::detail::uniform(rng, -1, 1);
  row.theta = ftforce::test::detail::uniform(rng, -kPi, kPi);
  row.offset = ftforce::test::detail::uniform(rng, -1, 1);
  return row;
}

TEST(DhConventions, OneJointStandardIsRzTzTxRx) {
  auto rng = ftforce::test::make_rng("DhConventions.OneJointStandard");
  for (int c = 0; c < 200; ++c) {
    DhRow row = random_row(rng);
    const double q = ftforce::test::detail::uniform(rng, -kPi, kPi);
    Eigen::VectorXd qv(1);
    qv << q;

    row.type = JointType::Revolute;  // theta = q + offset, the row's theta is unused
    const Transform revolute = rz(q + row.offset) * tz(row.d) * tx(row.a) * rx(row.alpha);
    EXPECT_LT(max_abs_diff(ftforce::tool_pose(ftforce::dh::standard("one", {row}), qv), revolute), 1e-14);

    row.type = JointType::Prismatic;  // d = q + offset, the row's d is unused
    const Transform prismatic = rz(row.theta) * tz(q + row.offset) * tx(row.a) * rx(row.alpha);
    EXPECT_LT(max_abs_diff(ftforce::tool_pose(ftforce::dh::standard("one", {row}), qv), prismatic), 1e-14);
  }
}

TEST(DhConventions, OneJointModifiedIsRxTxRzTz) {
  auto rng = ftforce::test::make_rng("DhConventions.OneJointModified");
  for (int c = 0; c < 200; ++c) {
    DhRow row = random_row(rng);
    const double q = ftforce::test::detail::uniform(rng, -kPi, kPi);
    Eigen::VectorXd qv(1);
    qv << q;

    row.type = JointType::Revolute;
    const Transform revolute = rx(row.alpha) * tx(row.a) * rz(q + row.offset) * tz(row.d);
    EXPECT_LT(max_abs_diff(ftforce::tool_pose(ftforce::dh::modified("one", {row}), qv), revolute), 1e-14);

    row.type = JointType::Prismatic;
    const Transform prismatic = rx(row.alpha) * tx(row.a) * rz(row.theta) * tz(q + row.offset);
    EXPECT_LT(max_abs_diff(ftforce::tool_pose(ftforce::dh::modified("one", {row}), qv), prismatic), 1e-14);
  }
}

TEST(DhConventions, BaseAndToolWrapTheTable) {
  DhRow row;
  row.a = 0.4;
  row.alpha = 0.3;
  row.d = 0.2;
  Transform base = rz(0.5) * tx(1.0);
  Transform tool = rx(-0.2) * tz(0.1);
  Eigen::VectorXd q(1);
  q << 0.9;
  const Transform expected = base * rz(0.9) * tz(0.2) * tx(0.4) * rx(0.3) * tool;
  EXPECT_LT(max_abs_diff(ftforce::tool_pose(ftforce::dh::standard("one", {row}, base, tool), q), expected), 1e-14);
}

TEST(DhConventions, StandardAndModifiedReadTheSameNumbersDifferently) {
  // The same rows (all fields nonzero) under the two conventions are different robots.
  std::vector<DhRow> rows(3);
  for (int i = 0; i < 3; ++i) {
    rows[static_cast<std::size_t>(i)] = DhRow{JointType::Revolute, 0.3 + 0.1 * i, 0.4 * (i + 1), 0.05, 0.0, 0.1};
  }
  const Chain standard = ftforce::dh::standard("s", rows);
  const Chain modified = ftforce::dh::modified("m", rows);
  const Eigen::Vector3d q(0.2, -0.4, 0.7);
  EXPECT_GT(max_abs_diff(ftforce::tool_pose(standard, q), ftforce::tool_pose(modified, q)), 1e-2);
  // The first joint axis: z0 for standard, Rx(alpha_0) z0 for modified.
  ftforce::Kinematics fs, fm;
  ftforce::forward_kinematics(standard, q, fs);
  ftforce::forward_kinematics(modified, q, fm);
  EXPECT_LT((fs.motion[0].linear().col(2) - Eigen::Vector3d::UnitZ()).norm(), 1e-15);
  EXPECT_LT((fm.motion[0].linear().col(2) - rx(0.4).linear().col(2)).norm(), 1e-15);
  // ... and a single-joint table with a = alpha = 0 is the same in both.
  const DhRow z{JointType::Revolute, 0.0, 0.0, 0.3, 0.0, 0.2};
  Eigen::VectorXd q1(1);
  q1 << 0.8;
  EXPECT_LT(max_abs_diff(ftforce::tool_pose(ftforce::dh::standard("s", {z}), q1),
                         ftforce::tool_pose(ftforce::dh::modified("m", {z}), q1)),
            1e-15);
}

TEST(DhConventions, ToStringNamesTheChoices) {
  EXPECT_STREQ(to_string(DhConvention::Standard), "standard");
  EXPECT_STREQ(to_string(DhConvention::Modified), "modified");
  EXPECT_STREQ(to_string(JointType::Revolute), "revolute");
  EXPECT_STREQ(to_string(JointType::Prismatic), "prismatic");
  EXPECT_STREQ(ftforce::to_string(ftforce::Frame::Base), "base");
  EXPECT_STREQ(ftforce::to_string(ftforce::Frame::Tool), "tool");
}

// --- the built-in robots ----------------------------------------------------------------------

TEST(BuiltInRobots, NamesAndLookUp) {
  const std::vector<std::string> expected = {"planar3", "puma560", "ur5e", "panda", "iiwa14"};
  EXPECT_EQ(ftforce::robots::names(), expected);
  const std::vector<int> dof = {3, 6, 6, 7, 7};
  for (std::size_t i = 0; i < expected.size(); ++i) {
    const Chain chain = ftforce::robots::by_name(expected[i]);
    EXPECT_EQ(chain.name(), expected[i]);
    EXPECT_EQ(chain.dof(), dof[i]) << expected[i];
    EXPECT_FALSE(chain.description().empty()) << expected[i];
  }
  expect_invalid([] { (void)ftforce::robots::by_name("r2d2"); }, {"r2d2", "puma560", "iiwa14"}, "unknown robot");
}

TEST(BuiltInRobots, LimitsAndInertialsAsDocumented) {
  EXPECT_FALSE(ftforce::robots::planar3().has_torque_limits());
  EXPECT_FALSE(ftforce::robots::puma560().has_torque_limits());
  EXPECT_TRUE(ftforce::robots::ur5e().has_torque_limits());
  EXPECT_TRUE(ftforce::robots::panda().has_torque_limits());
  EXPECT_TRUE(ftforce::robots::iiwa14().has_torque_limits());
  EXPECT_EQ(ftforce::robots::ur5e().joint(0).torque_max, 150.0);
  EXPECT_EQ(ftforce::robots::ur5e().joint(5).torque_min, -28.0);
  EXPECT_EQ(ftforce::robots::panda().joint(4).torque_max, 12.0);
  EXPECT_EQ(ftforce::robots::iiwa14().joint(2).torque_max, 176.0);
  EXPECT_EQ(ftforce::robots::panda().joint(3).q_max, -0.0698);
  // PUMA link 1 has a zero mass on purpose (DH.md 5) but it has an inertial.
  EXPECT_EQ(ftforce::robots::puma560().joint(0).inertial->mass, 0.0);
  EXPECT_EQ(ftforce::robots::puma560().joint(1).inertial->mass, 17.4);
}

// Mass m, centre of mass c (link frame) and the inertia about c, as a source states them.
struct PublishedInertial {
  double mass;
  Eigen::Vector3d com;
  Eigen::Matrix3d inertia;  // NaN entries: the source gives none (not checked)
};

void expect_inertials(const Chain& chain, const std::vector<PublishedInertial>& published) {
  ASSERT_EQ(chain.dof(), static_cast<int>(published.size()));
  for (int i = 0; i < chain.dof(); ++i) {
    const PublishedInertial& p = published[static_cast<std::size_t>(i)];
    ASSERT_TRUE(chain.joint(i).inertial.has_value()) << chain.name() << " link " << i + 1;
    const ftforce::Inertial& in = *chain.joint(i).inertial;
    EXPECT_EQ(in.mass, p.mass) << chain.name() << " link " << i + 1;
    EXPECT_EQ(in.com, p.com) << chain.name() << " link " << i + 1 << ": " << in.com.transpose();
    if (!p.inertia.hasNaN()) {
      EXPECT_EQ(in.inertia, p.inertia) << chain.name() << " link " << i + 1 << "\n" << in.inertia;
    }
  }
}

Eigen::Matrix3d diagonal(double xx, double yy, double zz) { return Eigen::Vector3d(xx, yy, zz).asDiagonal(); }

// DH.md section 5 (Corke & Armstrong-Helouvry 1994, as in mdl_puma560.m).
TEST(BuiltInRobots, Puma560InertialsMatchDhMd) {
  expect_inertials(ftforce::robots::puma560(),
                   {{0.0, {0, 0, 0}, diagonal(0, 0.35, 0)},
                    {17.4, {-0.3638, 0.006, 0.2275}, diagonal(0.13, 0.524, 0.539)},
                    {4.8, {-0.0203, -0.0141, 0.070}, diagonal(0.066, 0.086, 0.0125)},
                    {0.82, {0, 0.019, 0}, diagonal(1.8e-3, 1.3e-3, 1.8e-3)},
                    {0.34, {0, 0, 0}, diagonal(0.3e-3, 0.4e-3, 0.3e-3)},
                    {0.09, {0, 0, 0.032}, diagonal(0.15e-3, 0.15e-3, 0.04e-3)}});
}

// DH.md section 1 (UR's article; inertia tensors "negligible", so zero).
TEST(BuiltInRobots, Ur5eInertialsMatchDhMd) {
  const Eigen::Matrix3d zero = Eigen::Matrix3d::Zero();
  expect_inertials(ftforce::robots::ur5e(), {{3.761, {0, -0.02561, 0.00193}, zero},
                                             {8.058, {0.2125, 0, 0.11336}, zero},
                                             {2.846, {0.15, 0.0, 0.0265}, zero},
                                             {1.37, {0, -0.0018, 0.01634}, zero},
                                             {1.3, {0, 0.0018, 0.01634}, zero},
                                             {0.365, {0, 0, -0.001159}, zero}});
}

// DH.md section 3: the Panda inertials are erd_panda.urdf's, whose panda_link{i} frames are
// the MDH frames i. Read them from the URDF text itself (inertial origin, mass, inertia).
TEST(BuiltInRobots, PandaInertialsMatchErdPandaUrdf) {
  const std::string path = std::string(FTFORCE_SOURCE_DIR) + "/robots/erd_panda.urdf";
  std::ifstream file(path);
  ASSERT_TRUE(file) << path;
  const std::string urdf((std::istreambuf_iterator<char>(file)), std::istreambuf_iterator<char>());
  const auto attribute = [](const std::string& text, const std::string& name) {
    const std::regex pattern(name + "=\"([^\"]*)\"");
    std::smatch m;
    return std::regex_search(text, m, pattern) ? m[1].str() : std::string();
  };
  std::vector<PublishedInertial> published;
  for (int i = 1; i <= 7; ++i) {
    const std::string open = "<link name=\"panda_link" + std::to_string(i) + "\">";
    const std::size_t start = urdf.find(open);
    ASSERT_NE(start, std::string::npos) << open;
    const std::size_t end = urdf.find("</link>", start);
    const std::string link = urdf.substr(start, end - start);
    const std::size_t inertial = link.find("<inertial>");
    ASSERT_NE(inertial, std::string::npos) << open;
    const std::string block = link.substr(inertial);
    std::istringstream xyz(attribute(block.substr(block.find("<origin")), "xyz"));
    ASSERT_EQ(attribute(block.substr(block.find("<origin")), "rpy"), "0 0 0") << open;
    PublishedInertial p{};
    xyz >> p.com.x() >> p.com.y() >> p.com.z();
    ASSERT_FALSE(xyz.fail()) << open;
    p.mass = std::stod(attribute(block.substr(block.find("<mass")), "value"));
    const std::string tensor = block.substr(block.find("<inertia"));
    const double ixx = std::stod(attribute(tensor, "ixx")), iyy = std::stod(attribute(tensor, "iyy"));
    const double izz = std::stod(attribute(tensor, "izz")), ixy = std::stod(attribute(tensor, "ixy"));
    const double ixz = std::stod(attribute(tensor, "ixz")), iyz = std::stod(attribute(tensor, "iyz"));
    p.inertia << ixx, ixy, ixz, ixy, iyy, iyz, ixz, iyz, izz;
    published.push_back(p);
  }
  expect_inertials(ftforce::robots::panda(), published);
}

}  // namespace
