<?xml version="1.0"?>
<!-- camera variant 0: written by robot.bullet.models; do not edit. -->
<robot name="camera_0">
  <link name="base_link">
    <inertial>
      <origin xyz="0.0000 0.0000 0.1400"/>
      <mass value="4.154"/>
      <inertia ixx="0.034722" ixy="0" ixz="0" iyy="0.035456" iyz="0" izz="0.015899"/>
    </inertial>
    <visual>
      <geometry><mesh filename="camera_0_body.obj"/></geometry>
      <material name="camera_0_body"><color rgba="0.2880 0.1350 0.9000 1.0000"/></material>
    </visual>
    <visual>
      <geometry><mesh filename="camera_0_trim.obj"/></geometry>
      <material name="camera_0_trim"><color rgba="0.1800 0.1800 0.2000 1.0000"/></material>
    </visual>
    <visual>
      <geometry><mesh filename="camera_0_label.obj"/></geometry>
      <material name="camera_0_label"><color rgba="1.0000 1.0000 1.0000 1.0000"/></material>
    </visual>
    <collision>
      <origin xyz="0.0000 0.0000 0.1400"/>
      <geometry><box size="0.1550 0.1480 0.2800"/></geometry>
    </collision>
  </link>
</robot>
