# An arm given inline as a modified (Craig) DH table: a 4-DOF articulated arm, shoulder
# yaw-pitch, elbow pitch and a wrist pitch, with position limits, torque limits and link
# masses (so the torque limits bound the motor torque G(q) + tau + U). The arm joints 1-3
# produce a force at the wrist; each single joint fault and the double fault {2, 3} are
# solved by all three strategies.
# In modified DH, a and alpha are a_{i-1} and alpha_{i-1}: the link before the joint.
# Run: ftforce solve examples/scenarios/inline_dh_arm.yaml
robot:
  name: demo-arm-4
  convention: modified
  joints:
    - {name: shoulder_yaw, type: revolute, a: 0, alpha: 0, d: 0.30, offset: 0,
       q_min: -170, q_max: 170, torque_limit: 120, mass: 4.0, com: [0, 0, -0.05]}
    - {name: shoulder_pitch, type: revolute, a: 0, alpha: 90, d: 0, offset: 0,
       q_min: -120, q_max: 120, torque_limit: 120, mass: 3.0, com: [0.20, 0, 0]}
    - {name: elbow, type: revolute, a: 0.40, alpha: 0, d: 0, offset: 0,
       q_min: -150, q_max: 150, torque_limit: {min: -60, max: 60}, mass: 2.0, com: [0.17, 0, 0]}
    - {name: wrist_pitch, type: revolute, a: 0.35, alpha: 0, d: 0, offset: 0,
       q_min: -120, q_max: 120, torque_limit: 20, mass: 0.5, com: [0.03, 0, 0]}
angle_unit: deg
q: [30, 40, -70, 20]
task:
  frame: base
  components: [fx, fy, fz]
  joints: [shoulder_yaw, shoulder_pitch, elbow]
manipulator:
  force: [10, 5, -20]
human:
  force: [2, 0, -5]
  limit: [15, 15, 15]
faults:
  - [2]
  - [elbow]
  - [2, 3]
strategies: [robot_first, human_first, optimal]
prefer: robot
gravity: true
