<?xml version="1.0"?>
<!-- monitor variant 1: written by robot.bullet.models; do not edit. -->
<robot name="monitor_1">
  <link name="base_link">
    <inertial>
      <origin xyz="0.0000 0.0000 0.1204"/>
      <mass value="3.373"/>
      <inertia ixx="0.029015" ixy="0" ixz="0" iyy="0.019106" iyz="0" izz="0.015530"/>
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
      <origin xyz="0.0000 0.0000 0.1204"/>
      <geometry><box size="0.1000 0.2127 0.2408"/></geometry>
    </collision>
  </link>
</robot>
