<?xml version="1.0"?>
<!-- Seven moving joints (the most a Chain takes), mixed types and axes, masses on every body. -->
<robot name="seven">
  <link name="l0"/>
  <link name="l1"><inertial><origin xyz="0.05 0 0.02"/><mass value="1.000"/><inertia ixx="0.01" ixy="0" ixz="0" iyy="0.01" iyz="0" izz="0.01"/></inertial></link>
  <link name="l2"><inertial><origin xyz="0.05 0 0.02"/><mass value="0.500"/><inertia ixx="0.01" ixy="0" ixz="0" iyy="0.01" iyz="0" izz="0.01"/></inertial></link>
  <link name="l3"><inertial><origin xyz="0.05 0 0.02"/><mass value="0.333"/><inertia ixx="0.01" ixy="0" ixz="0" iyy="0.01" iyz="0" izz="0.01"/></inertial></link>
  <link name="l4"><inertial><origin xyz="0.05 0 0.02"/><mass value="0.250"/><inertia ixx="0.01" ixy="0" ixz="0" iyy="0.01" iyz="0" izz="0.01"/></inertial></link>
  <link name="l5"><inertial><origin xyz="0.05 0 0.02"/><mass value="0.200"/><inertia ixx="0.01" ixy="0" ixz="0" iyy="0.01" iyz="0" izz="0.01"/></inertial></link>
  <link name="l6"><inertial><origin xyz="0.05 0 0.02"/><mass value="0.167"/><inertia ixx="0.01" ixy="0" ixz="0" iyy="0.01" iyz="0" izz="0.01"/></inertial></link>
  <link name="l7"><inertial><origin xyz="0.05 0 0.02"/><mass value="0.143"/><inertia ixx="0.01" ixy="0" ixz="0" iyy="0.01" iyz="0" izz="0.01"/></inertial></link>
  <joint name="j1" type="revolute"><parent link="l0"/><child link="l1"/><origin xyz="0 0 0.1" rpy="0.3 0 0.1"/><axis xyz="0 0 1"/><limit lower="-2.9" upper="2.9" effort="80" velocity="2"/></joint>
  <joint name="j2" type="prismatic"><parent link="l1"/><child link="l2"/><origin xyz="0 0 0.1" rpy="0.6 0 0.2"/><axis xyz="1 0 0"/><limit lower="-0.1" upper="0.4" effort="200" velocity="1"/></joint>
  <joint name="j3" type="continuous"><parent link="l2"/><child link="l3"/><origin xyz="0 0 0.1" rpy="0.9 0 0.3"/><axis xyz="0 1 0"/></joint>
  <joint name="j4" type="revolute"><parent link="l3"/><child link="l4"/><origin xyz="0 0 0.1" rpy="1.2 0 0.4"/><axis xyz="0 0 -1"/><limit lower="-2.9" upper="2.9" effort="80" velocity="2"/></joint>
  <joint name="j5" type="revolute"><parent link="l4"/><child link="l5"/><origin xyz="0 0 0.1" rpy="1.5 0 0.5"/><axis xyz="0.6 0.8 0"/><limit lower="-2.9" upper="2.9" effort="80" velocity="2"/></joint>
  <joint name="j6" type="prismatic"><parent link="l5"/><child link="l6"/><origin xyz="0 0 0.1" rpy="1.8 0 0.6"/><axis xyz="0 0 1"/><limit lower="-0.1" upper="0.4" effort="200" velocity="1"/></joint>
  <joint name="j7" type="revolute"><parent link="l6"/><child link="l7"/><origin xyz="0 0 0.1" rpy="2.1 0 0.7"/><axis xyz="1 0 0"/><limit lower="-2.9" upper="2.9" effort="80" velocity="2"/></joint>
</robot>
