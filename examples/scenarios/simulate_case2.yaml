# The paper's Case II (paper_case2.yaml) in time: the PUMA 560 at q = [25, 60, 10, 0, 0, 0]
# deg holds [45, 70, 5] N with the human's [5, 10, 5] N; joint 2 loses its task torque at
# 0.5 s, the controller compensates 10 ms later (robot first), the human reacts after 0.2 s.
# The tool point is held by a ball joint (hold: point): at this pose q5 = 0, the wrist is
# singular and a weld would not let the joint torques fix the force (docs/simulation.md).
# Run: ftforce simulate examples/scenarios/simulate_case2.yaml --summary --format json
# Run: ftforce solve examples/scenarios/simulate_case2.yaml (the static numbers; solve ignores simulation:)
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
strategies: [robot_first, human_first, optimal]
simulation:
  duration: 2.0
  timestep: 0.001
  gravity: true
  hold: {type: point, stiffness: 1.0e8, damping_ratio: 1.0}
  fault: {joints: [2], at: 0.5, kind: task_torque_loss}
  detection_delay: 0.01
  strategy: robot_first
  human: {reaction_time: 0.2, time_constant: 0.1}
  controller: {gravity_compensation: true, ramp: 0.02}
