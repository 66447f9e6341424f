# A UR5e loaded from its published URDF (ur_description 1.3.3, bundled: robots/README.md),
# pushing together with a human: the arm holds [5, -5, 30] N in the tool frame (mostly along
# the tool's z axis, as when pressing a part down), the human [2, 0, 10] N. The elbow locks.
# Shows: a URDF robot (the chain `base` -> `tool0` is the UR5e's standard DH chain, to 1e-9;
# the URDF's link masses are not the DH masses UR publishes, so G(q) differs from the
# built-in `ur5e`), joints named by their URDF names, and the motor torque limits
# (150 N m shoulder and elbow, 28 N m wrists, on G + tau + U): robot_first recovers the
# force alone but asks ~40 N m of wrist 1 (a torque violation, so its status is
# over_torque_limit, not ok); human_first saturates the
# human in fy and fz; optimal recovers the force within every limit by using a little of
# the human's reserve, with wrists 1 and 2 at their 28 N m limits.
# `ur-noetic_ur5e.urdf` is a bundled file name (not a path): ftforce finds it in robots/
# (share/ftforce/robots when installed); `ftforce robots` lists the bundled files.
# Run: ftforce solve examples/scenarios/ur5e_urdf_push.yaml
robot: {urdf: ur-noetic_ur5e.urdf, base: base, tip: tool0}
angle_unit: deg
q: [20, -110, 100, -80, -90, 10]     # elbow bent 100 deg, wrist 2 at -90 deg (far from the wrist singularity)
task:
  frame: tool
  components: [fx, fy, fz]
  joints: [1, 2, 3, 4, 5, 6]
manipulator:
  force: [5, -5, 30]
human:
  force: [2, 0, 10]
  limit: [15, 15, 25]
faults:
  - [elbow_joint]                  # joint 3
strategies: [robot_first, human_first, optimal]
