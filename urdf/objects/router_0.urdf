<?xml version="1.0"?>
<!-- router variant 0: written by robot.bullet.models; do not edit. -->
<robot name="router_0">
  <link name="base_link">
    <inertial>
      <origin xyz="0.0000 0.0000 0.1000"/>
      <mass value="3.852"/>
      <inertia ixx="0.025680" ixy="0" ixz="0" iyy="0.019871" iyz="0" izz="0.019871"/>
    </inertial>
    <visual>
      <geometry><mesh filename="router_0_body.obj"/></geometry>
      <material name="router_0_body"><color rgba="0.9000 0.1350 0.5940 1.0000"/></material>
    </visual>
    <visual>
      <geometry><mesh filename="router_0_trim.obj"/></geometry>
      <material name="router_0_trim"><color rgba="0.1800 0.1800 0.2000 1.0000"/></material>
    </visual>
    <visual>
      <geometry><mesh filename="router_0_label.obj"/></geometry>
      <material name="router_0_label"><color rgba="1.0000 1.0000 1.0000 1.0000"/></material>
    </visual>
    <collision>
      <origin xyz="0.0000 0.0000 0.1000"/>
      <geometry><box size="0.1480 0.2000 0.2000"/></geometry>
    </collision>
  </link>
</robot>
