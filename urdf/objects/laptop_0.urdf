<?xml version="1.0"?>
<!-- laptop variant 0: written by robot.bullet.models; do not edit. -->
<robot name="laptop_0">
  <link name="base_link">
    <inertial>
      <origin xyz="0.0000 0.0000 0.0834"/>
      <mass value="4.548"/>
      <inertia ixx="0.028891" ixy="0" ixz="0" iyy="0.024654" iyz="0" izz="0.032450"/>
    </inertial>
    <visual>
      <geometry><mesh filename="laptop_0_body.obj"/></geometry>
      <material name="laptop_0_body"><color rgba="0.9000 0.1350 0.1350 1.0000"/></material>
    </visual>
    <visual>
      <geometry><mesh filename="laptop_0_trim.obj"/></geometry>
      <material name="laptop_0_trim"><color rgba="0.1800 0.1800 0.2000 1.0000"/></material>
    </visual>
    <collision>
      <origin xyz="0.0000 0.0000 0.0834"/>
      <geometry><box size="0.1929 0.2200 0.1668"/></geometry>
    </collision>
  </link>
</robot>
