# The human's pre-fault force is outside its limit: no strategy can answer.
robot: planar3
angle_unit: rad
q: [0.5, 0.5, 0.5]
manipulator: {force: [1, 2, 0]}
human: {force: [25, 0, 0], limit: [20, 20, 20]}
faults: [[1], [2], [3]]
