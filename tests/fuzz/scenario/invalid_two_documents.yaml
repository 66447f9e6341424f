robot: planar3
angle_unit: rad
q: [0, 0, 0]
manipulator: {force: [1, 1, 0]}
human: {force: [0, 0, 0], limit: none}
faults: [[1]]
---
robot: planar3
