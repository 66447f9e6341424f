# Paper Case I: planar3, tool frame, human limit as {min, max}.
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
strategies: [robot_first, human_first, optimal]
