# The paper's Case II with joint 2 braked instead of losing its torque: the brake carries a
# reaction torque, so the jump at the fault is a fraction of the torque loss's (about a
# quarter with this brake and hold, docs/simulation.md), but the compensation computed from
# the paper's model then fights the brake and the force ends far from the strategy's.
# Run: ftforce simulate examples/scenarios/simulate_case2_brake.yaml --summary --format json
# Run: ftforce solve examples/scenarios/simulate_case2_brake.yaml (the static numbers)
robot: puma560
angle_unit: deg
q: [25, 60, 10, 0, 0, 0]
task:
  frame: tool
  components: [fx, fy, fz]
  joints: [1, 2, 3]
manipulator:
  force: [45, 70, 5]
human:
  force: [5, 10, 5]
  limit: [20, 20, 20]
faults:
  - [2]
strategies: [robot_first]
simulation:
  duration: 1.5
  gravity: true
  hold: {type: point, stiffness: 1.0e8, damping_ratio: 1.0}
  fault: {joints: [2], at: 0.5, kind: brake, brake: {stiffness: 1.0e6, damping_ratio: 1.0}}
  detection_delay: 0.01
  strategy: robot_first
  human: {reaction_time: 0.2, time_constant: 0.1}
