# iiwa14 (no masses), joints by name, symmetric torque limits, moments only.
robot: iiwa14
angle_unit: deg
q: [10, 30, -10, -60, 5, 40, 0]
task:
  frame: tool
  components: [mx, my, mz]
  joints: [iiwa_joint_5, iiwa_joint_6, iiwa_joint_7]
manipulator:
  torque: [1.5, -2, 0.25]
  torque_limit: [110, 40, 40]
human:
  force: [0.1, 0, -0.1]
  limit: [2, 2, .inf]
faults: [[iiwa_joint_6], [5, 7]]
strategies: [human_first]
