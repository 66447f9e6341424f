# The Franka Panda holding a 6-D wrench at its flange (panda_wrench.yaml's forces and the
# human's limits), forces and moments weighted [1, 1, 1, 10, 10, 10] (a characteristic length
# of 0.1 m), every single fault. Where along its self-motion should the arm hold this flange
# pose so that a locked joint hurts least? `ftforce optimize` searches it (docs/analysis.md,
# "ftforce optimize"); judged by robot_first, whose answers over the motors' limits count as
# no recovery.
# Run: ftforce solve examples/scenarios/panda_optimize.yaml (the given configuration), then
#      ftforce optimize examples/scenarios/panda_optimize.yaml --strategy robot_first
robot: panda
angle_unit: deg
q: [0, -30, 0, -130, 0, 110, 45]
task:
  frame: tool
  components: [fx, fy, fz, mx, my, mz]
  joints: all
  weights: [1, 1, 1, 10, 10, 10]
manipulator:
  force: [10, -5, 20, 1.0, -0.5, 0.3]
human:
  force: [3, 0, 5, 0.2, 0, 0]
  limit: {min: [-10, -10, -15, -2, -2, -1], max: [10, 10, 15, 2, 2, 1]}
faults: all
strategies: [robot_first, human_first, optimal]
