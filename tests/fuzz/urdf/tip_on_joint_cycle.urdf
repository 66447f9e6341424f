<robot name="c">
  <link name="root"/><link name="x"/><link name="b"/><link name="c"/>
  <joint name="rx" type="revolute"><parent link="root"/><child link="x"/><limit effort="1" velocity="1" lower="0" upper="1"/></joint>
  <joint name="bc" type="revolute"><parent link="b"/><child link="c"/><limit effort="1" velocity="1" lower="0" upper="1"/></joint>
  <joint name="cb" type="fixed"><parent link="c"/><child link="b"/></joint>
</robot>
