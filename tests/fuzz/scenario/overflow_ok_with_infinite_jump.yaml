# Finite forces so large that |dF| overflows: once "ok" with final_jump_norm = inf; now invalid_input.
robot: planar3
angle_unit: deg
q: [25, 90, 80]
manipulator:
  force: [1e300, 1e300, 0]
human:
  force: [0, 0, 0]
  limit: [.inf, .inf, 0]
faults: [[2]]
