robot: [planar3
angle_unit: rad
q: {0, 0, 0
  - faults: &x *y
