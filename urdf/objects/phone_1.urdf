<?xml version="1.0"?>
<!-- phone variant 1: written by robot.bullet.models; do not edit. -->
<robot name="phone_1">
  <link name="base_link">
    <inertial>
      <origin xyz="0.0000 0.0000 0.0878"/>
      <mass value="3.566"/>
      <inertia ixx="0.019728" ixy="0" ixz="0" iyy="0.017185" iyz="0" izz="0.018608"/>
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
      <origin xyz="0.0000 0.0000 0.0878"/>
      <geometry><box size="0.1644 0.1886 0.1755"/></geometry>
    </collision>
  </link>
</robot>
