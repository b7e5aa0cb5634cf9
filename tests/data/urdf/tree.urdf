<?xml version="1.0"?>
<!-- A mobile manipulator's upper body: a branching tree with every joint type we accept. -->
<robot name="torso_bot">
  <link name="torso"/>
  <link name="head"/>
  <link name="camera"/>
  <link name="lift"/>
  <link name="wrist"/>
  <link name="hand"/>
  <joint name="z_lift" type="prismatic">
    <parent link="torso"/>
    <child link="lift"/>
    <axis xyz="0 0 1"/>
    <limit lower="0" upper="0.4" effort="100" velocity="0.1"/>
  </joint>
  <joint name="neck" type="continuous">
    <parent link="torso"/>
    <child link="head"/>
    <origin xyz="0 0 1"/>
  </joint>
  <joint name="camera_mount" type="fixed">
    <parent link="head"/>
    <child link="camera"/>
    <origin xyz="0.1 0 0" rpy="0 1.5707963267948966 0"/>
  </joint>
  <joint name="wrist_roll" type="continuous">
    <parent link="lift"/>
    <child link="wrist"/>
    <axis xyz="1 0 0"/>
  </joint>
  <joint name="palm" type="fixed">
    <parent link="wrist"/>
    <child link="hand"/>
  </joint>
</robot>
