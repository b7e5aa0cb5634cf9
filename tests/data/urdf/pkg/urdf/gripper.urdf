<?xml version="1.0"?>
<!-- Lives in PACKAGE/urdf/ as in ROS packages: package://pkg/ is this file's parent folder. -->
<robot name="gripper">
  <link name="palm">
    <collision>
      <geometry><mesh filename="package://pkg/meshes/tetra.stl"/></geometry>
    </collision>
  </link>
</robot>
