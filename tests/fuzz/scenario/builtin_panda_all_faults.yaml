# panda, every single fault, no human or torque limits, gravity off.
robot: panda
angle_unit: rad
q: [0, -0.3, 0, -2.2, 0, 2.0, 0.8]
task:
  components: [fx, fz, my]
manipulator:
  force: [3, -4, 0.5]
  torque_limit: none
human:
  force: [0, 1, 0]
  limit: none
faults: all
gravity: false
