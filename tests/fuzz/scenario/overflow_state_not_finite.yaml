# Finite DH lengths and forces whose products overflow: once set_state ok with tau = inf,
# NaN answers from the paper's strategies; now invalid_input from set_state.
robot:
  convention: standard
  joints:
    - {type: revolute, a: 1e200, alpha: 0, d: 0}
    - {type: revolute, a: 1e200, alpha: 0, d: 0}
angle_unit: rad
q: [0.3, 0.2]
task: {components: [fx, fy]}
manipulator: {force: [1e200, 1]}
human: {force: [0, 0], limit: none}
faults: [[1]]
