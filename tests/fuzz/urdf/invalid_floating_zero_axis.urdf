<?xml version="1.0"?>
<robot name="bad">
  <link name="a"/><link name="b"/><link name="c"/>
  <joint name="float" type="floating"><parent link="a"/><child link="b"/></joint>
  <joint name="zero" type="revolute"><parent link="b"/><child link="c"/><axis xyz="0 0 0"/>
    <limit lower="1" upper="-1" effort="-3" velocity="1"/></joint>
</robot>
