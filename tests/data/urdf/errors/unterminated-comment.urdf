<robot name="broken">
  <link name="a"/>
  <!-- this comment never ends
  <link name="b"/>
</robot>
