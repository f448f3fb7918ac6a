<robot name="nan_origin">
  <link name="a"/><link name="b"/>
  <joint name="spin" type="revolute">
    <parent link="a"/><child link="b"/>
    <origin xyz="0 nan 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-1" upper="1" effort="1" velocity="1"/>
  </joint>
</robot>
