<robot name="broken">
  <link name="a">
    <collision>
      <geometry><sphere radius="1"/></geometry>
    </colision>
  </link>
</robot>
