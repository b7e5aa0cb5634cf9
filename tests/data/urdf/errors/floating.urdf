<?xml version="1.0"?>
<robot name="drifter">
  <link name="world"/>
  <link name="body"/>
  <link name="puck"/>
  <joint name="free" type="floating">
    <parent link="world"/>
    <child link="body"/>
  </joint>
  <joint name="slide" type="planar">
    <parent link="body"/>
    <child link="puck"/>
  </joint>
</robot>
