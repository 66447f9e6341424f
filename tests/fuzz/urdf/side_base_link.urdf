<?xml version="1.0"?>
<!-- A 'base' link beside the chain (as the UR files have), a tool frame branch after the
     last moving joint (the default tip then warns), axis along -z. -->
<robot name="sidebase">
  <link name="base_link"/>
  <link name="base"/>
  <link name="shoulder"><inertial><mass value="2"/><inertia ixx="0.01" ixy="0" ixz="0" iyy="0.01" iyz="0" izz="0.01"/></inertial></link>
  <link name="elbow"><inertial><mass value="1"/><origin xyz="0.2 0 0"/><inertia ixx="0.01" ixy="0" ixz="0" iyy="0.01" iyz="0" izz="0.01"/></inertial></link>
  <link name="tool0"/>
  <link name="camera"/>
  <joint name="base_link-base" type="fixed"><parent link="base_link"/><child link="base"/><origin rpy="0 0 3.14159265"/></joint>
  <joint name="pan" type="revolute"><parent link="base_link"/><child link="shoulder"/><origin xyz="0 0 0.16"/>
    <axis xyz="0 0 -1"/><limit lower="-6.28" upper="6.28" effort="150" velocity="3"/></joint>
  <joint name="lift" type="revolute"><parent link="shoulder"/><child link="elbow"/><origin rpy="1.5707963 0 0"/>
    <axis xyz="0 0 1"/><limit lower="-6.28" upper="6.28" effort="150" velocity="3"/></joint>
  <joint name="tool_fixed" type="fixed"><parent link="elbow"/><child link="tool0"/><origin xyz="0.4 0 0"/></joint>
  <joint name="camera_fixed" type="fixed"><parent link="elbow"/><child link="camera"/><origin xyz="0.1 0.05 0"/></joint>
</robot>
