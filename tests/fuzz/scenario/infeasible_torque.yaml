# The pre-fault torque breaks its limit: optimal answers infeasible_before_fault.
robot: ur5e
angle_unit: deg
q: [0, -90, 90, -90, -90, 0]
task:
  joints: [1, 2, 3]
manipulator:
  force: [400, 0, 300]
  torque_limit: [1, 1, 1]
human:
  force: [0, 0, 0]
  limit: [50, 50, 50]
faults: [[2]]
