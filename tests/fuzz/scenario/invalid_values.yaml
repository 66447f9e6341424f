robot:
  convention: modified
  joints:
    - {type: prismatic, a: 0, alpha: 0, d: 1}
    - {type: revolute, a: '0.5', alpha: .nan, d: 0, com: [0, 0]}
angle_unit: rad
q: [.inf, 1]
task: {frame: world, components: [fz, fx], joints: [2, 2]}
manipulator: {force: [1, 2, 3], torque: [1, 2]}
human: {force: [1, 2, 3], limit: [-1, 2, 3]}
faults: [[], [9]]
strategies: []
gravity: yes please
