<?xml version="1.0"?>
<!-- router variant 2: written by robot.bullet.models; do not edit. -->
<robot name="router_2">
  <link name="base_link">
    <inertial>
      <origin xyz="0.0000 0.0000 0.0999"/>
      <mass value="3.58"/>
      <inertia ixx="0.022104" ixy="0" ixz="0" iyy="0.018452" iyz="0" izz="0.016722"/>
    </inertial>
    <visual>
      <geometry><mesh filename="router_2_body.obj"/></geometry>
      <material name="router_2_body"><color rgba="0.9000 0.1350 0.6149 1.0000"/></material>
    </visual>
    <visual>
      <geometry><mesh filename="router_2_trim.obj"/></geometry>
      <material name="router_2_trim"><color rgba="0.1800 0.1800 0.2000 1.0000"/></material>
    </visual>
    <visual>
      <geometry><mesh filename="router_2_label.obj"/></geometry>
      <material name="router_2_label"><color rgba="1.0000 1.0000 1.0000 1.0000"/></material>
    </visual>
    <collision>
      <origin xyz="0.0000 0.0000 0.0999"/>
      <geometry><box size="0.1480 0.1848 0.1999"/></geometry>
    </collision>
  </link>
</robot>
