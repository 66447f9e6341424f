// test_examples.cpp — the example scenarios of examples/scenarios/ (ur5e_urdf_push,
// ur5e_wrist_limits, panda_wrench, iiwa14_two_locked), each run through the CLI
// (`ftforce solve FILE --format json`), against numbers computed here without ftforce::Solver:
//   * the Jacobian from Orocos KDL, built from the published DH tables (typed in below, as in
//     test_kdl.cpp), the gravity torque from KDL::ChainDynParam with the model's link masses;
//   * P = pinv(J_task^T), Pk, dF0 and the paper's two strategies written from the equations
//     (Eqs. 33-42 with the corrections listed in docs/paper-reproduction.md), on dynamic Eigen
//     matrices with Eigen::JacobiSVD;
//   * the optimal strategy certified by the KKT conditions of min ||Pk U + dh + dF0||^2 under
//     the box bounds (zero gradient on free variables, the right sign at a bound), and by the
//     bounds themselves, from the JSON numbers.
// Then the bad inputs the catalogue in docs/testing.md needs and no other file tests: URDF
// problems through a scenario, .nan in q, the solve command's own errors, and the C++ API's
// rejection of bad tasks and bad states.
#include "support/cli.hpp"

#include "ftforce/kinematics.hpp"
#include "ftforce/robots.hpp"
#include "ftforce/solver.hpp"
#include "ftforce/urdf.hpp"

#include <gtest/gtest.h>
#include <kdl/chain.hpp>
#include <kdl/chaindynparam.hpp>
#include <kdl/chainfksolverpos_recursive.hpp>
#include <kdl/chainjnttojacsolver.hpp>
#include <kdl/frames.hpp>
#include <kdl/jacobian.hpp>
#include <kdl/jntarray.hpp>
#include <nlohmann/json.hpp>

#include <Eigen/Dense>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <limits>
#include <numbers>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

namespace {

namespace fs = std::filesystem;
using nlohmann::json;
using Eigen::MatrixXd;
using Eigen::VectorXd;

constexpr double kPi = std::numbers::pi;
constexpr double kDeg = kPi / 180.0;
constexpr double kInf = std::numeric_limits<double>::infinity();
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

const std::string kExamples = std::string(FTFORCE_SOURCE_DIR) + "/examples/scenarios";
const std::string kUr5eUrdf = std::string(FTFORCE_SOURCE_DIR) + "/robots/ur-noetic_ur5e.urdf";

// ---- running the CLI -------------------------------------------------------------------------

using ftforce::test::CliRun;
using ftforce::test::expect_cli_error;
using ftforce::test::run_cli;
using ftforce::test::scratch_dir;
using ftforce::test::read_file;

// `ftforce solve PATH --format json`, which must succeed without warnings.
json solve_json(const std::string& path) {
  const CliRun run = run_cli({"solve", path, "--format", "json"});
  EXPECT_EQ(run.status, 0) << path << "\n" << run.err;
  EXPECT_EQ(run.err, "") << path;
  try {
    return json::parse(run.out);
  } catch (const json::exception& e) {
    ADD_FAILURE() << path << ": stdout is not JSON: " << e.what() << "\n" << run.out;
    return json::object();
  }
}

// `text` with one exact piece replaced; the piece must occur exactly once.
std::string replace_once(const std::string& text, const std::string& from, const std::string& to) {
  const std::size_t at = text.find(from);
  if (at == std::string::npos || text.find(from, at + 1) != std::string::npos) {
    ADD_FAILURE() << "replace_once: '" << from << "' must occur exactly once";
    return text;
  }
  return text.substr(0, at) + to + text.substr(at + from.size());
}

// ---- the independent model: KDL chains from the published DH tables -----------------------

// (a, alpha, d) per row, as docs/robots.md lists them; all joints revolute, no offsets.
struct DhTable {
  bool modified = false;
  std::vector<std::array<double, 3>> rows;
  KDL::Frame tool = KDL::Frame::Identity();
};

DhTable ur5e_table() {  // DH.md section 1, standard DH
  const double h = kPi / 2;
  return {false, {{0, h, 0.1625}, {-0.425, 0, 0}, {-0.3922, 0, 0}, {0, h, 0.1333}, {0, -h, 0.0997}, {0, 0, 0.0996}}};
}

DhTable panda_table() {  // DH.md section 3, modified DH, with the flange row as the tool
  const double h = kPi / 2;
  return {true,
          {{0, 0, 0.333}, {0, -h, 0}, {0, h, 0.316}, {0.0825, h, 0}, {-0.0825, -h, 0.384}, {0, h, 0}, {0.088, h, 0}},
          KDL::Frame::DH_Craig1989(0, 0, 0.107, 0)};
}

DhTable iiwa14_table() {  // DH.md section 4, modified DH, flange without media flange
  const double h = kPi / 2;
  return {true, {{0, 0, 0.36}, {0, -h, 0}, {0, h, 0.42}, {0, h, 0}, {0, -h, 0.4}, {0, -h, 0}, {0, h, 0.126}}};
}

// The KDL chain of a table. With `masses` (a chain with inertials, link frame i = DH frame
// i), each joint segment carries its link's mass and centre of mass, for the gravity torque.
KDL::Chain kdl_chain(const DhTable& table, const ftforce::Chain* masses) {
  KDL::Chain chain;
  for (std::size_t i = 0; i < table.rows.size(); ++i) {
    const auto [a, alpha, d] = table.rows[i];
    KDL::RigidBodyInertia inertia = KDL::RigidBodyInertia::Zero();
    if (masses != nullptr) {
      const ftforce::Inertial& in = *masses->joint(static_cast<int>(i)).inertial;
      inertia = KDL::RigidBodyInertia(in.mass, KDL::Vector(in.com.x(), in.com.y(), in.com.z()));
    }
    if (table.modified) {
      chain.addSegment(KDL::Segment(KDL::Joint(KDL::Joint::Fixed), KDL::Frame::DH_Craig1989(a, alpha, 0, 0)));
      chain.addSegment(KDL::Segment(KDL::Joint(KDL::Joint::RotZ), KDL::Frame::DH_Craig1989(0, 0, d, 0), inertia));
    } else {
      chain.addSegment(KDL::Segment(KDL::Joint(KDL::Joint::RotZ), KDL::Frame::DH(a, alpha, d, 0), inertia));
    }
  }
  chain.addSegment(KDL::Segment(KDL::Joint(KDL::Joint::Fixed), table.tool));
  return chain;
}

// Geometric Jacobian 6 x n, rows [v; w] of the tool origin, in the tool axes (Corke's jacobn).
MatrixXd tool_jacobian(const KDL::Chain& chain, const VectorXd& q) {
  KDL::JntArray qk(chain.getNrOfJoints());
  qk.data = q;
  KDL::Frame tool;
  KDL::ChainFkSolverPos_recursive fk(chain);
  EXPECT_GE(fk.JntToCart(qk, tool), 0);
  KDL::Jacobian jk(chain.getNrOfJoints());
  KDL::ChainJntToJacSolver solver(chain);
  EXPECT_GE(solver.JntToJac(qk, jk), 0);
  jk.changeBase(tool.M.Inverse());
  return jk.data;
}

// Torque the motors give to hold the arm still (KDL: the gravity term of the dynamics).
VectorXd kdl_gravity(const KDL::Chain& chain, const VectorXd& q, const Eigen::Vector3d& g) {
  KDL::ChainDynParam dyn(chain, KDL::Vector(g.x(), g.y(), g.z()));
  KDL::JntArray qk(chain.getNrOfJoints()), gk(chain.getNrOfJoints());
  qk.data = q;
  EXPECT_GE(dyn.JntToGravity(qk, gk), 0);
  return gk.data;
}

// Moore-Penrose pseudo-inverse by SVD; singular values below rel_tol * largest are zero.
MatrixXd pinv(const MatrixXd& a, double rel_tol, int* rank = nullptr) {
  Eigen::JacobiSVD<MatrixXd> svd(a, Eigen::ComputeThinU | Eigen::ComputeThinV);
  const VectorXd& s = svd.singularValues();
  VectorXd inv = VectorXd::Zero(s.size());
  int r = 0;
  for (Eigen::Index i = 0; i < s.size(); ++i) {
    if (s[i] > rel_tol * s[0] && s[i] > 0) {
      inv[i] = 1.0 / s[i];
      ++r;
    }
  }
  if (rank != nullptr) *rank = r;
  return svd.matrixV() * inv.asDiagonal() * svd.matrixU().transpose();
}

// ---- the examples as this test reads them ----------------------------------------------------

// Everything the example file says, typed in again here (not parsed by ftforce).
struct Example {
  std::string file;           // in examples/scenarios
  DhTable table;
  std::string builtin;        // the built-in model with the same masses and limits
  std::vector<double> q_deg;
  std::vector<int> rows;      // wrench rows of the task components: 0..5 = fx fy fz mx my mz
  std::vector<int> joints;    // 0-based task joints
  VectorXd manipulator_force, human_force, human_min, human_max;
  std::vector<std::vector<int>> faults;  // 0-based chain joints
  // Filled by prepare(): the limits and the gravity torque of the task joints.
  VectorXd torque_min, torque_max, gravity;
  bool motor_bound = false;
};

VectorXd vec(std::initializer_list<double> values) {
  VectorXd v(static_cast<Eigen::Index>(values.size()));
  Eigen::Index i = 0;
  for (const double x : values) v[i++] = x;
  return v;
}

// Torque limits from the model's joints; gravity from KDL when the model has masses.
// A URDF example may carry its own masses (`urdf_chain`): its gravity is then the URDF model's.
void prepare(Example& e, const ftforce::Chain* urdf_chain = nullptr) {
  const ftforce::Chain model = ftforce::robots::by_name(e.builtin);
  const int nt = static_cast<int>(e.joints.size());
  e.torque_min.resize(nt);
  e.torque_max.resize(nt);
  for (int k = 0; k < nt; ++k) {
    e.torque_min[k] = model.joint(e.joints[static_cast<std::size_t>(k)]).torque_min;
    e.torque_max[k] = model.joint(e.joints[static_cast<std::size_t>(k)]).torque_max;
  }
  VectorXd q(static_cast<Eigen::Index>(e.q_deg.size()));
  for (Eigen::Index i = 0; i < q.size(); ++i) q[i] = e.q_deg[static_cast<std::size_t>(i)] * kDeg;
  e.motor_bound = model.has_inertials();
  e.gravity = VectorXd::Zero(nt);
  if (!e.motor_bound) return;
  const VectorXd g = urdf_chain != nullptr
                         ? VectorXd(ftforce::gravity_torque(*urdf_chain, q))
                         : kdl_gravity(kdl_chain(e.table, &model), q, model.gravity());
  for (int k = 0; k < nt; ++k) e.gravity[k] = g[e.joints[static_cast<std::size_t>(k)]];
}

Example ur5e_push() {
  Example e{"ur5e_urdf_push.yaml", ur5e_table(), "ur5e", {20, -110, 100, -80, -90, 10}, {0, 1, 2},
            {0, 1, 2, 3, 4, 5}, vec({5, -5, 30}), vec({2, 0, 10}), vec({-15, -15, -25}), vec({15, 15, 25}),
            {{2}}, {}, {}, {}, false};
  const ftforce::urdf::LoadReport urdf = ftforce::urdf::load_file(kUr5eUrdf, {"base", "tool0"});
  prepare(e, &urdf.chain);
  return e;
}

Example ur5e_wrist_limits() {
  Example e{"ur5e_wrist_limits.yaml", ur5e_table(), "ur5e", {0, -100, 100, -90, -90, 0}, {0, 1, 2},
            {0, 1, 2, 3, 4, 5}, vec({50, -50, 20}), vec({5, -5, 2}), vec({-10, -10, -10}), vec({10, 10, 10}),
            {{1}}, {}, {}, {}, false};
  prepare(e);
  return e;
}

Example panda_wrench() {
  Example e{"panda_wrench.yaml", panda_table(), "panda", {0, -30, 0, -130, 0, 110, 45}, {0, 1, 2, 3, 4, 5},
            {0, 1, 2, 3, 4, 5, 6}, vec({10, -5, 20, 1.0, -0.5, 0.3}), vec({3, 0, 5, 0.2, 0, 0}),
            vec({-10, -10, -15, -2, -2, -1}), vec({10, 10, 15, 2, 2, 1}), {{3}}, {}, {}, {}, false};
  prepare(e);
  return e;
}

Example iiwa14_two_locked() {
  Example e{"iiwa14_two_locked.yaml", iiwa14_table(), "iiwa14", {10, 35, -15, -70, 20, 55, -30}, {0, 1, 2},
            {0, 1, 2, 3, 4, 5, 6}, vec({20, -10, 40}), vec({5, 5, 10}), vec({-15, -15, -20}), vec({15, 15, 20}),
            {{1, 3}, {2, 4}}, {}, {}, {}, false};
  prepare(e);
  return e;
}

// ---- the reference computation --------------------------------------------------------------

constexpr double kRankTolerance = 1e-10;  // relative, as ForceTask's default

struct Reference {
  MatrixXd j_task;   // m x nt
  MatrixXd p;        // m x nt, P = pinv(J_task^T)
  int rank = 0;
  VectorXd tau;      // nt
  VectorXd task_force;
};

Reference reference(const Example& e) {
  VectorXd q(static_cast<Eigen::Index>(e.q_deg.size()));
  for (Eigen::Index i = 0; i < q.size(); ++i) q[i] = e.q_deg[static_cast<std::size_t>(i)] * kDeg;
  const MatrixXd j = tool_jacobian(kdl_chain(e.table, nullptr), q);
  Reference r;
  const auto m = static_cast<Eigen::Index>(e.rows.size()), nt = static_cast<Eigen::Index>(e.joints.size());
  r.j_task.resize(m, nt);
  for (Eigen::Index a = 0; a < m; ++a) {
    for (Eigen::Index b = 0; b < nt; ++b) r.j_task(a, b) = j(e.rows[static_cast<std::size_t>(a)], e.joints[static_cast<std::size_t>(b)]);
  }
  r.tau = r.j_task.transpose() * e.manipulator_force;  // tau = J^T mF
  r.p = pinv(r.j_task.transpose(), kRankTolerance, &r.rank);
  r.task_force = r.p * r.tau + e.human_force;
  return r;
}

struct FaultReference {
  std::vector<bool> locked;  // per task joint
  MatrixXd pk;               // P with the locked columns zeroed
  MatrixXd pk_pinv;
  int rank = 0;
  VectorXd jump0;            // dF0 = -P_k tau_k
};

FaultReference fault_reference(const Example& e, const Reference& r, const std::vector<int>& fault) {
  FaultReference f;
  const auto nt = static_cast<Eigen::Index>(e.joints.size());
  f.locked.assign(static_cast<std::size_t>(nt), false);
  f.pk = r.p;
  f.jump0 = VectorXd::Zero(r.p.rows());
  for (Eigen::Index k = 0; k < nt; ++k) {
    if (std::find(fault.begin(), fault.end(), e.joints[static_cast<std::size_t>(k)]) == fault.end()) continue;
    f.locked[static_cast<std::size_t>(k)] = true;
    f.jump0 -= r.p.col(k) * r.tau[k];
    f.pk.col(k).setZero();
  }
  // The locked columns are zero, so pinv(Pk) has zero rows for them: U is 0 there.
  f.pk_pinv = pinv(f.pk, 1e-9, &f.rank);
  return f;
}

// What a strategy does: U over the task joints (0 for locked ones) and the human's total force.
struct Outcome {
  VectorXd u;
  VectorXd human;   // hF + dh
  VectorXd wanted;  // the human total the strategy asked for, before the limit
  VectorXd final_jump;
};

VectorXd clamp(const VectorXd& v, const VectorXd& lo, const VectorXd& hi) { return v.cwiseMax(lo).cwiseMin(hi); }

// Strategy I (Eqs. 33-37, Eq. 36's sign corrected): U = -pinv(Pk) dF0; the human adds
// -(residual), within the limit.
Outcome robot_first(const Example& e, const FaultReference& f) {
  Outcome o;
  o.u = -f.pk_pinv * f.jump0;
  const VectorXd residual = f.jump0 + f.pk * o.u;
  o.wanted = e.human_force - residual;
  o.human = clamp(o.wanted, e.human_min, e.human_max);
  o.final_jump = residual + (o.human - e.human_force);
  return o;
}

// Strategy II (Eqs. 38-42 as NOTES.md reads them): the human takes -dF0 within the limit,
// the healthy joints the rest by least squares.
Outcome human_first(const Example& e, const FaultReference& f) {
  Outcome o;
  o.wanted = e.human_force - f.jump0;
  o.human = clamp(o.wanted, e.human_min, e.human_max);
  const VectorXd remaining = f.jump0 + (o.human - e.human_force);
  o.u = -f.pk_pinv * remaining;
  o.final_jump = remaining + f.pk * o.u;
  return o;
}

// ---- reading and comparing the JSON ------------------------------------------------------------

// A JSON array of numbers; null reads as NaN.
VectorXd numbers(const json& a) {
  EXPECT_TRUE(a.is_array()) << a;
  VectorXd v(static_cast<Eigen::Index>(a.size()));
  for (std::size_t i = 0; i < a.size(); ++i) v[static_cast<Eigen::Index>(i)] = a[i].is_null() ? kNaN : a[i].get<double>();
  return v;
}

std::vector<bool> flags(const json& a) {
  std::vector<bool> v;
  for (const json& x : a) v.push_back(x.get<bool>());
  return v;
}

// Every entry within rel * (1 + |expected|); NaN expected means JSON null.
void expect_numbers(const json& actual, const VectorXd& expected, double rel, const std::string& what) {
  ASSERT_TRUE(actual.is_array()) << what << ": " << actual;
  ASSERT_EQ(static_cast<Eigen::Index>(actual.size()), expected.size()) << what;
  for (Eigen::Index i = 0; i < expected.size(); ++i) {
    const json& x = actual[static_cast<std::size_t>(i)];
    if (std::isnan(expected[i])) {
      EXPECT_TRUE(x.is_null()) << what << "[" << i << "] should be null, is " << x;
    } else if (std::isinf(expected[i])) {
      EXPECT_TRUE(x.is_null()) << what << "[" << i << "]: an absent limit is null, is " << x;
    } else {
      ASSERT_TRUE(x.is_number()) << what << "[" << i << "] = " << x;
      EXPECT_NEAR(x.get<double>(), expected[i], rel * (1.0 + std::abs(expected[i]))) << what << "[" << i << "]";
    }
  }
}

// Torques over task joints: locked joints are null.
VectorXd with_locked_null(VectorXd v, const std::vector<bool>& locked) {
  for (std::size_t k = 0; k < locked.size(); ++k) {
    if (locked[k]) v[static_cast<Eigen::Index>(k)] = kNaN;
  }
  return v;
}

double limit_tolerance(double bound) { return 1e-9 * (1.0 + (std::isfinite(bound) ? std::abs(bound) : 0.0)); }

bool outside(double value, double lo, double hi) {
  return value < lo - limit_tolerance(lo) || value > hi + limit_tolerance(hi);
}

// The status a final jump gives: zero within 1e-9 (1 + |F| + |dF0|), as SolverOptions says.
std::string status_of(const VectorXd& final_jump, const Reference& r, const FaultReference& f) {
  return final_jump.norm() <= 1e-9 * (1.0 + r.task_force.norm() + f.jump0.norm()) ? "ok" : "degraded";
}

// The pre-fault part of the JSON against the reference.
void expect_state(const json& j, const Example& e, const Reference& r, double rel) {
  static const char* kNames[] = {"fx", "fy", "fz", "mx", "my", "mz"};
  ASSERT_EQ(j["components"].size(), e.rows.size());
  for (std::size_t i = 0; i < e.rows.size(); ++i) EXPECT_EQ(j["components"][i], kNames[e.rows[i]]);
  ASSERT_EQ(j["joints"].size(), e.joints.size());
  for (std::size_t k = 0; k < e.joints.size(); ++k) EXPECT_EQ(j["joints"][k].get<int>(), e.joints[k] + 1);
  EXPECT_EQ(j["frame"], "tool");
  EXPECT_EQ(j["rank"].get<int>(), r.rank);
  expect_numbers(j["torque"], r.tau, rel, "torque");
  expect_numbers(j["manipulator_force"], r.p * r.tau, rel, "manipulator_force");
  expect_numbers(j["task_force"], r.task_force, rel, "task_force");
  expect_numbers(j["human_force"], e.human_force, 1e-15, "human_force");
  expect_numbers(j["human_limit"]["min"], e.human_min, 1e-15, "human_limit.min");
  expect_numbers(j["human_limit"]["max"], e.human_max, 1e-15, "human_limit.max");
  expect_numbers(j["torque_limit"]["min"], e.torque_min, 1e-15, "torque_limit.min");
  expect_numbers(j["torque_limit"]["max"], e.torque_max, 1e-15, "torque_limit.max");
  EXPECT_EQ(j["torque_bound"], e.motor_bound ? "motor" : "task");
  if (e.motor_bound) {
    expect_numbers(j["gravity_torque"], e.gravity, 1e-9, "gravity_torque");
  } else {
    EXPECT_TRUE(j["gravity_torque"].is_null()) << j["gravity_torque"];
  }
  // Before the fault every motor torque is within its limit (else optimal would refuse).
  for (Eigen::Index k = 0; k < r.tau.size(); ++k) {
    EXPECT_FALSE(outside(e.gravity[k] + r.tau[k], e.torque_min[k], e.torque_max[k])) << "pre-fault joint " << k + 1;
  }
}

// A paper strategy's JSON object against the strategy computed here.
void expect_paper_strategy(const json& s, const Example& e, const Reference& r, const FaultReference& f,
                           const Outcome& o, double rel, const std::string& what) {
  SCOPED_TRACE(what);
  const VectorXd torque = r.tau + o.u;
  expect_numbers(s["torque"], with_locked_null(torque, f.locked), rel, "torque");
  expect_numbers(s["torque_change"], with_locked_null(o.u, f.locked), rel, "torque_change");
  expect_numbers(s["manipulator_force"], f.pk * torque, rel, "manipulator_force");
  expect_numbers(s["human_force"], o.human, rel, "human_force");
  expect_numbers(s["human_change"], o.human - e.human_force, rel, "human_change");
  expect_numbers(s["final_jump"], o.final_jump, rel, "final_jump");
  EXPECT_NEAR(s["final_jump_norm"].get<double>(), o.final_jump.norm(), rel * (1.0 + o.final_jump.norm()));
  std::vector<bool> saturated;
  for (Eigen::Index i = 0; i < o.wanted.size(); ++i) saturated.push_back(outside(o.wanted[i], e.human_min[i], e.human_max[i]));
  EXPECT_EQ(flags(s["human_saturated"]), saturated);
  std::vector<bool> violation;
  for (Eigen::Index k = 0; k < torque.size(); ++k) {
    violation.push_back(outside(e.gravity[k] + torque[k], e.torque_min[k], e.torque_max[k]));
  }
  EXPECT_EQ(flags(s["torque_violation"]), violation);
  // A healthy motor beyond its limit: over_torque_limit, whatever the jump (never ok).
  bool over = false;
  for (std::size_t k = 0; k < violation.size(); ++k) over = over || (violation[k] && !f.locked[k]);
  EXPECT_EQ(s["status"], over ? std::string("over_torque_limit") : status_of(o.final_jump, r, f));
  EXPECT_FALSE(s.contains("active"));
}

// The optimal strategy's JSON: within every bound, consistent with Pk, and a KKT point of
// min ||Pk U + dh + dF0||^2 (a convex problem: a KKT point is a global minimum, and the
// minimal final jump is unique). Returns the final jump recomputed from U and dh.
VectorXd expect_optimal(const json& s, const Example& e, const Reference& r, const FaultReference& f, double rel,
                        const std::string& what) {
  SCOPED_TRACE(what);
  const VectorXd u = numbers(s["torque_change"]);
  const VectorXd human = numbers(s["human_force"]);
  const auto nt = static_cast<Eigen::Index>(e.joints.size());
  const auto m = static_cast<Eigen::Index>(e.rows.size());
  VectorXd u0 = u;
  for (Eigen::Index k = 0; k < nt; ++k) {
    EXPECT_EQ(std::isnan(u[k]), static_cast<bool>(f.locked[static_cast<std::size_t>(k)])) << "joint " << k + 1;
    if (std::isnan(u0[k])) u0[k] = 0.0;
  }
  const VectorXd dh = human - e.human_force;
  const VectorXd final_jump = f.jump0 + f.pk * u0 + dh;  // dF = Pk (tau + U) + hF + dh - F
  const VectorXd torque = r.tau + u0;
  expect_numbers(s["torque"], with_locked_null(torque, f.locked), rel, "torque = tau + U");
  expect_numbers(s["manipulator_force"], f.pk * torque, rel, "manipulator_force");
  expect_numbers(s["human_change"], dh, 1e-12, "human_change");
  expect_numbers(s["final_jump"], final_jump, rel, "final_jump");
  EXPECT_NEAR(s["final_jump_norm"].get<double>(), final_jump.norm(), rel * (1.0 + final_jump.norm()));
  EXPECT_EQ(s["status"], status_of(final_jump, r, f));
  EXPECT_EQ(s["torque_bound"], e.motor_bound ? "motor" : "task");
  EXPECT_TRUE(s["iterations"].is_number_integer());

  // Bounds, and the KKT conditions with the gradient g = [Pk^T dF; dF] of 1/2 ||dF||^2.
  const double scale = 1.0 + r.task_force.norm() + f.jump0.norm();
  std::vector<bool> active_joint(static_cast<std::size_t>(nt), false), active_human(static_cast<std::size_t>(m), false);
  for (Eigen::Index k = 0; k < nt; ++k) {
    if (f.locked[static_cast<std::size_t>(k)]) continue;
    const double motor = e.gravity[k] + torque[k];
    EXPECT_FALSE(outside(motor, e.torque_min[k], e.torque_max[k])) << "joint " << k + 1 << " motor torque " << motor;
    const bool at_lo = std::abs(motor - e.torque_min[k]) <= limit_tolerance(e.torque_min[k]);
    const bool at_hi = std::abs(motor - e.torque_max[k]) <= limit_tolerance(e.torque_max[k]);
    active_joint[static_cast<std::size_t>(k)] = at_lo || at_hi;
    const double g = f.pk.col(k).dot(final_jump);
    const double tol = 1e-7 * scale * (1.0 + f.pk.col(k).norm());
    if (at_lo) {
      EXPECT_GE(g, -tol) << "joint " << k + 1 << " at its lower bound: raising it must not help";
    } else if (at_hi) {
      EXPECT_LE(g, tol) << "joint " << k + 1 << " at its upper bound: lowering it must not help";
    } else {
      EXPECT_NEAR(g, 0.0, tol) << "joint " << k + 1 << " free: zero gradient";
    }
  }
  for (Eigen::Index i = 0; i < m; ++i) {
    EXPECT_FALSE(outside(human[i], e.human_min[i], e.human_max[i])) << "human " << i << " = " << human[i];
    const bool at_lo = std::abs(human[i] - e.human_min[i]) <= limit_tolerance(e.human_min[i]);
    const bool at_hi = std::abs(human[i] - e.human_max[i]) <= limit_tolerance(e.human_max[i]);
    active_human[static_cast<std::size_t>(i)] = at_lo || at_hi;
    const double g = final_jump[i];
    const double tol = 1e-7 * scale;
    if (at_lo && at_hi) continue;  // a zero-width limit: fixed
    if (at_lo) {
      EXPECT_GE(g, -tol) << "human " << i << " at its lower limit";
    } else if (at_hi) {
      EXPECT_LE(g, tol) << "human " << i << " at its upper limit";
    } else {
      EXPECT_NEAR(g, 0.0, tol) << "human " << i << " free: zero gradient";
    }
  }
  EXPECT_EQ(flags(s["active"]["joints"]), active_joint);
  EXPECT_EQ(flags(s["active"]["human"]), active_human);
  // The optimal never leaves a larger jump than a paper strategy that obeys every limit.
  for (const Outcome& o : {robot_first(e, f), human_first(e, f)}) {
    bool within = true;
    for (Eigen::Index k = 0; k < nt; ++k) {
      within = within && !outside(e.gravity[k] + r.tau[k] + o.u[k], e.torque_min[k], e.torque_max[k]);
    }
    if (within) {
      EXPECT_LE(final_jump.norm(), o.final_jump.norm() + 1e-9 * scale);
    }
  }
  return final_jump;
}

// The whole JSON of one example against the reference; returns it for further checks.
json check_example(const Example& e, double rel) {
  SCOPED_TRACE(e.file);
  const json j = solve_json(kExamples + "/" + e.file);
  if (!j.contains("faults")) return j;
  EXPECT_TRUE(j["warnings"].empty()) << j["warnings"];
  const Reference r = reference(e);
  expect_state(j, e, r, rel);
  EXPECT_EQ(j["faults"].size(), e.faults.size());
  for (std::size_t n = 0; n < std::min(e.faults.size(), j["faults"].size()); ++n) {
    const json& jf = j["faults"][n];
    const FaultReference f = fault_reference(e, r, e.faults[n]);
    std::vector<int> locked;
    for (const int c : e.faults[n]) locked.push_back(c + 1);
    EXPECT_EQ(jf["locked"].get<std::vector<int>>(), locked);
    EXPECT_EQ(jf["rank"].get<int>(), f.rank);
    expect_numbers(jf["jump_at_fault"], f.jump0, rel, "jump_at_fault");
    const json& st = jf["strategies"];
    EXPECT_EQ(st.size(), 3u);
    expect_paper_strategy(st["robot_first"], e, r, f, robot_first(e, f), rel, "robot_first");
    expect_paper_strategy(st["human_first"], e, r, f, human_first(e, f), rel, "human_first");
    (void)expect_optimal(st["optimal"], e, r, f, rel, "optimal");
  }
  return j;
}

double final_norm(const json& j, std::size_t fault, const char* strategy) {
  return j["faults"][fault]["strategies"][strategy]["final_jump_norm"].get<double>();
}

// ---- the examples ---------------------------------------------------------------------------------

TEST(Examples, EveryExampleScenarioHasAHeaderAndRuns) {
  int count = 0;
  for (const auto& entry : fs::directory_iterator(kExamples)) {
    if (entry.path().extension() != ".yaml") continue;
    ++count;
    const std::string text = read_file(entry.path());
    EXPECT_EQ(text.rfind("# ", 0), 0u) << entry.path() << ": starts with a comment saying what it shows";
    EXPECT_NE(text.find("# Run: ftforce solve examples/scenarios/" + entry.path().filename().string()), std::string::npos)
        << entry.path() << ": says how to run it";
    const CliRun run = run_cli({"solve", entry.path().string(), "--format", "json"});
    EXPECT_EQ(run.status, 0) << entry.path() << "\n" << run.err;
  }
  EXPECT_GE(count, 7);
}

TEST(Examples, Ur5eUrdfPushMatchesTheIndependentComputation) {
  // The example names the bundled file; the build's bundled folder is the source tree's robots/.
  EXPECT_NE(read_file(kExamples + "/ur5e_urdf_push.yaml").find("robot: {urdf: ur-noetic_ur5e.urdf,"), std::string::npos);
  const Example e = ur5e_push();
  // The URDF agrees with the DH table to about 1e-9 m, so the reference (from the DH table)
  // is met to 1e-7 here; the comparison with the built-in ur5e below is to 1e-8.
  const json j = check_example(e, 1e-7);
  ASSERT_TRUE(j.contains("faults"));
  EXPECT_EQ(j["robot"], "ur5e_robot");
  EXPECT_EQ(j["joint_names"][2], "elbow_joint");
  // What the example's header says: robot_first recovers the jump alone but breaks wrist 1's
  // limit (so its status is over_torque_limit, not ok), human_first saturates the human in fy
  // and fz, optimal recovers within every limit.
  const json& s = j["faults"][0]["strategies"];
  EXPECT_LT(s["robot_first"]["final_jump_norm"].get<double>(), 1e-9);
  EXPECT_EQ(s["robot_first"]["status"], "over_torque_limit");
  EXPECT_EQ(flags(s["robot_first"]["torque_violation"]), (std::vector<bool>{false, false, false, true, false, false}));
  EXPECT_EQ(flags(s["human_first"]["human_saturated"]), (std::vector<bool>{false, true, true}));
  EXPECT_EQ(s["optimal"]["status"], "ok");
  EXPECT_TRUE(s["optimal"]["active"]["joints"][3].get<bool>() && s["optimal"]["active"]["joints"][4].get<bool>());
}

// The URDF chain base -> tool0 is the built-in ur5e: the same scenario with `robot: ur5e`
// gives the same numbers to 1e-8 (relative), for everything that does not depend on the
// link masses. The URDF's masses are not UR's DH masses (8.393 vs 8.058 kg for the upper
// arm ...), so G(q), the torque violations and the optimal (whose bound is G + tau + U)
// differ; with `gravity: false` on both, the optimal's jump and human share agree too.
TEST(Examples, Ur5eUrdfPushIsTheBuiltInUr5eChain) {
  const std::string text = read_file(kExamples + "/ur5e_urdf_push.yaml");
  const std::string robot_line = "robot: {urdf: ur-noetic_ur5e.urdf, base: base, tip: tool0}";
  const fs::path dir = scratch_dir("urdf_vs_builtin");
  const fs::path builtin = dir / "builtin.yaml", urdf_nograv = dir / "urdf_nograv.yaml", builtin_nograv = dir / "builtin_nograv.yaml";
  std::ofstream(builtin) << replace_once(text, robot_line, "robot: ur5e");
  std::ofstream(urdf_nograv) << replace_once(text, robot_line, "robot: {urdf: " + kUr5eUrdf + ", base: base, tip: tool0}")
                             << "gravity: false\n";
  std::ofstream(builtin_nograv) << replace_once(text, robot_line, "robot: ur5e") << "gravity: false\n";

  const json a = solve_json(kExamples + "/ur5e_urdf_push.yaml");
  const json b = solve_json(builtin.string());
  ASSERT_TRUE(a.contains("faults") && b.contains("faults"));
  constexpr double rel = 1e-8;
  EXPECT_EQ(b["robot"], "ur5e");
  EXPECT_EQ(a["joint_names"], b["joint_names"]);
  EXPECT_EQ(a["rank"], b["rank"]);
  for (const char* key : {"torque", "task_force", "manipulator_force", "human_force"}) {
    expect_numbers(a[key], numbers(b[key]), rel, key);
  }
  for (const char* key : {"min", "max"}) {
    expect_numbers(a["torque_limit"][key], numbers(b["torque_limit"][key]), 0, std::string("torque_limit.") + key);
  }
  const json& fa = a["faults"][0];
  const json& fb = b["faults"][0];
  EXPECT_EQ(fa["locked"], fb["locked"]);
  EXPECT_EQ(fa["rank"], fb["rank"]);
  expect_numbers(fa["jump_at_fault"], numbers(fb["jump_at_fault"]), rel, "jump_at_fault");
  for (const char* strategy : {"robot_first", "human_first"}) {
    SCOPED_TRACE(strategy);
    const json& x = fa["strategies"][strategy];
    const json& y = fb["strategies"][strategy];
    for (const char* key : {"torque", "torque_change", "manipulator_force", "human_force", "human_change", "final_jump"}) {
      expect_numbers(x[key], numbers(y[key]), rel, key);
    }
    EXPECT_NEAR(x["final_jump_norm"].get<double>(), y["final_jump_norm"].get<double>(), rel);
    EXPECT_EQ(x["status"], y["status"]);
    EXPECT_EQ(x["human_saturated"], y["human_saturated"]);
  }
  // The gravity torques differ (different masses): by more than 1 N m on the shoulder lift.
  EXPECT_GT(std::abs(a["gravity_torque"][1].get<double>() - b["gravity_torque"][1].get<double>()), 1.0);

  // Without gravity the bounds are the same, and so is the optimal answer's jump and human share.
  const json c = solve_json(urdf_nograv.string());
  const json d = solve_json(builtin_nograv.string());
  ASSERT_TRUE(c.contains("faults") && d.contains("faults"));
  EXPECT_EQ(c["torque_bound"], "task");
  const json& oc = c["faults"][0]["strategies"]["optimal"];
  const json& od = d["faults"][0]["strategies"]["optimal"];
  for (const char* key : {"final_jump", "human_change", "human_force"}) {
    expect_numbers(oc[key], numbers(od[key]), 1e-7, std::string("optimal.") + key);
  }
  EXPECT_EQ(oc["status"], od["status"]);
  EXPECT_EQ(oc["active"]["human"], od["active"]["human"]);
  fs::remove_all(dir);
}

TEST(Examples, Ur5eWristLimitsMatchesTheIndependentComputation) {
  const Example e = ur5e_wrist_limits();
  const json j = check_example(e, 1e-8);
  ASSERT_TRUE(j.contains("faults"));
  EXPECT_EQ(j["torque_bound"], "motor");
}

// The 28 N m wrist limits bind in the optimal strategy, and because of them the minimal
// jump grows from zero (no torque limits) to about 23 N.
TEST(Examples, Ur5eWristLimitsBindAndTheMinimalJumpGrows) {
  const Example e = ur5e_wrist_limits();
  const Reference r = reference(e);
  const FaultReference f = fault_reference(e, r, e.faults[0]);
  const json j = solve_json(kExamples + "/ur5e_wrist_limits.yaml");
  ASSERT_TRUE(j.contains("faults"));
  const json& opt = j["faults"][0]["strategies"]["optimal"];
  const VectorXd torque = numbers(opt["torque"]);

  // (a) A wrist joint that moves the force (a non-zero column of Pk) ends with its motor
  // torque G + tau + U at +-28 N m, and the JSON marks it active.
  int wrists_at_limit = 0;
  for (const int k : {3, 4, 5}) {
    if (f.pk.col(k).norm() < 1e-6 * f.pk.norm()) continue;  // wrist 3: its axis passes through the tool origin
    const double motor = e.gravity[k] + torque[k];
    if (std::abs(std::abs(motor) - 28.0) <= 1e-9 * 29.0) {
      ++wrists_at_limit;
      EXPECT_TRUE(opt["active"]["joints"][static_cast<std::size_t>(k)].get<bool>()) << "wrist joint " << k + 1;
    }
  }
  EXPECT_GE(wrists_at_limit, 1);
  const double motor4 = e.gravity[3] + torque[3], motor5 = e.gravity[4] + torque[4];
  EXPECT_NEAR(motor4, -28.0, 1e-8) << "wrist 1";
  EXPECT_NEAR(motor5, 28.0, 1e-8) << "wrist 2";

  // (b) Without torque limits the minimum is zero: computed here (Pk has full rank 3, so
  // Pk U = -dF0 has a solution) and by the CLI on a copy with `torque_limit: none`.
  EXPECT_EQ(f.rank, 3);
  EXPECT_LT((f.jump0 + f.pk * (-f.pk_pinv * f.jump0)).norm(), 1e-9);
  const fs::path dir = scratch_dir("wrist_none");
  const fs::path none = dir / "ur5e_wrist_limits_none.yaml";
  std::ofstream(none) << replace_once(read_file(kExamples + "/ur5e_wrist_limits.yaml"), "  force: [50, -50, 20]\n",
                                      "  force: [50, -50, 20]\n  torque_limit: none\n");
  const json jn = solve_json(none.string());
  ASSERT_TRUE(jn.contains("faults"));
  EXPECT_TRUE(jn["torque_limit"]["max"][3].is_null());
  const double unconstrained = final_norm(jn, 0, "optimal");
  const double constrained = final_norm(j, 0, "optimal");
  EXPECT_LT(unconstrained, 1e-9);
  EXPECT_EQ(jn["faults"][0]["strategies"]["optimal"]["status"], "ok");
  // The stated margin: the limits cost at least 20 N of final jump (23.24 N at the time of writing).
  EXPECT_GT(constrained, unconstrained + 20.0);
  EXPECT_EQ(opt["status"], "degraded");
  // The paper's strategies recover the force only by breaking the wrist limits.
  for (const char* s : {"robot_first", "human_first"}) {
    EXPECT_LT(final_norm(j, 0, s), 1e-9) << s;
    const std::vector<bool> violation = flags(j["faults"][0]["strategies"][s]["torque_violation"]);
    EXPECT_TRUE(violation[3] && violation[4]) << s;
    EXPECT_EQ(j["faults"][0]["strategies"][s]["status"], "over_torque_limit") << s;  // recovered, but not within the limits
  }
  fs::remove_all(dir);
}

TEST(Examples, PandaWrenchMatchesTheIndependentComputation) {
  const Example e = panda_wrench();
  const json j = check_example(e, 1e-8);
  ASSERT_TRUE(j.contains("faults"));
  EXPECT_EQ(j["components"], json({"fx", "fy", "fz", "mx", "my", "mz"}));
  EXPECT_EQ(j["rank"], 6);
  // As the header says: rank 5 after the fault; the paper's strategies leave a jump, the optimal none.
  EXPECT_EQ(j["faults"][0]["rank"], 5);
  EXPECT_NEAR(final_norm(j, 0, "robot_first"), 3.0026, 1e-4);
  EXPECT_NEAR(final_norm(j, 0, "human_first"), 2.4858, 1e-4);
  EXPECT_LT(final_norm(j, 0, "optimal"), 1e-9);
}

TEST(Examples, Iiwa14TwoLockedMatchesTheIndependentComputation) {
  const Example e = iiwa14_two_locked();
  const json j = check_example(e, 1e-8);
  ASSERT_TRUE(j.contains("faults"));
  EXPECT_EQ(j["torque_bound"], "task");  // no link masses in the built-in iiwa14
  EXPECT_EQ(j["faults"][0]["locked"], json({2, 4}));
  EXPECT_EQ(j["faults"][1]["locked"], json({3, 5}));
  // {2, 4}: the paper's strategies break the limits of joints 3 and 5; optimal leaves ~13 N.
  EXPECT_GT(final_norm(j, 0, "optimal"), 10.0);
  for (const char* s : {"robot_first", "human_first"}) {
    const std::vector<bool> violation = flags(j["faults"][0]["strategies"][s]["torque_violation"]);
    EXPECT_TRUE(violation[2] && violation[4]) << s;
  }
  // {3, 5}: recovered within the limits.
  EXPECT_LT(final_norm(j, 1, "optimal"), 1e-9);
}

// ---- the optimal strategy's tie-break on the examples --------------------------------------------
// With prefer: robot the optimal answer is, among the least final jumps, the least human
// change and then the least torque change. So a joint whose torque cannot move the task
// force (a zero column of P; for a force task: a joint whose axis passes through the tool
// origin, UR5e wrist 3 and iiwa joint 7 here) keeps its torque: U = 0 there, and it is not
// at a bound. And without torque limits, when the arm alone can recover the force, the
// answer is the minimum-norm change -pinv(Pk) dF0, robot_first's.

TEST(ExamplesOptimal, JointThatCannotMoveTheForceKeepsItsTorque) {
  for (const Example& e : {ur5e_push(), ur5e_wrist_limits(), panda_wrench(), iiwa14_two_locked()}) {
    SCOPED_TRACE(e.file);
    const Reference r = reference(e);
    const json j = solve_json(kExamples + "/" + e.file);
    ASSERT_TRUE(j.contains("faults"));
    for (std::size_t n = 0; n < e.faults.size(); ++n) {
      const FaultReference f = fault_reference(e, r, e.faults[n]);
      const json& opt = j["faults"][n]["strategies"]["optimal"];
      for (Eigen::Index k = 0; k < r.p.cols(); ++k) {
        if (f.locked[static_cast<std::size_t>(k)] || r.p.col(k).norm() > 1e-12 * r.p.norm()) continue;
        EXPECT_NEAR(opt["torque_change"][static_cast<std::size_t>(k)].get<double>(), 0.0, 1e-9)
            << "fault " << n << ": joint " << k + 1 << " has no force column, yet its torque changes";
        EXPECT_FALSE(opt["active"]["joints"][static_cast<std::size_t>(k)].get<bool>()) << "joint " << k + 1;
      }
    }
  }
}

TEST(ExamplesOptimal, WithoutLimitsTheChangeIsTheMinimumNormOne) {
  const fs::path dir = scratch_dir("min_norm");
  const fs::path none = dir / "none.yaml";
  std::ofstream(none) << replace_once(read_file(kExamples + "/ur5e_wrist_limits.yaml"), "  force: [50, -50, 20]\n",
                                      "  force: [50, -50, 20]\n  torque_limit: none\n");
  const json j = solve_json(none.string());
  ASSERT_TRUE(j.contains("faults"));
  const Example e = ur5e_wrist_limits();
  const Reference r = reference(e);
  const FaultReference f = fault_reference(e, r, e.faults[0]);
  const VectorXd u = -f.pk_pinv * f.jump0;  // exact recovery with dh = 0, least ||U||
  const json& opt = j["faults"][0]["strategies"]["optimal"];
  expect_numbers(opt["human_change"], VectorXd::Zero(3), 1e-9, "human_change");
  expect_numbers(opt["torque_change"], with_locked_null(u, f.locked), 1e-7, "torque_change");
  fs::remove_all(dir);
}

// ---- bad inputs no other test file covers (docs/testing.md, "Bad inputs") ----------------------

// The 1-based line of `text` that starts with `start`.
int line_of(const std::string& text, const std::string& start) {
  std::istringstream lines(text);
  int n = 0;
  for (std::string line; std::getline(lines, line);) {
    ++n;
    if (line.rfind(start, 0) == 0) return n;
  }
  ADD_FAILURE() << "no line starts with '" << start << "'";
  return 0;
}

// The URDF example in `dir`/case.yaml with its robot line replaced; the message prefix
// "<path>:<line of robot:>: " an error about the robot starts with.
struct UrdfCase {
  fs::path path;
  std::string prefix;
};

UrdfCase urdf_scenario(const fs::path& dir, const std::string& robot_line) {
  const std::string text = replace_once(
      read_file(kExamples + "/ur5e_urdf_push.yaml"),
      "robot: {urdf: ur-noetic_ur5e.urdf, base: base, tip: tool0}", robot_line);
  const fs::path path = dir / "case.yaml";
  std::ofstream(path) << text;
  return {path, path.string() + ":" + std::to_string(line_of(text, "robot:")) + ": "};
}

TEST(ExamplesBadInput, UrdfTipLinkThatDoesNotExist) {
  const fs::path dir = scratch_dir("bad_tip");
  const UrdfCase c = urdf_scenario(dir, "robot: {urdf: " + kUr5eUrdf + ", base: base, tip: tool_9}");
  expect_cli_error({"solve", c.path.string(), "--format", "json"},
                   {c.prefix + "robot: " + kUr5eUrdf + ": unknown tip link 'tool_9'", "tool0"});
  fs::remove_all(dir);
}

TEST(ExamplesBadInput, UrdfBaseLinkThatDoesNotExist) {
  const fs::path dir = scratch_dir("bad_base");
  const UrdfCase c = urdf_scenario(dir, "robot: {urdf: " + kUr5eUrdf + ", base: bass, tip: tool0}");
  expect_cli_error({"solve", c.path.string()}, {c.prefix + "robot: " + kUr5eUrdf + ": unknown base link 'bass'"});
  fs::remove_all(dir);
}

TEST(ExamplesBadInput, UrdfPathThatDoesNotExist) {
  const fs::path dir = scratch_dir("bad_urdf_path");
  // Relative to the scenario's folder, as every URDF path in a scenario.
  const UrdfCase c = urdf_scenario(dir, "robot: {urdf: robots/nope.urdf, base: base, tip: tool0}");
  expect_cli_error({"solve", c.path.string()},
                   {c.prefix + "robot.urdf: URDF 'robots/nope.urdf' not found: looked at '" +
                    (dir / "robots/nope.urdf").string() + "'"});
  fs::remove_all(dir);
}

TEST(ExamplesBadInput, UrdfPathThatIsAFolder) {
  const fs::path dir = scratch_dir("urdf_folder");
  const UrdfCase c = urdf_scenario(dir, "robot: {urdf: " + dir.string() + "}");
  expect_cli_error({"solve", c.path.string()}, {c.prefix + "robot.urdf: " + dir.string() + ": is a directory"});
  fs::remove_all(dir);
}

TEST(ExamplesBadInput, UrdfWithMalformedXml) {
  const fs::path dir = scratch_dir("urdf_xml");
  std::ofstream(dir / "broken.urdf") << "<robot name=\"r\"><link name=\"a\"></robot>\n";
  const UrdfCase c = urdf_scenario(dir, "robot: {urdf: broken.urdf}");
  expect_cli_error({"solve", c.path.string()},
                   {c.prefix + "robot.urdf: " + (dir / "broken.urdf").string() + ": XML does not parse"});
  fs::remove_all(dir);
}

TEST(ExamplesBadInput, NanInQ) {
  const fs::path dir = scratch_dir("nan_q");
  const fs::path path = dir / "case.yaml";
  const std::string text = replace_once(read_file(kExamples + "/ur5e_wrist_limits.yaml"), "q: [0, -100, 100, -90, -90, 0]",
                                        "q: [0, -100, .nan, -90, -90, 0]");
  std::ofstream(path) << text;
  const fs::path out = dir / "out.csv";
  expect_cli_error({"solve", path.string(), "--format", "csv", "--output", out.string()},
                   {path.string() + ":" + std::to_string(line_of(text, "q:")) + ": q[2]: ", ".nan"});
  EXPECT_FALSE(fs::exists(out));
  fs::remove_all(dir);
}

TEST(ExamplesBadInput, SolveCommandLineErrors) {
  const std::string example = kExamples + "/panda_wrench.yaml";
  expect_cli_error({"solve"}, {"scenario is required"});
  expect_cli_error({"solve", example, "--bogus"}, {"--bogus"});
  expect_cli_error({"solve", example, "second.yaml"}, {"second.yaml"});
  expect_cli_error({"solve", example, "--format", "yaml"}, {"yaml"});
  expect_cli_error({"solve", kExamples}, {"is a directory"});
  const fs::path dir = scratch_dir("solve_output");
  const std::string missing = (dir / "no_such_folder" / "out.json").string();
  expect_cli_error({"solve", example, "--format", "json", "--output", missing}, {missing});
  EXPECT_TRUE(fs::is_empty(dir));
  fs::remove_all(dir);
}

TEST(ExamplesBadInput, SolverRejectsBadTasksAtConstruction) {
  using ftforce::Component;
  const ftforce::Chain ur5e = ftforce::robots::ur5e();
  auto message = [&](const ftforce::ForceTask& task, const ftforce::SolverOptions& options = {}) -> std::string {
    try {
      ftforce::Solver solver(ur5e, task, options);
      return "";
    } catch (const std::invalid_argument& e) {
      return e.what();
    }
  };
  ftforce::ForceTask task;
  EXPECT_EQ(message(task), "");  // the default task is valid
  task.components.clear();
  EXPECT_NE(message(task).find("components: the list is empty"), std::string::npos) << message(task);
  task.components = {Component::Fy, Component::Fx};
  EXPECT_NE(message(task).find("order fx fy fz mx my mz"), std::string::npos) << message(task);
  task.components = {Component::Fx, Component::Fx};
  EXPECT_NE(message(task).find("distinct"), std::string::npos) << message(task);
  task = {};
  task.joints = {0, 6};
  EXPECT_NE(message(task).find("joint 7 is out of range 1..6"), std::string::npos) << message(task);
  task.joints = {-1, 2};
  EXPECT_NE(message(task).find("out of range"), std::string::npos) << message(task);
  task.joints = {2, 1};
  EXPECT_NE(message(task).find("distinct and increasing"), std::string::npos) << message(task);
  task.joints = {1, 1};
  EXPECT_NE(message(task).find("distinct and increasing"), std::string::npos) << message(task);
  task = {};
  for (const double bad : {0.0, 1.0, -1e-3, kNaN}) {
    task.rank_tolerance = bad;
    EXPECT_NE(message(task).find("rank_tolerance"), std::string::npos) << bad;
  }
  task = {};
  ftforce::SolverOptions options;
  for (const double bad : {0.0, -1.0, kNaN}) {
    options.jump_tolerance = bad;
    EXPECT_NE(message(task, options).find("jump_tolerance"), std::string::npos) << bad;
  }
  options = {};
  for (const double bad : {-1e-9, kNaN, std::numeric_limits<double>::infinity()}) {
    options.tie_tolerance = bad;
    EXPECT_NE(message(task, options).find("tie_tolerance"), std::string::npos) << bad;
  }
  options = {};
  options.torque_min = ftforce::TaskJointVector::Constant(6, -1.0);
  options.torque_max = ftforce::TaskJointVector::Constant(6, 1.0);
  options.torque_min[4] = kNaN;
  EXPECT_NE(message(task, options), "") << "NaN torque limit";
}

TEST(ExamplesBadInput, SetStateRejectsBadVectorsAndForgetsTheOldState) {
  using ftforce::Status;
  ftforce::ForceTask task;
  ftforce::Solver solver(ftforce::robots::ur5e(), task);
  ftforce::Cooperation good;
  good.q = vec({0, -100 * kDeg, 100 * kDeg, -90 * kDeg, -90 * kDeg, 0});
  good.manipulator_force = vec({50, -50, 20});
  good.human_force = vec({5, -5, 2});
  good.human_min = vec({-10, -10, -10});
  good.human_max = vec({10, 10, 10});
  ASSERT_EQ(solver.set_state(good), Status::Ok);
  ftforce::Result out;
  ASSERT_GE(static_cast<int>(solver.solve(ftforce::FaultSet{1}, ftforce::Strategy::Optimal, out)), 0);

  struct Bad {
    const char* what;
    ftforce::Cooperation state;
  };
  std::vector<Bad> cases;
  auto add = [&](const char* what, auto change) {
    ftforce::Cooperation s = good;
    change(s);
    cases.push_back({what, s});
  };
  add("NaN in the manipulator force", [](ftforce::Cooperation& s) { s.manipulator_force[1] = kNaN; });
  add("inf in the manipulator force", [](ftforce::Cooperation& s) { s.manipulator_force[2] = kInf; });
  add("manipulator force of the wrong size", [](ftforce::Cooperation& s) { s.manipulator_force = vec({1, 2}); });
  add("inf in the human force", [](ftforce::Cooperation& s) { s.human_force[0] = -kInf; });
  add("human force of the wrong size", [](ftforce::Cooperation& s) { s.human_force = vec({1, 2, 3, 4}); });
  add("human min of the wrong size", [](ftforce::Cooperation& s) { s.human_min = vec({-1, -1}); });
  add("NaN in the human max", [](ftforce::Cooperation& s) { s.human_max[2] = kNaN; });
  add("no force and torques of the wrong size", [](ftforce::Cooperation& s) {
    s.manipulator_force.resize(0);
    s.torque = ftforce::TaskJointVector::Zero(5);
  });
  add("no force and NaN in the torques", [](ftforce::Cooperation& s) {
    s.manipulator_force.resize(0);
    s.torque = ftforce::TaskJointVector::Zero(6);
    s.torque[3] = kNaN;
  });
  add("inf in q", [](ftforce::Cooperation& s) { s.q[4] = kInf; });
  for (const Bad& c : cases) {
    EXPECT_EQ(solver.set_state(c.state), Status::InvalidInput) << c.what;
    EXPECT_FALSE(solver.has_state()) << c.what;
    // The state before is forgotten: solving now is an error, not an answer for the old state.
    EXPECT_EQ(solver.solve(ftforce::FaultSet{1}, ftforce::Strategy::RobotFirst, out), Status::NoState) << c.what;
    ASSERT_EQ(solver.set_state(good), Status::Ok);
  }
  // Infinite human limits are allowed (no bound); a min of +inf above a finite max is not.
  ftforce::Cooperation open = good;
  open.human_min = ftforce::TaskVector::Constant(3, -kInf);
  open.human_max = ftforce::TaskVector::Constant(3, kInf);
  EXPECT_EQ(solver.set_state(open), Status::Ok);
  open.human_min[0] = kInf;
  open.human_max[0] = 5.0;
  EXPECT_EQ(solver.set_state(open), Status::InvalidInput);
}

}  // namespace
