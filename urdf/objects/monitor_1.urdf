<?xml version="1.0"?>
<!-- monitor variant 1: written by robot.bullet.models; do not edit. -->
<robot name="monitor_1">
  <link name="base_link">
    <inertial>
      <origin xyz="0.0000 0.0000 0.1404"/>
      <mass value="5.404"/>
      <inertia ixx="0.054377" ixy="0" ixz="0" iyy="0.045367" iyz="0" izz="0.028738"/>
    </inertial>
    <visual>
      <geometry><mesh filename="monitor_1_body.obj"/></geometry>
      <material name="monitor_1_body"><color rgba="0.7459 0.9000 0.1350 1.0000"/></material>
    </visual>
    <visual>
      <geometry><mesh filename="monitor_1_trim.obj"/></geometry>
      <material name="monitor_1_trim"><color rgba="0.1800 0.1800 0.2000 1.0000"/></material>
    </visual>
    <visual>
      <geometry><mesh filename="monitor_1_label.obj"/></geometry>
      <material name="monitor_1_label"><color rgba="1.0000 1.0000 1.0000 1.0000"/></material>
    </visual>
    <collision>
      <origin xyz="0.0000 0.0000 0.1404"/>
      <geometry><box size="0.1480 0.2047 0.2808"/></geometry>
    </collision>
  </link>
</robot>
