# Inline standard DH: revolute, prismatic, revolute, with masses and limits.
robot:
  name: std-rpr
  convention: standard
  joints:
    - {type: revolute, a: 0.3, alpha: 90, d: 0.2, offset: 10, q_min: -170, q_max: 170, torque_limit: 80, mass: 2, com: [-0.15, 0, 0]}
    - {name: slide, type: prismatic, a: 0, alpha: -90, theta: 0, offset: 0.1, q_min: 0, q_max: 0.5, torque_limit: {min: -300, max: 200}, mass: 1.5}
    - {type: revolute, a: 0.25, alpha: 0, d: 0, mass: 0.5, com: [0.1, 0, 0.01]}
angle_unit: deg
q: [20, 0.2, -45]
task:
  frame: base
manipulator:
  force: [5, -2, 10]
human:
  force: [1, 1, 1]
  limit: [15, 15, 15]
faults: [[slide], [1, 3]]
