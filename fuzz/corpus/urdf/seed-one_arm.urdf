<?xml version="1.0"?>
<!-- Jacobian Lab's sample description: a 6-joint arm that, like Universal Robots' URDFs, ends
     in two frames at its flange (ee_link and tool0). -->
<robot name="one_arm">
  <material name="blue"><color rgba="0.25 0.45 0.85 1"/></material>
  <material name="orange"><color rgba="0.95 0.55 0.15 1"/></material>
  <link name="base_link">
    <visual><origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><mesh filename="package://jaclab_sample_description/meshes/torso.stl" scale="0.5 0.5 0.3"/></geometry>
      <material name="orange"/></visual>
  </link>
  <link name="shoulder"/>
  <link name="upper_arm">
    <visual><origin rpy="0 1.5707963267948966 0"/>
      <geometry><mesh filename="package://jaclab_sample_description/meshes/upper_arm.stl" scale="1 1 1.33"/></geometry>
      <material name="blue"/></visual>
  </link>
  <link name="forearm">
    <visual><origin rpy="0 1.5707963267948966 0"/>
      <geometry><mesh filename="package://jaclab_sample_description/meshes/forearm.obj" scale="1 1 1.4"/></geometry>
      <material name="orange"/></visual>
  </link>
  <link name="wrist_1"><visual><geometry><sphere radius="0.032"/></geometry><material name="blue"/></visual></link>
  <link name="wrist_2"><visual><geometry><sphere radius="0.03"/></geometry><material name="blue"/></visual></link>
  <link name="wrist_3"><visual><geometry><cylinder radius="0.03" length="0.03"/></geometry><material name="orange"/></visual></link>
  <link name="ee_link"/>
  <link name="tool0"/>
  <joint name="shoulder_pan" type="revolute"><parent link="base_link"/><child link="shoulder"/>
    <origin xyz="0 0 0.15"/><axis xyz="0 0 1"/><limit lower="-3.14" upper="3.14" effort="100" velocity="2"/></joint>
  <joint name="shoulder_lift" type="revolute"><parent link="shoulder"/><child link="upper_arm"/>
    <origin xyz="0 0.08 0"/><axis xyz="0 1 0"/><limit lower="-3.14" upper="3.14" effort="100" velocity="2"/></joint>
  <joint name="elbow" type="revolute"><parent link="upper_arm"/><child link="forearm"/>
    <origin xyz="0.4 0 0"/><axis xyz="0 1 0"/><limit lower="-3.14" upper="3.14" effort="60" velocity="2"/></joint>
  <joint name="wrist_1" type="revolute"><parent link="forearm"/><child link="wrist_1"/>
    <origin xyz="0.35 -0.06 0"/><axis xyz="0 1 0"/><limit lower="-3.14" upper="3.14" effort="20" velocity="3"/></joint>
  <joint name="wrist_2" type="revolute"><parent link="wrist_1"/><child link="wrist_2"/>
    <origin xyz="0 0 -0.08"/><axis xyz="0 0 1"/><limit lower="-3.14" upper="3.14" effort="20" velocity="3"/></joint>
  <joint name="wrist_3" type="revolute"><parent link="wrist_2"/><child link="wrist_3"/>
    <origin xyz="0 0.07 0"/><axis xyz="0 1 0"/><limit lower="-3.14" upper="3.14" effort="20" velocity="3"/></joint>
  <joint name="ee_fixed" type="fixed"><parent link="wrist_3"/><child link="ee_link"/>
    <origin xyz="0 0.05 0" rpy="0 0 1.5707963267948966"/></joint>
  <joint name="tool0_fixed" type="fixed"><parent link="wrist_3"/><child link="tool0"/>
    <origin xyz="0 0.05 0" rpy="-1.5707963267948966 0 0"/></joint>
</robot>
