<?xml version="1.0"?>
<!-- keyboard variant 1: written by robot.bullet.models; do not edit. -->
<robot name="keyboard_1">
  <link name="base_link">
    <inertial>
      <origin xyz="0.0000 0.0000 0.0562"/>
      <mass value="2.497"/>
      <inertia ixx="0.012703" ixy="0" ixz="0" iyy="0.007190" iyz="0" izz="0.014629"/>
    </inertial>
    <visual>
      <geometry><mesh filename="keyboard_1_body.obj"/></geometry>
      <material name="keyboard_1_body"><color rgba="0.3187 0.9000 0.1350 1.0000"/></material>
    </visual>
    <visual>
      <geometry><mesh filename="keyboard_1_trim.obj"/></geometry>
      <material name="keyboard_1_trim"><color rgba="0.1800 0.1800 0.2000 1.0000"/></material>
    </visual>
    <visual>
      <geometry><mesh filename="keyboard_1_label.obj"/></geometry>
      <material name="keyboard_1_label"><color rgba="1.0000 1.0000 1.0000 1.0000"/></material>
    </visual>
    <collision>
      <origin xyz="0.0000 0.0000 0.0562"/>
      <geometry><box size="0.1480 0.2200 0.1125"/></geometry>
    </collision>
  </link>
</robot>
