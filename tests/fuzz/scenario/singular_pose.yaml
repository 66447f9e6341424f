# planar3 stretched out (rank-deficient task), full wrench, every joint locked at once.
robot: planar3
angle_unit: deg
q: [0, 0, 0]
task:
  components: [fx, fy, fz, mx, my, mz]
manipulator:
  force: [10, 0, 0, 0, 0, 1]
human:
  force: [0, 0, 0, 0, 0, 0]
  limit: [5, 5, 0, 0, 0, 5]
faults: [[1, 2, 3], [3], [1, 2]]
