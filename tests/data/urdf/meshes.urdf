<?xml version="1.0"?>
<robot name="meshy">
  <link name="body">
    <visual>
      <geometry><mesh filename="package://pkg/meshes/tetra.obj" scale="0.5 0.5 0.5"/></geometry>
    </visual>
    <collision>
      <origin xyz="0 0 1" rpy="0 0 0"/>
      <geometry><mesh filename="pkg/meshes/tetra.stl" scale="1 2 3"/></geometry>
    </collision>
  </link>
</robot>
