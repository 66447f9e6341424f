# prefer without the optimal strategy: a warning.
robot: planar3
angle_unit: deg
q: [10, 20, 30]
manipulator:
  force: [1, 1, 0]
human:
  force: [0, 0, 0]
  limit: [1, 1, 0]
faults: all
strategies: [robot_first, human_first]
prefer: human
