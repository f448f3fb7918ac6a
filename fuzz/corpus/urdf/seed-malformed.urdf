<?xml version="1.0"?>
<robot name="broken">
  <link name="a"/>
  <link name="b"
  <joint name="j" type="revolute">
</robot>
