# Paper Case II: puma560 (masses: gravity defaults to true), arm joints only.
robot: puma560
angle_unit: deg
q: [25, 60, 10, 0, 0, 0]
task:
  joints: [1, 2, 3]
manipulator:
  force: [45, 70, 5]
human:
  force: [5, 10, 5]
  limit: [20, 20, 20]
faults: [[2], [3], [2, 3]]
