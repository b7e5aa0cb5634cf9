<?xml version="1.0"?>
<!-- A planar two-link arm on a fixed pedestal: both joints turn about z. -->
<robot name="arm2">
  <material name="steel">
    <color rgba="0.5 0.5 0.6 1"/>
  </material>

  <!-- Joints first: the loader orders them itself. -->
  <joint name="elbow" type="revolute">
    <parent link="link1"/>
    <child link="link2"/>
    <origin xyz="0.5 0 0" rpy="0 0 0"/>
    <axis xyz="0 0 2"/>
    <limit lower="-2.5" upper="2.5" effort="10" velocity="1"/>
  </joint>
  <joint name="shoulder" type="revolute">
    <parent link="base"/>
    <child link="link1"/>
    <origin xyz="0 0 0.1" rpy="0 0 1.5707963267948966"/>
    <limit lower="-3" upper="3" effort="10" velocity="1"/>
    <axis xyz="0 0 1"/>
  </joint>

  <link name="base">
    <collision>
      <origin xyz="0 0 0.05"/>
      <geometry><cylinder radius="0.1" length="0.1"/></geometry>
    </collision>
  </link>
  <link name="link1">
    <visual>
      <origin xyz="0.25 0 0"/>
      <geometry><box size="0.5 0.05 0.05"/></geometry>
      <material name="steel"/>
    </visual>
    <collision>
      <origin xyz="0.25 0 0"/>
      <geometry><box size="0.5 0.05 0.05"/></geometry>
    </collision>
  </link>
  <link name="link2">
    <visual>
      <origin xyz="0.2 0 0"/>
      <geometry><box size="0.4 0.04 0.04"/></geometry>
      <material name="orange"><color rgba="1 0.5 0 1"/></material>
    </visual>
    <collision>
      <origin xyz="0.2 0 0"/>
      <geometry><box size="0.4 0.04 0.04"/></geometry>
    </collision>
    <collision>
      <origin xyz="0.4 0 0"/>
      <geometry><sphere radius="0.03"/></geometry>
    </collision>
  </link>
</robot>
