<?xml version="1.0"?>
<robot name="nan">
  <link name="a">
    <collision>
      <origin xyz="0 0 inf"/>
      <geometry><box size="1 1 1"/></geometry>
    </collision>
  </link>
  <link name="b"/>
  <joint name="j" type="fixed">
    <parent link="a"/>
    <child link="b"/>
    <origin xyz="0 nan 0" rpy="0 0 0"/>
  </joint>
</robot>
