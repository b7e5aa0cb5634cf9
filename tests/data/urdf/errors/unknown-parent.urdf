<?xml version="1.0"?>
<robot name="orphan">
  <link name="a"/>
  <link name="b"/>
  <joint name="j" type="fixed">
    <parent link="ghost"/>
    <child link="b"/>
  </joint>
</robot>
