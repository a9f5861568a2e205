<?xml version="1.0"?>
<!-- camera variant 2: written by robot.bullet.models; do not edit. -->
<robot name="camera_2">
  <link name="base_link">
    <inertial>
      <origin xyz="0.0000 0.0000 0.1307"/>
      <mass value="3.704"/>
      <inertia ixx="0.027147" ixy="0" ixz="0" iyy="0.028513" iyz="0" izz="0.013466"/>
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
      <origin xyz="0.0000 0.0000 0.1307"/>
      <geometry><box size="0.1550 0.1400 0.2614"/></geometry>
    </collision>
  </link>
</robot>
