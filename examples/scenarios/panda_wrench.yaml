# The built-in Franka Panda holding a full 6-D wrench with all 7 joints: the arm gives
# [10, -5, 20] N and [1, -0.5, 0.3] N m at the flange (tool frame), the human [3, 0, 5] N and
# [0.2, 0, 0] N m, within limits on all six components. Joint 4 (the elbow) locks.
# Shows: moment components (N m) beside forces (N) in one task, and what the paper's
# sequential strategies miss: at this pose (joints 1, 3 and 5 at zero) the six remaining
# joints span only five wrench directions (rank 5 after the fault), so the robot cannot
# recover alone. robot_first then leaves the moments to the human, who saturates;
# human_first saturates the human first and the robot cannot make up the rest. Both leave
# a jump (3.0 and 2.5, N and N m mixed), while optimal, sharing the work between them, brings
# it to zero within all limits (motor torques G + tau + U within 87 / 12 N m).
# Run: ftforce solve examples/scenarios/panda_wrench.yaml --format json
robot: panda
angle_unit: deg
q: [0, -30, 0, -130, 0, 110, 45]
task:
  frame: tool
  components: [fx, fy, fz, mx, my, mz]
  joints: [1, 2, 3, 4, 5, 6, 7]
manipulator:
  force: [10, -5, 20, 1.0, -0.5, 0.3]
human:
  force: [3, 0, 5, 0.2, 0, 0]
  limit: {min: [-10, -10, -15, -2, -2, -1], max: [10, 10, 15, 2, 2, 1]}
faults:
  - [4]
strategies: [robot_first, human_first, optimal]
