<?xml version="1.0"?>
<!-- phone variant 0: written by robot.bullet.models; do not edit. -->
<robot name="phone_0">
  <link name="base_link">
    <inertial>
      <origin xyz="0.0000 0.0000 0.0878"/>
      <mass value="3.333"/>
      <inertia ixx="0.017554" ixy="0" ixz="0" iyy="0.015665" iyz="0" izz="0.016109"/>
    </inertial>
    <visual>
      <geometry><mesh filename="phone_0_body.obj"/></geometry>
      <material name="phone_0_body"><color rgba="0.7470 0.1350 0.9000 1.0000"/></material>
    </visual>
    <visual>
      <geometry><mesh filename="phone_0_trim.obj"/></geometry>
      <material name="phone_0_trim"><color rgba="0.1800 0.1800 0.2000 1.0000"/></material>
    </visual>
    <visual>
      <geometry><mesh filename="phone_0_label.obj"/></geometry>
      <material name="phone_0_label"><color rgba="1.0000 1.0000 1.0000 1.0000"/></material>
    </visual>
    <collision>
      <origin xyz="0.0000 0.0000 0.0878"/>
      <geometry><box size="0.1600 0.1800 0.1755"/></geometry>
    </collision>
  </link>
</robot>
