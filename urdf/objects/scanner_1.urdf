<?xml version="1.0"?>
<!-- scanner variant 1: written by robot.bullet.models; do not edit. -->
<robot name="scanner_1">
  <link name="base_link">
    <inertial>
      <origin xyz="0.0000 0.0000 0.0721"/>
      <mass value="3.306"/>
      <inertia ixx="0.018827" ixy="0" ixz="0" iyy="0.012724" iyz="0" izz="0.020082"/>
    </inertial>
    <visual>
      <geometry><mesh filename="scanner_1_body.obj"/></geometry>
      <material name="scanner_1_body"><color rgba="0.1350 0.8756 0.9000 1.0000"/></material>
    </visual>
    <visual>
      <geometry><mesh filename="scanner_1_trim.obj"/></geometry>
      <material name="scanner_1_trim"><color rgba="0.1800 0.1800 0.2000 1.0000"/></material>
    </visual>
    <visual>
      <geometry><mesh filename="scanner_1_label.obj"/></geometry>
      <material name="scanner_1_label"><color rgba="1.0000 1.0000 1.0000 1.0000"/></material>
    </visual>
    <collision>
      <origin xyz="0.0000 0.0000 0.0721"/>
      <geometry><box size="0.1593 0.2180 0.1443"/></geometry>
    </collision>
  </link>
</robot>
