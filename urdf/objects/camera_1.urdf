<?xml version="1.0"?>
<!-- camera variant 1: written by robot.bullet.models; do not edit. -->
<robot name="camera_1">
  <link name="base_link">
    <inertial>
      <origin xyz="0.0000 0.0000 0.1363"/>
      <mass value="4.052"/>
      <inertia ixx="0.032484" ixy="0" ixz="0" iyy="0.033201" iyz="0" izz="0.015509"/>
    </inertial>
    <visual>
      <geometry><mesh filename="camera_1_body.obj"/></geometry>
      <material name="camera_1_body"><color rgba="0.2572 0.1350 0.9000 1.0000"/></material>
    </visual>
    <visual>
      <geometry><mesh filename="camera_1_trim.obj"/></geometry>
      <material name="camera_1_trim"><color rgba="0.1800 0.1800 0.2000 1.0000"/></material>
    </visual>
    <visual>
      <geometry><mesh filename="camera_1_label.obj"/></geometry>
      <material name="camera_1_label"><color rgba="1.0000 1.0000 1.0000 1.0000"/></material>
    </visual>
    <collision>
      <origin xyz="0.0000 0.0000 0.1363"/>
      <geometry><box size="0.1550 0.1480 0.2726"/></geometry>
    </collision>
  </link>
</robot>
