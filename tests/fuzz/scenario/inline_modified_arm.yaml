# Inline modified (Craig) DH arm, anchors and aliases, a q outside its range (warning).
robot:
  name: demo-arm-4
  convention: modified
  joints:
    - {name: shoulder_yaw, type: revolute, a: 0, alpha: 0, d: 0.30, q_min: -170, q_max: 170, torque_limit: 120, mass: 4.0, com: [0, 0, -0.05]}
    - {name: shoulder_pitch, type: revolute, a: 0, alpha: 90, d: 0, q_min: -120, q_max: 120, torque_limit: 120, mass: 3.0, com: [0.20, 0, 0]}
    - {name: elbow, type: revolute, a: 0.40, alpha: 0, d: 0, q_min: -150, q_max: 150, torque_limit: {min: -60, max: 60}, mass: 2.0}
    - {name: wrist, type: prismatic, a: 0.35, alpha: 0, theta: 15, q_min: -0.1, q_max: 0.1, torque_limit: 20, mass: 0.5, com: [0.03, 0, 0]}
angle_unit: deg
q: [30, 40, -70, 0.2]
task:
  frame: base
  components: [fx, fy, fz]
  joints: [shoulder_yaw, shoulder_pitch, elbow]
manipulator:
  force: [10, 5, -20]
  torque_limit: &lim [120, 120, 60]
human:
  force: [2, 0, -5]
  limit: *lim
faults:
  - [2]
  - [elbow]
  - [2, 3]
strategies: [robot_first, human_first, optimal]
prefer: robot
gravity: true
