// ftforce/urdf.hpp — a serial Chain from a URDF file, read through urdfdom.
// Room: model layer (I/O side). Depends on chain.hpp; urdfdom is a private dependency.
//
// What is read
//   * The serial path from a base link to a tip link. Only revolute, continuous and
//     prismatic joints become Chain joints; fixed joints are folded into the transforms:
//     those before the first moving joint into its `before` (Chain::base() stays identity),
//     those between two moving joints into the next joint's `before`, those after the last
//     one into Chain::tool(). Floating and planar joints on the path are errors.
//   * The base link need not be an ancestor of the tip: it may hang beside the chain as
//     long as only fixed joints lie between it and the common ancestor (the UR files'
//     `base` link). The chain is then expressed in the base link's frame.
//   * Every joint's motion frame has its z axis along the (normalised) URDF axis:
//     before = (folded fixed transforms) * origin * R_align, after = R_align^T, where
//     R_align maps z onto the axis. So the link frame of joint i is exactly the URDF child
//     link frame. A zero axis is an error; any other finite one is a direction, however
//     small or large its components.
//   * Limits: lower/upper -> q_min/q_max for revolute and prismatic joints (continuous:
//     none); effort -> torque_min = -effort, torque_max = effort. effort="0" (published
//     files use it for "unspecified") gives no torque limit and a warning. A revolute or
//     prismatic joint without <limit> (not allowed by the URDF spec, refused by urdfdom)
//     is accepted with a warning and no position or torque limits.
//   * Inertials: each moving joint's body is its child link plus every link attached to
//     it by fixed joints only (e.g. panda_link8 and panda_hand after panda_joint7). Their
//     <inertial>s are merged in the child link frame (mass-weighted centre of mass,
//     parallel-axis theorem); links of a body without <inertial> count as massless. A
//     <mass> (of any link) must be a finite number >= 0 as urdfdom reads it. If a
//     body has no <inertial> at all, the chain gets no inertials (Chain::has_inertials()
//     is false) and a warning says so. Mass beyond moving joints that are not on the path
//     (fingers, links beyond the tip) is not included; a warning names those joints.
//   * <mimic> joints off the path are ignored; a mimic joint on the path is an error.
//     Unknown tags are ignored.
//   * Joint names are the URDF's; the chain name is the robot name; the description is
//     "URDF <source>: <base> -> <tip>".
//
// Default links (Options fields left empty)
//   * base: the root link of the tree.
//   * tip: start at the base link's rigid body (the links joined to it by fixed joints)
//     and follow the moving joints down: the moving joints reachable through fixed
//     joints only must be exactly one at each step (otherwise the tip is ambiguous, an
//     error that lists the candidate tip links: the leaf links below the branch). After
//     the last moving joint, the tip is the leaf of the fixed joints that follow it when
//     they form one unbranched path, otherwise the last moving joint's child link (with a
//     warning that lists the fixed frames one could pass as tip instead).
//     Examples: drake_panda_arm -> panda_link8; ur-noetic_ur5e -> tool0; erd_panda ->
//     error (the fingers branch at panda_hand), pass tip panda_link8.
//
// Errors are one line naming the source (the file path or `source_name`) and the problem:
// std::runtime_error for a file that is missing or unreadable or whose XML or URDF does
// not parse, whose links are not one tree from the root (a joint cycle, a link with two
// parent joints), or with a '%' in an attribute value (urdfdom uses some values as a
// printf format, so ftforce refuses them before urdfdom reads the file);
// std::invalid_argument for a request the model cannot satisfy (unknown link, no path,
// more than kMaxDof moving joints, an ambiguous default tip, a bad joint, a bad mass).
// Control characters in names appear escaped in messages and warnings (a newline as
// `\n`, other bytes below 0x20 and 0x7f as `\xNN`); the chain keeps the names as written.
// urdfdom's console output (console_bridge) is captured, never printed: its errors become
// the message, its warnings LoadReport::warnings ("urdfdom: ..."). The swap of
// console_bridge's process-wide output handler is serialised by a lock, so loads may run
// on several threads.
#pragma once

#include "ftforce/bundled.hpp"
#include "ftforce/chain.hpp"

#include <string>
#include <vector>

namespace ftforce::urdf {

struct Options {
  std::string base_link;  ///< empty: the root link
  std::string tip_link;   ///< empty: the default tip described above
};

struct LoadReport {
  Chain chain;
  std::vector<std::string> warnings;  ///< one line each, naming the joint or link
  std::string base_link, tip_link;    ///< the links actually used
};

/// Reads and converts a URDF file. Throws std::runtime_error / std::invalid_argument.
LoadReport load_file(const std::string& path, const Options& options = {});

/// Resolves `name` as a path or a bundled file name (bundled::locate_urdf, relative paths
/// against `base_dir`) and loads it; a bundled file's arm base and tip apply where
/// `options` leaves them empty. `located`, when given, receives where the file was found.
LoadReport load_named(const std::string& name, const Options& options = {}, const std::string& base_dir = "",
                      bundled::LocatedUrdf* located = nullptr);

/// Converts URDF text; `source_name` stands for the file in messages and the description.
LoadReport load_string(const std::string& xml, const Options& options = {},
                       const std::string& source_name = "<string>");

}  // namespace ftforce::urdf
