<?xml version="1.0"?>
<!-- A test arm that exercises every URDF rule of the loader: fixed joints with rpy origins,
     a non-unit axis, a continuous joint, a prismatic joint along a diagonal, a mimic joint on
     the chain, a mimic joint whose leader is off the chain, a floating joint off the chain,
     and a gripper whose two fingers make the default tip ambiguous. -->
<robot name="features">
  <link name="world"/>
  <link name="base"/>
  <link name="l1"/>
  <link name="l2"/>
  <link name="l3"/>
  <link name="l4"/>
  <link name="l5"/>
  <link name="hand"/>
  <link name="tool"/>
  <link name="finger_left"/>
  <link name="finger_right"/>
  <link name="camera"/>
  <link name="marker"/>

  <joint name="mount" type="fixed">
    <parent link="world"/><child link="base"/>
    <origin xyz="0.1 -0.2 0.3" rpy="0.1 0.2 0.3"/>
  </joint>
  <joint name="j1" type="revolute">
    <parent link="base"/><child link="l1"/>
    <origin xyz="0 0 0.25" rpy="0 0 0.5"/>
    <axis xyz="0 0 2"/>
    <limit lower="-2" upper="2" effort="10" velocity="1"/>
  </joint>
  <joint name="j2" type="continuous">
    <parent link="l1"/><child link="l2"/>
    <origin xyz="0.05 0 0.1" rpy="1.5707963267948966 0 0"/>
    <axis xyz="0 0 1"/>
  </joint>
  <joint name="elbow_offset" type="fixed">
    <parent link="l2"/><child link="l3"/>
    <origin xyz="0.4 0.02 0" rpy="0 0 -0.3"/>
  </joint>
  <joint name="slide" type="prismatic">
    <parent link="l3"/><child link="l4"/>
    <origin xyz="0 0 0" rpy="0 -0.4 0"/>
    <axis xyz="1 1 0"/>
    <limit lower="0" upper="0.3" effort="10" velocity="1"/>
  </joint>
  <joint name="wrist" type="revolute">
    <parent link="l4"/><child link="l5"/>
    <origin xyz="0.1 0 0" rpy="0.2 0 0"/>
    <axis xyz="0.3 0.4 1.2"/>
    <limit lower="-3" upper="3" effort="10" velocity="1"/>
  </joint>
  <joint name="wrist_follow" type="revolute">
    <parent link="l5"/><child link="hand"/>
    <origin xyz="0 0.05 0.08" rpy="0 0.3 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-3" upper="3" effort="10" velocity="1"/>
    <mimic joint="j2" multiplier="-0.5" offset="0.2"/>
  </joint>
  <joint name="tool_mount" type="fixed">
    <parent link="hand"/><child link="tool"/>
    <origin xyz="0 0 0.12" rpy="0 0 1.0"/>
  </joint>
  <joint name="finger_left_joint" type="prismatic">
    <parent link="hand"/><child link="finger_left"/>
    <origin xyz="0 0.01 0.06"/>
    <axis xyz="0 1 0"/>
    <limit lower="0" upper="0.04" effort="10" velocity="1"/>
  </joint>
  <joint name="finger_right_joint" type="prismatic">
    <parent link="hand"/><child link="finger_right"/>
    <origin xyz="0 -0.01 0.06"/>
    <axis xyz="0 -1 0"/>
    <limit lower="0" upper="0.04" effort="10" velocity="1"/>
    <mimic joint="finger_left_joint" multiplier="1" offset="0.015"/>
  </joint>
  <joint name="camera_mount" type="fixed">
    <parent link="l2"/><child link="camera"/>
    <origin xyz="0.1 0 0.05"/>
  </joint>
  <joint name="marker_float" type="floating">
    <parent link="world"/><child link="marker"/>
  </joint>
</robot>
