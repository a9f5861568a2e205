<?xml version="1.0"?>
<!-- phone variant 1: written by robot.bullet.models; do not edit. -->
<robot name="phone_1">
  <link name="base_link">
    <inertial>
      <origin xyz="0.0000 0.0000 0.0478"/>
      <mass value="2.243"/>
      <inertia ixx="0.008933" ixy="0" ixz="0" iyy="0.007261" iyz="0" izz="0.012784"/>
    </inertial>
    <visual>
      <geometry><mesh filename="phone_1_body.obj"/></geometry>
      <material name="phone_1_body"><color rgba="0.7518 0.1350 0.9000 1.0000"/></material>
    </visual>
    <visual>
      <geometry><mesh filename="phone_1_trim.obj"/></geometry>
      <material name="phone_1_trim"><color rgba="0.1800 0.1800 0.2000 1.0000"/></material>
    </visual>
    <visual>
      <geometry><mesh filename="phone_1_label.obj"/></geometry>
      <material name="phone_1_label"><color rgba="1.0000 1.0000 1.0000 1.0000"/></material>
    </visual>
    <collision>
      <origin xyz="0.0000 0.0000 0.0478"/>
      <geometry><box size="0.1724 0.1966 0.0955"/></geometry>
    </collision>
  </link>
</robot>
