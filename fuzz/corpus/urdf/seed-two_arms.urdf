<?xml version="1.0"?>
<!-- Jacobian Lab's sample description (served with the web app: #urdf=robots/jaclab_sample_description/urdf/two_arms.urdf).
     Two 4-joint arms and a panning head on a torso: three chains from `world`, two of them
     ending in tool frames (left_tool0, right_tool0). Meshes by package:// and relative paths. -->
<robot name="two_arms">
  <material name="blue"><color rgba="0.25 0.45 0.85 1"/></material>
  <material name="orange"><color rgba="0.95 0.55 0.15 1"/></material>
  <material name="grey"><color rgba="0.6 0.6 0.6 1"/></material>
  <link name="world"/>
  <link name="torso">
    <visual><geometry><mesh filename="package://jaclab_sample_description/meshes/torso.stl"/></geometry>
      <material name="grey"/></visual>
  </link>
  <link name="head">
    <visual><origin xyz="0 0 0.06"/>
      <geometry><mesh filename="package://jaclab_sample_description/meshes/head.dae"/></geometry>
      <material name="orange"/></visual>
  </link>
  <link name="head_camera"/>
  <joint name="torso_mount" type="fixed"><parent link="world"/><child link="torso"/></joint>
  <joint name="head_pan" type="revolute">
    <parent link="torso"/><child link="head"/>
    <origin xyz="0 0 0.5"/><axis xyz="0 0 1"/>
    <limit lower="-1.5" upper="1.5" effort="5" velocity="2"/>
  </joint>
  <joint name="head_camera_mount" type="fixed">
    <parent link="head"/><child link="head_camera"/><origin xyz="0.06 0 0.06"/>
  </joint>

  <!-- left arm: shoulder yaw and pitch, elbow, wrist roll; tool frame at the flange -->
  <link name="left_shoulder"/>
  <link name="left_upper_arm">
    <visual><origin rpy="0 1.5707963267948966 0"/>
      <geometry><mesh filename="package://jaclab_sample_description/meshes/upper_arm.stl"/></geometry>
      <material name="blue"/></visual>
  </link>
  <link name="left_forearm">
    <visual><origin rpy="0 1.5707963267948966 0"/>
      <geometry><mesh filename="../meshes/forearm.obj"/></geometry>
      <material name="orange"/></visual>
  </link>
  <link name="left_wrist">
    <visual><origin xyz="0.025 0 0" rpy="0 1.5707963267948966 0"/>
      <geometry><cylinder radius="0.035" length="0.05"/></geometry>
      <material name="grey"/></visual>
  </link>
  <link name="left_tool0"/>
  <joint name="left_shoulder_yaw" type="revolute">
    <parent link="torso"/><child link="left_shoulder"/>
    <origin xyz="0 0.15 0.45"/><axis xyz="0 0 1"/>
    <limit lower="-1.5" upper="1.5" effort="50" velocity="2"/>
  </joint>
  <joint name="left_shoulder_pitch" type="revolute">
    <parent link="left_shoulder"/><child link="left_upper_arm"/>
    <origin xyz="0 0.05 0"/><axis xyz="0 1 0"/>
    <limit lower="-2" upper="2" effort="50" velocity="2"/>
  </joint>
  <joint name="left_elbow" type="revolute">
    <parent link="left_upper_arm"/><child link="left_forearm"/>
    <origin xyz="0.3 0 0"/><axis xyz="0 1 0"/>
    <limit lower="-2.5" upper="2.5" effort="30" velocity="2"/>
  </joint>
  <joint name="left_wrist_roll" type="revolute">
    <parent link="left_forearm"/><child link="left_wrist"/>
    <origin xyz="0.25 0 0"/><axis xyz="1 0 0"/>
    <limit lower="-3" upper="3" effort="10" velocity="3"/>
  </joint>
  <joint name="left_tool0_mount" type="fixed">
    <parent link="left_wrist"/><child link="left_tool0"/>
    <origin xyz="0.05 0 0" rpy="0 1.5707963267948966 0"/>
  </joint>

  <!-- right arm: shoulder yaw and pitch, elbow, wrist roll; tool frame at the flange -->
  <link name="right_shoulder"/>
  <link name="right_upper_arm">
    <visual><origin rpy="0 1.5707963267948966 0"/>
      <geometry><mesh filename="package://jaclab_sample_description/meshes/upper_arm.stl"/></geometry>
      <material name="blue"/></visual>
  </link>
  <link name="right_forearm">
    <visual><origin rpy="0 1.5707963267948966 0"/>
      <geometry><mesh filename="../meshes/forearm.obj"/></geometry>
      <material name="orange"/></visual>
  </link>
  <link name="right_wrist">
    <visual><origin xyz="0.025 0 0" rpy="0 1.5707963267948966 0"/>
      <geometry><cylinder radius="0.035" length="0.05"/></geometry>
      <material name="grey"/></visual>
  </link>
  <link name="right_tool0"/>
  <joint name="right_shoulder_yaw" type="revolute">
    <parent link="torso"/><child link="right_shoulder"/>
    <origin xyz="0 -0.15 0.45"/><axis xyz="0 0 1"/>
    <limit lower="-1.5" upper="1.5" effort="50" velocity="2"/>
  </joint>
  <joint name="right_shoulder_pitch" type="revolute">
    <parent link="right_shoulder"/><child link="right_upper_arm"/>
    <origin xyz="0 -0.05 0"/><axis xyz="0 1 0"/>
    <limit lower="-2" upper="2" effort="50" velocity="2"/>
  </joint>
  <joint name="right_elbow" type="revolute">
    <parent link="right_upper_arm"/><child link="right_forearm"/>
    <origin xyz="0.3 0 0"/><axis xyz="0 1 0"/>
    <limit lower="-2.5" upper="2.5" effort="30" velocity="2"/>
  </joint>
  <joint name="right_wrist_roll" type="revolute">
    <parent link="right_forearm"/><child link="right_wrist"/>
    <origin xyz="0.25 0 0"/><axis xyz="1 0 0"/>
    <limit lower="-3" upper="3" effort="10" velocity="3"/>
  </joint>
  <joint name="right_tool0_mount" type="fixed">
    <parent link="right_wrist"/><child link="right_tool0"/>
    <origin xyz="0.05 0 0" rpy="0 1.5707963267948966 0"/>
  </joint>
</robot>
