<?xml version="1.0"?>
<!-- Continuous, prismatic (negative axis) and revolute (non-unit axis) joints; a fixed joint
     between two moving ones; inertial on a link fixed to a moving body. -->
<robot name="cpr">
  <link name="world"/>
  <link name="base_link"/>
  <link name="turntable"><inertial><mass value="5"/><inertia ixx="1" ixy="0" ixz="0" iyy="1" iyz="0" izz="1"/></inertial></link>
  <link name="bracket"><inertial><origin xyz="0 0.05 0"/><mass value="0.5"/><inertia ixx="0.001" ixy="0" ixz="0" iyy="0.001" iyz="0" izz="0.001"/></inertial></link>
  <link name="slider"><inertial><mass value="1"/><inertia ixx="0.01" ixy="0" ixz="0" iyy="0.01" iyz="0" izz="0.01"/></inertial></link>
  <link name="forearm"><inertial><origin xyz="0.1 0 0" rpy="0.3 0.2 0.1"/><mass value="0.7"/><inertia ixx="0.001" ixy="0.0001" ixz="0" iyy="0.002" iyz="0" izz="0.002"/></inertial></link>
  <link name="flange"/>
  <joint name="world_joint" type="fixed"><parent link="world"/><child link="base_link"/><origin xyz="1 2 0" rpy="0 0 3.14159265"/></joint>
  <joint name="spin" type="continuous">
    <parent link="base_link"/><child link="turntable"/>
    <origin xyz="0 0 0.1"/><axis xyz="0 0 1"/>
    <limit effort="100" velocity="1"/>
  </joint>
  <joint name="bracket_joint" type="fixed"><parent link="turntable"/><child link="bracket"/><origin xyz="0 0 0.2" rpy="0 0.1 0"/></joint>
  <joint name="lift" type="prismatic">
    <parent link="bracket"/><child link="slider"/>
    <origin xyz="0 0 0.05"/><axis xyz="0 0 -1"/>
    <limit lower="-0.2" upper="0.3" effort="500" velocity="0.5"/>
  </joint>
  <joint name="wrist" type="revolute">
    <parent link="slider"/><child link="forearm"/>
    <origin xyz="0.1 0 0" rpy="0 0 0"/><axis xyz="1 1 0"/>
    <limit lower="-1" upper="1" effort="20" velocity="1"/>
  </joint>
  <joint name="flange_joint" type="fixed"><parent link="forearm"/><child link="flange"/><origin xyz="0.25 0 0"/></joint>
</robot>
