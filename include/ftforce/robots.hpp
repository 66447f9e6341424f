// ftforce/robots.hpp — the built-in robot models, each from a published source.
// Room: model layer (data only). The numbers and their sources are in src/robots.cpp and
// docs/robots.md.
#pragma once

#include "ftforce/chain.hpp"

#include <string>
#include <vector>

namespace ftforce::robots {

/// The paper's 3-DOF planar arm (Table 1), standard DH, d = 0.05 m, a = 0.5/0.4/0.3 m.
Chain planar3();
/// PUMA 560, Corke's mdl_puma560 (standard DH, d1 = 0, exact values) with Armstrong/Corke dynamics.
Chain puma560();
/// UR5e, Universal Robots' standard DH, masses and centres of mass, torque limits 150 x3 / 28 x3 N m.
Chain ur5e();
/// Franka Emika Panda, Franka's modified DH ending at the flange (link 8), limits and inertials.
Chain panda();
/// KUKA LBR iiwa 14 R820, modified DH (KST toolbox) to the flange, joint and torque limits.
Chain iiwa14();

/// Names accepted by `by_name`, in listing order.
const std::vector<std::string>& names();
/// The built-in robot with that name; throws std::invalid_argument listing the valid names.
Chain by_name(const std::string& name);

}  // namespace ftforce::robots
