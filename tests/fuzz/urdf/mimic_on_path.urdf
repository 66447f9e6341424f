<?xml version="1.0"?>
<!-- A <mimic> joint on the path: an error. -->
<robot name="mimic_path">
  <link name="l0"/><link name="l1"/><link name="l2"/>
  <joint name="a" type="continuous"><parent link="l0"/><child link="l1"/><axis xyz="0 0 1"/></joint>
  <joint name="b" type="continuous"><parent link="l1"/><child link="l2"/><origin xyz="0.3 0 0"/><axis xyz="0 0 1"/>
    <mimic joint="a" multiplier="-2" offset="0.1"/></joint>
</robot>
