<?xml version="1.0"?>
<!-- desktop variant 1: written by robot.bullet.models; do not edit. -->
<robot name="desktop_1">
  <link name="base_link">
    <inertial>
      <origin xyz="0.0000 0.0000 0.1594"/>
      <mass value="6.387"/>
      <inertia ixx="0.065746" ixy="0" ixz="0" iyy="0.078698" iyz="0" izz="0.036269"/>
    </inertial>
    <visual>
      <geometry><mesh filename="desktop_1_body.obj"/></geometry>
      <material name="desktop_1_body"><color rgba="0.9000 0.5659 0.1350 1.0000"/></material>
    </visual>
    <visual>
      <geometry><mesh filename="desktop_1_trim.obj"/></geometry>
      <material name="desktop_1_trim"><color rgba="0.1800 0.1800 0.2000 1.0000"/></material>
    </visual>
    <visual>
      <geometry><mesh filename="desktop_1_label.obj"/></geometry>
      <material name="desktop_1_label"><color rgba="1.0000 1.0000 1.0000 1.0000"/></material>
    </visual>
    <collision>
      <origin xyz="0.0000 0.0000 0.1594"/>
      <geometry><box size="0.2150 0.1480 0.3188"/></geometry>
    </collision>
  </link>
</robot>
