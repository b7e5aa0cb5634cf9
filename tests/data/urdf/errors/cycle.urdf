<?xml version="1.0"?>
<robot name="loop">
  <link name="a"/>
  <link name="b"/>
  <link name="c"/>
  <joint name="bc" type="fixed"><parent link="b"/><child link="c"/></joint>
  <joint name="cb" type="fixed"><parent link="c"/><child link="b"/></joint>
</robot>
