<?xml version="1.0"?>
<robot name="lost">
  <link name="a">
    <collision>
      <geometry>
        <mesh filename="package://pkg/meshes/nope.stl"/>
      </geometry>
    </collision>
    <visual>
      <geometry><mesh filename="pkg/meshes/tetra.3ds"/></geometry>
    </visual>
  </link>
</robot>
