# The paper's Case II (Tables 6-8): the PUMA 560 (Corke's mdl_puma560) at
# q = [25, 60, 10, 0, 0, 0] deg. Only the arm joints 1-3 produce the force; the manipulator
# holds [45, 70, 5] N and the human [5, 10, 5] N (tool frame), the human within +-20 N per
# component; joint 2 locks.
# Run: ftforce solve examples/scenarios/paper_case2.yaml --format json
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
