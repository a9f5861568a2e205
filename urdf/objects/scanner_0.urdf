<?xml version="1.0"?>
<!-- scanner variant 0: written by robot.bullet.models; do not edit. -->
<robot name="scanner_0">
  <link name="base_link">
    <inertial>
      <origin xyz="0.0000 0.0000 0.0725"/>
      <mass value="3.362"/>
      <inertia ixx="0.019451" ixy="0" ixz="0" iyy="0.013063" iyz="0" izz="0.020732"/>
    </inertial>
    <visual>
      <geometry><mesh filename="scanner_0_body.obj"/></geometry>
      <material name="scanner_0_body"><color rgba="0.1350 0.9000 0.9000 1.0000"/></material>
    </visual>
    <visual>
      <geometry><mesh filename="scanner_0_trim.obj"/></geometry>
      <material name="scanner_0_trim"><color rgba="0.1800 0.1800 0.2000 1.0000"/></material>
    </visual>
    <visual>
      <geometry><mesh filename="scanner_0_label.obj"/></geometry>
      <material name="scanner_0_label"><color rgba="1.0000 1.0000 1.0000 1.0000"/></material>
    </visual>
    <collision>
      <origin xyz="0.0000 0.0000 0.0725"/>
      <geometry><box size="0.1600 0.2200 0.1450"/></geometry>
    </collision>
  </link>
</robot>
