<?xml version="1.0"?>
<robot name="inside_out">
  <link name="a">
    <collision>
      <geometry><box size="1 -2 1"/></geometry>
    </collision>
    <collision>
      <geometry><sphere radius="-0.5"/></geometry>
    </collision>
    <visual>
      <geometry><cylinder radius="0.1"/></geometry>
    </visual>
  </link>
</robot>
