// tests/support/scenarios.hpp — scenario texts that several test files start from.
#pragma once

#include <string>

namespace ftforce::test {

/// The paper's Case II as a scenario file (PUMA 560, joints 1-3, forces in the tool frame),
/// without faults or strategies: each test appends its own.
inline const std::string kCase2Yaml =
    "robot: puma560\n"
    "angle_unit: deg\n"
    "q: [25, 60, 10, 0, 0, 0]\n"
    "task:\n"
    "  frame: tool\n"
    "  components: [fx, fy, fz]\n"
    "  joints: [1, 2, 3]\n"
    "manipulator:\n"
    "  force: [45, 70, 5]\n"
    "human:\n"
    "  force: [5, 10, 5]\n"
    "  limit: [20, 20, 20]\n";

}  // namespace ftforce::test
