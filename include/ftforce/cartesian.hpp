// ftforce/cartesian.hpp — poses in Cartesian terms, as users write them: the TCP's position
// and a unit quaternion in ROS order (x, y, z, w), one pose as text or many as CSV rows,
// and many poses solved by inverse kinematics on several threads.
// Room: ik (set-up and batch work: allocates, throws std::invalid_argument with one line
// naming the input and the problem). Reads ik, number, input; the front ends (`ftforce ik`,
// `ftforce.ik`, Cartesian sweeps) share it so they read and refuse the same text.
#pragma once

#include "ftforce/ik.hpp"

#include <Eigen/Geometry>

#include <array>
#include <atomic>
#include <cstddef>
#include <istream>
#include <string>
#include <vector>

namespace ftforce::cartesian {

/// How far a given quaternion's norm may be from 1 before it is an error rather than
/// normalised: values printed to 4 decimals (0.7071, 0, 0, 0.7071) are meant as unit ones.
inline constexpr double kQuaternionNormTolerance = 1e-3;

/// The rotation of quaternion (x, y, z, w), normalised; std::invalid_argument "<where> is
/// not a unit quaternion (norm N)" when a value is not finite or the norm is off by more
/// than kQuaternionNormTolerance.
[[nodiscard]] Eigen::Quaterniond unit_quaternion(double x, double y, double z, double w, const std::string& where);

/// The pose at `position` with `orientation` (identity rotation when the quaternion is
/// absent, for position-only targets).
[[nodiscard]] Transform pose(const Eigen::Vector3d& position, const Eigen::Quaterniond& orientation);

/// A pose as text: "x,y,z,qx,qy,qz,qw" (m, unit quaternion), or "x,y,z" when
/// `position_only`. `option` names it in messages ("--pose value 4 'a' is not a number").
[[nodiscard]] Transform parse_pose(const std::string& text, bool position_only, const std::string& option);

/// Poses read from CSV rows.
struct PoseRows {
  bool has_t = false;           ///< a first column t
  bool has_orientation = false; ///< the columns qx,qy,qz,qw follow x,y,z
  std::vector<double> t;        ///< when has_t
  std::vector<Transform> poses; ///< identity rotations when !has_orientation
  /// Each row's x, y, z, qx, qy, qz, qw as written (the quaternion (0, 0, 0, 1) when
  /// !has_orientation): what a row echoes, where `poses` holds the normalised rotation.
  std::vector<std::array<double, 7>> values;
};

/// What a pose CSV may hold.
struct PoseCsvFormat {
  bool allow_t = false;              ///< a first column t is accepted
  bool orientation_required = true;  ///< the header must have qx,qy,qz,qw
  bool orientation_allowed = true;   ///< the header may have qx,qy,qz,qw
};

/// Reads a pose CSV: a header `[t,]x,y,z[,qx,qy,qz,qw]`, then one pose per line (blank
/// lines skipped, CRLF accepted). `name` names it in messages ("NAME:LINE: qw ..."). At
/// least one pose.
[[nodiscard]] PoseRows parse_pose_csv(std::istream& in, const std::string& name, const PoseCsvFormat& format);
/// The same from a file, read whole under the input cap (ftforce/input.hpp).
[[nodiscard]] PoseRows read_pose_csv(const std::string& file, const PoseCsvFormat& format);

/// Several targets solved on `threads` threads (0: the machine's cores), one IkSolver per
/// thread, each pose from `seeds[k]` (seeds.size() == targets.size()), `seeds[0]` for all
/// (size 1) or the middle of the joint ranges (empty). The answers do not depend on the
/// thread count (each solve is one seeded sequence; see IkOptions for what a time budget
/// changes). A set `stop` flag makes the remaining poses InvalidInput with attempts 0;
/// returns the answers in target order.
[[nodiscard]] std::vector<IkResult> solve_all(const Chain& chain, const IkOptions& options,
                                              const std::vector<Transform>& targets,
                                              const std::vector<Eigen::VectorXd>& seeds, int threads = 0,
                                              const std::atomic<bool>* stop = nullptr);

}  // namespace ftforce::cartesian
