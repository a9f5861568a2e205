<?xml version="1.0"?>
<!-- router variant 1: written by robot.bullet.models; do not edit. -->
<robot name="router_1">
  <link name="base_link">
    <inertial>
      <origin xyz="0.0000 0.0000 0.0999"/>
      <mass value="3.585"/>
      <inertia ixx="0.022168" ixy="0" ixz="0" iyy="0.018465" iyz="0" izz="0.016791"/>
    </inertial>
    <visual>
      <geometry><mesh filename="router_1_body.obj"/></geometry>
      <material name="router_1_body"><color rgba="0.9000 0.1350 0.6305 1.0000"/></material>
    </visual>
    <visual>
      <geometry><mesh filename="router_1_trim.obj"/></geometry>
      <material name="router_1_trim"><color rgba="0.1800 0.1800 0.2000 1.0000"/></material>
    </visual>
    <visual>
      <geometry><mesh filename="router_1_label.obj"/></geometry>
      <material name="router_1_label"><color rgba="1.0000 1.0000 1.0000 1.0000"/></material>
    </visual>
    <collision>
      <origin xyz="0.0000 0.0000 0.0999"/>
      <geometry><box size="0.1480 0.1852 0.1998"/></geometry>
    </collision>
  </link>
</robot>
