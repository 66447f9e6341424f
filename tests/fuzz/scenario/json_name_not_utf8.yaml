robot: {name: "arm-™", convention: standard, joints: [{type: revolute, a: 1, alpha: 0, d: 0}]}
angle_unit: rad
q: [0.5]
task: {components: [fy]}
manipulator: {force: [1]}
human: {force: [0], limit: none}
faults: [[1]]
