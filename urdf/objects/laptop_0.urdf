<?xml version="1.0"?>
<!-- laptop variant 0: written by robot.bullet.models; do not edit. -->
<robot name="laptop_0">
  <link name="base_link">
    <inertial>
      <origin xyz="0.0000 0.0000 0.1234"/>
      <mass value="6.586"/>
      <inertia ixx="0.059999" ixy="0" ixz="0" iyy="0.053863" iyz="0" izz="0.046991"/>
    </inertial>
    <visual>
      <geometry><mesh filename="laptop_0_body.obj"/></geometry>
      <material name="laptop_0_body"><color rgba="0.9000 0.1350 0.1350 1.0000"/></material>
    </visual>
    <visual>
      <geometry><mesh filename="laptop_0_trim.obj"/></geometry>
      <material name="laptop_0_trim"><color rgba="0.1800 0.1800 0.2000 1.0000"/></material>
    </visual>
    <visual>
      <geometry><mesh filename="laptop_0_label.obj"/></geometry>
      <material name="laptop_0_label"><color rgba="1.0000 1.0000 1.0000 1.0000"/></material>
    </visual>
    <collision>
      <origin xyz="0.0000 0.0000 0.1234"/>
      <geometry><box size="0.1929 0.2200 0.2468"/></geometry>
    </collision>
  </link>
</robot>
