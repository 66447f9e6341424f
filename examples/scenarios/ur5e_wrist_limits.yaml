# The built-in UR5e where the 28 N m wrist torque limits decide the answer. The arm holds
# [50, -50, 20] N (tool frame) with all six joints, the human [5, -5, 2] N within +-10 N;
# the shoulder lift (joint 2) locks. Before the fault every motor torque G + tau is within
# its limit (gravity on: UR's link masses).
# Without torque limits (add `torque_limit: none` under `manipulator`) every strategy
# recovers the force exactly: the remaining joints can, but only with wrist torques of
# about 100 N m. robot_first and human_first do so here too, beyond the wrist limits: their
# status is over_torque_limit (torque_violation names the wrists). optimal obeys the limits: wrists 1 and 2 end at -28 and +28 N m, the human
# at its +-10 N limit in every component, and a final jump of about 23 N remains. This is
# the smallest jump the limits allow, and it is larger than the unconstrained optimum (zero).
# Run: ftforce solve examples/scenarios/ur5e_wrist_limits.yaml
robot: ur5e
angle_unit: deg
q: [0, -100, 100, -90, -90, 0]
task: {frame: tool, components: [fx, fy, fz], joints: [1, 2, 3, 4, 5, 6]}
manipulator:
  force: [50, -50, 20]
human:
  force: [5, -5, 2]
  limit: [10, 10, 10]
faults:
  - [2]
strategies: [robot_first, human_first, optimal]
