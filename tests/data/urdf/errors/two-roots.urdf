<?xml version="1.0"?>
<robot name="split">
  <link name="a"/>
  <link name="b"/>
  <link name="c"/>
  <joint name="ab" type="fixed"><parent link="a"/><child link="b"/></joint>
</robot>
