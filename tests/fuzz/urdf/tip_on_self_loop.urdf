<robot name="s">
  <link name="base"/><link name="a"/><link name="t"/>
  <joint name="j1" type="continuous"><parent link="base"/><child link="a"/></joint>
  <joint name="loop" type="continuous"><parent link="t"/><child link="t"/></joint>
</robot>
