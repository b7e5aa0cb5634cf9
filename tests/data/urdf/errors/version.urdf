<?xml version="1.0"?>
<robot name="future" version="2.0">
  <link name="a"/>
</robot>
