# The paper's Case I (paper_case1.yaml) in time: the planar 3R arm holds a 2-D force with
# three joints, a redundant task. When joint 2 loses its torque the arm has a self-motion and
# no equilibrium of its own; the controller's null-space stabilisation (on by default for
# redundant tasks) holds it. The paper's least-squares dF0 does not describe this case well
# (docs/simulation.md: the jump is 1.32 x |dF0| and the compensation leaves most of it).
# The arm has no inertials: the simulation gives each link a light 0.1 kg (a warning says so).
# Run: ftforce simulate examples/scenarios/simulate_case1_redundant.yaml --summary --format json
# Run: ftforce solve examples/scenarios/simulate_case1_redundant.yaml (the static numbers)
robot: planar3
angle_unit: deg
q: [25, 90, 80]
task:
  frame: tool
  components: [fx, fy, fz]
  joints: [1, 2, 3]
manipulator:
  force: [45, 70, 0]
human:
  force: [5, 10, 0]
  limit: {min: [-20, -20, 0], max: [20, 20, 0]}
faults:
  - [2]
gravity: false
simulation:
  duration: 1.5
  gravity: false
  hold: {type: point, stiffness: 1.0e8, damping_ratio: 1.0}
  fault: {joints: [2], at: 0.5, kind: task_torque_loss}
  detection_delay: 0.01
  strategy: robot_first
  human: {reaction_time: 0.2, time_constant: 0.1}
  controller: {null_space: true, null_stiffness: 500, null_damping: 20}
