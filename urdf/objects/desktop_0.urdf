<?xml version="1.0"?>
<!-- desktop variant 0: written by robot.bullet.models; do not edit. -->
<robot name="desktop_0">
  <link name="base_link">
    <inertial>
      <origin xyz="0.0000 0.0000 0.1600"/>
      <mass value="6.125"/>
      <inertia ixx="0.063447" ixy="0" ixz="0" iyy="0.073717" iyz="0" izz="0.032630"/>
    </inertial>
    <visual>
      <geometry><mesh filename="desktop_0_body.obj"/></geometry>
      <material name="desktop_0_body"><color rgba="0.9000 0.5940 0.1350 1.0000"/></material>
    </visual>
    <visual>
      <geometry><mesh filename="desktop_0_trim.obj"/></geometry>
      <material name="desktop_0_trim"><color rgba="0.1800 0.1800 0.2000 1.0000"/></material>
    </visual>
    <visual>
      <geometry><mesh filename="desktop_0_label.obj"/></geometry>
      <material name="desktop_0_label"><color rgba="1.0000 1.0000 1.0000 1.0000"/></material>
    </visual>
    <collision>
      <origin xyz="0.0000 0.0000 0.1600"/>
      <geometry><box size="0.2050 0.1480 0.3200"/></geometry>
    </collision>
  </link>
</robot>
