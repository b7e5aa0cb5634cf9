<?xml version="1.0"?>
<robot name="broken">
  <link name="a"/>
  <!-- line 5 below: the value of name is not quoted -->
  <link name=b/>
  <joint name="j" type="fixed">
    <parent link="a"/>
    <child link="b"/>
  </joint>
</robot>
