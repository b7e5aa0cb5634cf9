<?xml version="1.0"?>
<robot name="twisted">
  <link name="a"/>
  <link name="b"/>
  <link name="c"/>
  <joint name="j1" type="revolute">
    <parent link="a"/>
    <child link="b"/>
    <limit lower="1.5" upper="-1.5" effort="1" velocity="1"/>
  </joint>
  <joint name="j2" type="prismatic">
    <parent link="b"/>
    <child link="c"/>
    <axis xyz="0 0 0"/>
    <limit lower="0" upper="1" effort="1" velocity="1"/>
  </joint>
</robot>
