<?xml version="1.0"?>
<!-- camera variant 2: written by robot.bullet.models; do not edit. -->
<robot name="camera_2">
  <link name="base_link">
    <inertial>
      <origin xyz="0.0000 0.0000 0.1405"/>
      <mass value="4.169"/>
      <inertia ixx="0.035057" ixy="0" ixz="0" iyy="0.035794" iyz="0" izz="0.015957"/>
    </inertial>
    <visual>
      <geometry><mesh filename="camera_2_body.obj"/></geometry>
      <material name="camera_2_body"><color rgba="0.2799 0.1350 0.9000 1.0000"/></material>
    </visual>
    <visual>
      <geometry><mesh filename="camera_2_trim.obj"/></geometry>
      <material name="camera_2_trim"><color rgba="0.1800 0.1800 0.2000 1.0000"/></material>
    </visual>
    <visual>
      <geometry><mesh filename="camera_2_label.obj"/></geometry>
      <material name="camera_2_label"><color rgba="1.0000 1.0000 1.0000 1.0000"/></material>
    </visual>
    <collision>
      <origin xyz="0.0000 0.0000 0.1405"/>
      <geometry><box size="0.1550 0.1480 0.2811"/></geometry>
    </collision>
  </link>
</robot>
