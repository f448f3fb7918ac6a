<?xml version="1.0"?>
<!-- A small arm drawn from mesh files (STL, OBJ, COLLADA) found through package:// and
     relative paths, plus primitive visuals and named materials. -->
<robot name="meshbot_missing">
  <material name="steel"><color rgba="0.55 0.58 0.62 1"/></material>
  <material name="blue"><color rgba="0.1 0.35 0.8 1"/></material>
  <link name="base">
    <visual>
      <geometry><mesh filename="package://meshbot/meshes/base.stl"/></geometry>
      <material name="steel"/>
    </visual>
  </link>
  <link name="upper">
    <visual>
      <geometry><mesh filename="../meshes/link.obj"/></geometry>
      <material name="blue"/>
    </visual>
    <visual>
      <geometry><sphere radius="0.05"/></geometry>
      <material name="steel"/>
    </visual>
  </link>
  <link name="fore">
    <visual>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><mesh filename="package://meshbot/meshes/link.obj" scale="1 1 0.8"/></geometry>
      <material name="orange"><color rgba="0.95 0.45 0.1 1"/></material>
    </visual>
    <visual>
      <geometry><cylinder radius="0.045" length="0.09"/></geometry>
      <origin rpy="1.5707963267948966 0 0"/>
      <material name="steel"/>
    </visual>
  </link>
  <link name="hand">
    <visual>
      <geometry><mesh filename="package://meshbot/meshes/missing_hand.stl"/></geometry>
      <material name="steel"/>
    </visual>
    <visual>
      <origin xyz="0 0 0.07"/>
      <geometry><box size="0.03 0.08 0.04"/></geometry>
      <material name="blue"/>
    </visual>
  </link>
  <joint name="yaw" type="revolute">
    <parent link="base"/><child link="upper"/>
    <origin xyz="0 0 0.08"/>
    <axis xyz="0 0 1"/>
    <limit lower="-3" upper="3" effort="1" velocity="1"/>
  </joint>
  <joint name="shoulder" type="revolute">
    <parent link="upper"/><child link="fore"/>
    <origin xyz="0 0 0.4"/>
    <axis xyz="0 1 0"/>
    <limit lower="-2" upper="2" effort="1" velocity="1"/>
  </joint>
  <joint name="wrist" type="revolute">
    <parent link="fore"/><child link="hand"/>
    <origin xyz="0 0 0.32"/>
    <axis xyz="0 1 0"/>
    <limit lower="-2" upper="2" effort="1" velocity="1"/>
  </joint>
</robot>
