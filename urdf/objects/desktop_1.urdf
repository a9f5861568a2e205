<?xml version="1.0"?>
<!-- desktop variant 1: written by robot.bullet.models; do not edit. -->
<robot name="desktop_1">
  <link name="base_link">
    <inertial>
      <origin xyz="0.0000 0.0000 0.1592"/>
      <mass value="4.603"/>
      <inertia ixx="0.042937" ixy="0" ixz="0" iyy="0.057283" iyz="0" izz="0.022459"/>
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
      <origin xyz="0.0000 0.0000 0.1592"/>
      <geometry><box size="0.2190 0.1028 0.3184"/></geometry>
    </collision>
  </link>
</robot>
