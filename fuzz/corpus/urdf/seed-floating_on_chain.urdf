<robot name="floating_on_chain">
  <link name="world"/><link name="body"/><link name="arm"/>
  <joint name="free" type="floating">
    <parent link="world"/><child link="body"/>
  </joint>
  <joint name="shoulder" type="revolute">
    <parent link="body"/><child link="arm"/>
    <axis xyz="0 0 1"/>
    <limit lower="-1" upper="1" effort="1" velocity="1"/>
  </joint>
</robot>
