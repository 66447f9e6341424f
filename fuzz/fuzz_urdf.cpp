// fuzz/fuzz_urdf.cpp — libFuzzer target: URDF text through ftforce::urdf::load_string
// (tinyxml + urdfdom + the chain extraction of src/urdf.cpp), and every chain that loads
// through what a user runs next: forward kinematics, the Jacobian in both frames and, with
// inertials, the gravity torque, at three poses. Each input is loaded with the default
// links, with the last link written as tip, and with the second link as base and the last
// as tip (mimic fingers, side bases and branched trees only load with explicit links).
//
// A bug is: an exception other than std::runtime_error / std::invalid_argument escaping
// load_string, any exception from the kinematics (the inputs are valid), a crash or
// sanitizer report, a hang, or a broken invariant below (a one-line
// "fuzz_urdf: invariant: ..." on stderr, then __builtin_trap()).
//
// Invariants: the error names the source; a loaded chain has 1..kMaxDof joints with
// distinct names; loading again with the base and tip links the first load reported gives
// the same chain; FK, Jacobians and G(q) are finite; the tool rotation is orthonormal; the
// tool-frame Jacobian is the base-frame one rotated; the Jacobian matches central finite
// differences of the tool pose and G(q) those of the potential energy. The numeric checks
// need magnitudes where doubles cannot overflow (lengths and masses below ~1e60).
//
// No finding of docs/testing.md is open for this target (3, 5, 7 and 8 are fixed, their
// inputs are seeds; 6 is urdfdom's leak, suppressed below). FTFORCE_FUZZ_ONE_LINE=1 also
// checks that errors are one line.
#include "ftforce/input.hpp"
#include "ftforce/kinematics.hpp"
#include "ftforce/urdf.hpp"

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <optional>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

#define FTFORCE_FUZZ_TARGET "fuzz_urdf"  // the name invariant.hpp prints
#include "invariant.hpp"

namespace {

constexpr std::size_t kMaxInput = 64 * 1024;
// The same cap as the file readers' (ftforce/input.hpp): an input the CLI would refuse to
// read is not one the loaders need to survive.
static_assert(kMaxInput <= ftforce::kDefaultMaxInputBytes);
constexpr const char* kSource = "fuzz.urdf";
constexpr double kMaxMagnitude = 1e60;

std::string number(double v) {
  std::ostringstream out;
  out.precision(17);
  out << v;
  return out.str();
}

void check_error(const std::exception& e) {
  const std::string what = e.what();
  FUZZ_CHECK(what.rfind(kSource, 0) == 0, what);
  static const bool one_line = std::getenv("FTFORCE_FUZZ_ONE_LINE") != nullptr;
  if (one_line) FUZZ_CHECK(what.find_first_of("\r\n") == std::string::npos, what);
}

// Lengths the chain can reach at q: every fixed translation, prismatic travel, centres of mass.
double length_scale(const ftforce::Chain& chain, const Eigen::VectorXd& q) {
  double l = 1.0 + chain.base().translation().norm() + chain.tool().translation().norm();
  for (int i = 0; i < chain.dof(); ++i) {
    const ftforce::Joint& j = chain.joint(i);
    l += j.before.translation().norm() + j.after.translation().norm();
    if (j.type == ftforce::JointType::Prismatic) l += std::abs(q[i] + j.offset);
    if (j.inertial) l += j.inertial->com.norm();
  }
  return l;
}

double total_mass(const ftforce::Chain& chain) {
  double m = 0.0;
  for (const ftforce::Joint& j : chain.joints()) m += j.inertial ? j.inertial->mass : 0.0;
  return m;
}

// V(q) = -sum m_k g . c_k: G = dV/dq (kinematics.hpp).
double potential(const ftforce::Chain& chain, const ftforce::Kinematics& fk) {
  double v = 0.0;
  for (int i = 0; i < chain.dof(); ++i) {
    const ftforce::Joint& j = chain.joint(i);
    if (j.inertial) v -= j.inertial->mass * chain.gravity().dot(fk.link[static_cast<std::size_t>(i)] * j.inertial->com);
  }
  return v;
}

Eigen::Vector3d vee(const Eigen::Matrix3d& s) { return {s(2, 1), s(0, 2), s(1, 0)}; }

void check_pose(const ftforce::Chain& chain, const Eigen::VectorXd& q) {
  using namespace ftforce;
  const int n = chain.dof();
  Kinematics fk;
  forward_kinematics(chain, q, fk);
  Jacobian jb, jt;
  jacobian(chain, fk, Frame::Base, jb);
  jacobian(chain, fk, Frame::Tool, jt);
  FUZZ_CHECK(fk.dof == n && jb.cols() == n && jt.cols() == n);
  // The convenience forms give the same numbers (they only add checks).
  const Transform pose = tool_pose(chain, q);
  FUZZ_CHECK((pose.matrix().array() == fk.tool.matrix().array()).all() || !fk.tool.matrix().allFinite());
  const Jacobian jb2 = jacobian(chain, q, Frame::Base);
  FUZZ_CHECK((jb2.array() == jb.array()).all() || !jb.allFinite());
  JointVector g;
  if (chain.has_inertials()) {
    gravity_torque(chain, fk, g);
    const JointVector g2 = gravity_torque(chain, q);
    FUZZ_CHECK(g.size() == n && ((g2.array() == g.array()).all() || !g.allFinite()));
  }

  const double l = length_scale(chain, q);
  const double mass = total_mass(chain);
  if (!(l < kMaxMagnitude && mass < kMaxMagnitude)) return;  // overflow is the data's, not a bug

  FUZZ_CHECK(fk.tool.matrix().allFinite(), "tool pose finite");
  FUZZ_CHECK(jb.allFinite() && jt.allFinite(), "Jacobian finite");
  const Eigen::Matrix3d r = fk.tool.linear();
  FUZZ_CHECK((r.transpose() * r - Eigen::Matrix3d::Identity()).norm() < 1e-8, "tool rotation orthonormal");
  // Tool frame = base frame rotated by R^T, same reference point.
  const double jscale = 1.0 + jb.norm();
  FUZZ_CHECK((jt.topRows<3>() - r.transpose() * jb.topRows<3>()).norm() <= 1e-9 * jscale &&
                 (jt.bottomRows<3>() - r.transpose() * jb.bottomRows<3>()).norm() <= 1e-9 * jscale,
             "tool-frame Jacobian = R^T base-frame Jacobian");

  // Central differences: J's columns and G.
  const double h = 1e-5;
  const double v0 = chain.has_inertials() ? potential(chain, fk) : 0.0;
  for (int i = 0; i < n; ++i) {
    Eigen::VectorXd qp = q, qm = q;
    qp[i] += h;
    qm[i] -= h;
    // The step actually taken: at |q| ~ 1e10 (a midpoint of huge limits) q +- h rounds.
    const double step = qp[i] - qm[i];
    if (!(step > 0.0)) continue;
    Kinematics fp, fm;
    forward_kinematics(chain, qp, fp);
    forward_kinematics(chain, qm, fm);
    const Eigen::Vector3d v = (fp.tool.translation() - fm.tool.translation()) / step;
    const Eigen::Matrix3d dr = (fp.tool.linear() - fm.tool.linear()) / step;
    const Eigen::Vector3d w = vee(0.5 * (dr * r.transpose() - r * dr.transpose()));
    const double tol = 1e-5 * l;
    if ((v - jb.block<3, 1>(0, i)).norm() > tol || (w - jb.block<3, 1>(3, i)).norm() > 1e-5) {
      violated("Jacobian column matches finite differences",
               "joint " + std::to_string(i + 1) + ": |dv| = " + number((v - jb.block<3, 1>(0, i)).norm()) +
                   ", |dw| = " + number((w - jb.block<3, 1>(3, i)).norm()) + ", length scale " + number(l));
    }
    if (chain.has_inertials()) {
      const double dv = (potential(chain, fp) - potential(chain, fm)) / step;
      const double gtol = 1e-5 * (1.0 + mass * chain.gravity().norm() * l) + 1e-9 * std::abs(v0);
      if (std::abs(dv - g[i]) > gtol) {
        violated("G(q) = dV/dq", "joint " + std::to_string(i + 1) + ": G = " + number(g[i]) + ", dV/dq = " +
                                     number(dv) + ", tolerance " + number(gtol));
      }
    }
  }
}

// Three poses: zero, the middle of the position range, and an alternating spread; all
// clamped into the joint's range.
Eigen::VectorXd pose(const ftforce::Chain& chain, int which) {
  Eigen::VectorXd q(chain.dof());
  for (int i = 0; i < chain.dof(); ++i) {
    const ftforce::Joint& j = chain.joint(i);
    double v = 0.0;
    if (which == 1) {
      v = std::isfinite(j.q_min) && std::isfinite(j.q_max) ? j.q_min / 2 + j.q_max / 2 : 0.5;
    } else if (which == 2) {
      v = (i % 2 == 0 ? 1.3 : -0.7) * (1.0 + 0.1 * i);
    }
    q[i] = std::clamp(v, j.q_min, j.q_max);
  }
  return q;
}

// Link names as written (`<link name="...">`), by a plain text scan: the candidates for
// explicit base and tip links (mimic fingers, side bases and branches only load with them).
std::vector<std::string> link_names(const std::string& xml) {
  std::vector<std::string> names;
  const std::string open = "<link name=\"";
  for (std::size_t at = xml.find(open); at != std::string::npos && names.size() < 64; at = xml.find(open, at + 1)) {
    const std::size_t begin = at + open.size();
    const std::size_t end = xml.find('"', begin);
    if (end == std::string::npos) break;
    names.push_back(xml.substr(begin, end - begin));
  }
  return names;
}

// One load with these options; the chain's checks when it loads.
void load_and_check(const std::string& xml, const ftforce::urdf::Options& options) {
  std::optional<ftforce::urdf::LoadReport> loaded;
  try {
    loaded.emplace(ftforce::urdf::load_string(xml, options, kSource));
  } catch (const std::invalid_argument& e) {
    check_error(e);
    return;
  } catch (const std::runtime_error& e) {
    check_error(e);
    return;
  }
  const ftforce::urdf::LoadReport& report = *loaded;
  const ftforce::Chain& chain = report.chain;
  FUZZ_CHECK(chain.dof() >= 1 && chain.dof() <= ftforce::kMaxDof);
  FUZZ_CHECK(!report.base_link.empty() && !report.tip_link.empty() && report.base_link != report.tip_link);
  FUZZ_CHECK(options.base_link.empty() || options.base_link == report.base_link);
  FUZZ_CHECK(options.tip_link.empty() || options.tip_link == report.tip_link);
  for (int i = 0; i < chain.dof(); ++i) {
    for (int k = 0; k < i; ++k) FUZZ_CHECK(chain.joint(i).name != chain.joint(k).name, "joint names distinct");
  }

  // The links this load used, given explicitly, give the same chain.
  if (options.base_link.empty() || options.tip_link.empty()) {
    std::optional<ftforce::urdf::LoadReport> reloaded;
    try {
      reloaded.emplace(ftforce::urdf::load_string(xml, {report.base_link, report.tip_link}, kSource));
    } catch (const std::exception& e) {
      violated("reloading with the reported base and tip links succeeds", e.what());
    }
    const ftforce::urdf::LoadReport& again = *reloaded;
    FUZZ_CHECK(again.chain.dof() == chain.dof() && again.base_link == report.base_link &&
               again.tip_link == report.tip_link);
    for (int i = 0; i < chain.dof(); ++i) FUZZ_CHECK(again.chain.joint(i).name == chain.joint(i).name);
    FUZZ_CHECK(again.chain.has_inertials() == chain.has_inertials());
    FUZZ_CHECK((again.chain.tool().matrix().array() == chain.tool().matrix().array()).all(), "same tool transform");
  }

  for (int which = 0; which < 3; ++which) check_pose(chain, pose(chain, which));
}

}  // namespace

// urdfdom (Debian's liburdfdom_model, not instrumented, not ours) leaks the links of a
// model it rejects when their joints form a cycle (a -> b -> a: each link holds its
// children by shared_ptr, and parseURDF drops the model without breaking the cycle).
// LeakSanitizer reports it at exit; it is not an ftforce bug, so it is suppressed here,
// by module, for urdfdom only: leaks whose stack holds no frame of ours still report.
extern "C" const char* __lsan_default_suppressions() { return "leak:liburdfdom_model.so\n"; }

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  if (size > kMaxInput || size > ftforce::max_input_bytes()) return 0;
  const std::string xml(reinterpret_cast<const char*>(data), size);
  // The defaults, then the last link written as tip, then the second one as base as well.
  load_and_check(xml, {});
  const std::vector<std::string> links = link_names(xml);
  if (links.size() >= 2) load_and_check(xml, {"", links.back()});
  if (links.size() >= 3) load_and_check(xml, {links[1], links.back()});
  return 0;
}
