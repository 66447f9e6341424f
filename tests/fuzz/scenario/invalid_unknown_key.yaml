robot: puma560
angle_unit: degrees
q: [25, 60, 10, 0, 0, 0]
manipulator:
  force: [45, 70, 5]
human:
  force: [5, 10, 5]
  limt: [20, 20, 20]
faults: [2]
