<?xml version="1.0"?>
<!-- Oddities that ROS's parser (urdfdom) reads without complaint, and so must we: a <texture/>
     without filename (published iCub and Romeo descriptions), a robot without a name, a visual
     without geometry, an undeclared namespace prefix, a revolute joint without <limit>. -->
<robot>
  <material name="skin"><texture/><color rgba="0.9 0.8 0.7 1"/></material>
  <link name="base">
    <visual><geometry><box size="0.2 0.2 0.1"/></geometry><material name="skin"/></visual>
    <visual><origin xyz="0 0 1"/></visual>
  </link>
  <link name="arm">
    <gazebo:plugin name="x"/>
    <visual><geometry><cylinder radius="0.02" length="0.3"/></geometry></visual>
  </link>
  <joint name="shoulder" type="revolute">
    <parent link="base"/><child link="arm"/><origin xyz="0 0 0.1"/><axis xyz="0 1 0"/>
  </joint>
</robot>
