# Inline standard DH without masses (gravity defaults to false), rad, two components.
robot:
  convention: standard
  joints:
    - {type: revolute, a: 1.0, alpha: 0, d: 0}
    - {type: revolute, a: 0.8, alpha: 0, d: 0}
angle_unit: rad
q: [0.3, 1.1]
task:
  components: [fx, fy]
manipulator:
  torque: [2.0, -1.0]
human:
  force: [0.5, -0.5]
  limit: {min: [-3, -.inf], max: [3, 1]}
faults: [[1, 2], [joint2]]
strategies: [optimal]
prefer: human
