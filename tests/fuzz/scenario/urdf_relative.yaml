# A URDF robot: the fuzz target resolves it against a folder that does not exist.
robot: {urdf: robots/arm.urdf, base: base_link, tip: tool0}
angle_unit: rad
q: [0, 0, 0]
manipulator:
  force: [1, 2, 3]
human:
  force: [0, 0, 0]
  limit: [10, 10, 10]
faults: [[1]]
