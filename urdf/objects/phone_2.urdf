<?xml version="1.0"?>
<!-- phone variant 2: written by robot.bullet.models; do not edit. -->
<robot name="phone_2">
  <link name="base_link">
    <inertial>
      <origin xyz="0.0000 0.0000 0.0878"/>
      <mass value="3.512"/>
      <inertia ixx="0.019317" ixy="0" ixz="0" iyy="0.016748" iyz="0" izz="0.018037"/>
    </inertial>
    <visual>
      <geometry><mesh filename="phone_2_body.obj"/></geometry>
      <material name="phone_2_body"><color rgba="0.7841 0.1350 0.9000 1.0000"/></material>
    </visual>
    <visual>
      <geometry><mesh filename="phone_2_trim.obj"/></geometry>
      <material name="phone_2_trim"><color rgba="0.1800 0.1800 0.2000 1.0000"/></material>
    </visual>
    <visual>
      <geometry><mesh filename="phone_2_label.obj"/></geometry>
      <material name="phone_2_label"><color rgba="1.0000 1.0000 1.0000 1.0000"/></material>
    </visual>
    <collision>
      <origin xyz="0.0000 0.0000 0.0878"/>
      <geometry><box size="0.1626 0.1876 0.1755"/></geometry>
    </collision>
  </link>
</robot>
