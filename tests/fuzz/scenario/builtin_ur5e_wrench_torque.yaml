# ur5e, full wrench in the base frame, torques given, torque limits {min, max}, prefer human.
robot: ur5e
angle_unit: rad
q: [0.1, -1.2, 1.4, -1.7, -1.57, 0.3]
task:
  frame: base
  components: [fx, fy, fz, mx, my, mz]
  joints: [shoulder_pan_joint, 2, elbow_joint, 4, 5, wrist_3_joint]
manipulator:
  torque: [1, -20, 8, 0.5, 0.2, 0.1]
  torque_limit: {min: [-150, -150, -150, -28, -28, -28], max: [150, 150, 150, 28, 28, .inf]}
human:
  force: [1, 2, 3, 0.1, 0.2, 0.3]
  limit: {min: [-10, -10, -10, -1, -1, -.inf], max: [10, 10, 10, 1, 1, .inf]}
faults: [[shoulder_pan_joint], [3, 4], [1, 2, 3, 4, 5, 6]]
strategies: [optimal, robot_first]
prefer: human
gravity: true
