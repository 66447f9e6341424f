# The built-in KUKA LBR iiwa 14 holding [20, -10, 40] N (tool frame) with all 7 joints,
# the human [5, 5, 10] N. Two joints lock together, in two separate fault cases: the two
# big pitch joints 2 and 4, then joints 3 and 5.
# The built-in iiwa14 has no link masses, so the torque limits (320, 320, 176, 176, 110,
# 40, 40 N m) bound tau + U (`torque_bound: task`), not the motor torque with gravity.
# Shows: several joints locked at once (each fault set is a list of joints), and limits
# that bind. With 2 and 4 locked, only the roll joints 1, 3, 5 and the wrist are left:
# robot_first and human_first recover the force but ask up to 456 N m of joint 3 (limit
# 176) and 207 N m of joint 5 (limit 110): status over_torque_limit. optimal stays within the
# limits, with the human at its limit, and leaves a jump of about 13 N. With 3 and 5
# locked the arm recovers the force within its limits.
# Run: ftforce solve examples/scenarios/iiwa14_two_locked.yaml
robot: iiwa14
angle_unit: deg
q: [10, 35, -15, -70, 20, 55, -30]
task: {frame: tool, components: [fx, fy, fz], joints: [1, 2, 3, 4, 5, 6, 7]}
manipulator:
  force: [20, -10, 40]
human:
  force: [5, 5, 10]
  limit: [15, 15, 20]
faults:
  - [2, 4]
  - [3, 5]
strategies: [robot_first, human_first, optimal]
