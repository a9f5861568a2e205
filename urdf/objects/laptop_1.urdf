<?xml version="1.0"?>
<!-- laptop variant 1: written by robot.bullet.models; do not edit. -->
<robot name="laptop_1">
  <link name="base_link">
    <inertial>
      <origin xyz="0.0000 0.0000 0.1188"/>
      <mass value="6.075"/>
      <inertia ixx="0.050482" ixy="0" ixz="0" iyy="0.047776" iyz="0" izz="0.041108"/>
    </inertial>
    <visual>
      <geometry><mesh filename="laptop_1_body.obj"/></geometry>
      <material name="laptop_1_body"><color rgba="0.9000 0.1810 0.1350 1.0000"/></material>
    </visual>
    <visual>
      <geometry><mesh filename="laptop_1_trim.obj"/></geometry>
      <material name="laptop_1_trim"><color rgba="0.1800 0.1800 0.2000 1.0000"/></material>
    </visual>
    <visual>
      <geometry><mesh filename="laptop_1_label.obj"/></geometry>
      <material name="laptop_1_label"><color rgba="1.0000 1.0000 1.0000 1.0000"/></material>
    </visual>
    <collision>
      <origin xyz="0.0000 0.0000 0.1188"/>
      <geometry><box size="0.1948 0.2080 0.2376"/></geometry>
    </collision>
  </link>
</robot>
