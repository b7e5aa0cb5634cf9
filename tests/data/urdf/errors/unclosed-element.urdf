<?xml version="1.0"?>
<robot name="broken">
  <link name="a">
    <visual>
      <geometry><box size="1 1 1"/></geometry>
    </visual>
  <link name="b"/>
</robot>
