# The paper's Case I (Tables 2-4): the 3-DOF planar arm of Table 1 at q = [25, 90, 80] deg.
# The manipulator holds [45, 70, 0] N and the human [5, 10, 0] N (tool frame); joint 2
# locks. The arm is planar, so Fz is always zero and the human's z limit is [0, 0].
# Run: ftforce solve examples/scenarios/paper_case1.yaml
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
