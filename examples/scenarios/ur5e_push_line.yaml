# A UR5e pushing a part along a table with a human, given in Cartesian terms: the pose is
# where the tool's tip is (pose:, turned into q by inverse kinematics), the tool is a 15 cm
# pusher of 1.2 kg (tool:, so the task frame is its tip and the gravity torque carries it).
# The tool points straight down (rpy [180, 0, 90] deg: its z axis along the base's -z); the
# arm presses 30 N down through the tool and 10 N along the push (the base's -x, away from the
# robot: the UR5e's base x axis points behind it), the human adds 5 N of each.
# q_seed picks the elbow-up branch. Shows: tool, pose by rpy, q_seed; every command prints the
# q it used (ftforce: note: ...). The line of the push: examples/paths/ur5e_push_line.csv,
# `ftforce sweep examples/scenarios/ur5e_push_line.yaml --path examples/paths/ur5e_push_line.csv`
# (docs/analysis.md, "Worked example: a UR5e pushing along a line").
# Run: ftforce solve examples/scenarios/ur5e_push_line.yaml
robot: ur5e
angle_unit: deg
tool:
  offset: {xyz: [0, 0, 0.15], rpy: [0, 0, 0]}
  payload: {mass: 1.2, com: [0, 0, -0.07]}
pose:
  position: [-0.40, -0.13, 0.25]      # m, base frame: the tool's tip on the table
  orientation: {rpy: [180, 0, 90]}    # the tool points down
q_seed: [0, -100, 110, -100, -90, 0]  # elbow up, wrist down
task:
  frame: base                         # forces along the table's axes
  components: [fx, fy, fz]
  joints: [1, 2, 3, 4, 5, 6]
manipulator:
  force: [-10, 0, -30]                # 10 N along the push, 30 N down
human:
  force: [-5, 0, -5]
  limit: [20, 20, 20]
faults: all
strategies: [robot_first, human_first, optimal]
