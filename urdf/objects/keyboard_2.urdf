<?xml version="1.0"?>
<!-- keyboard variant 2: written by robot.bullet.models; do not edit. -->
<robot name="keyboard_2">
  <link name="base_link">
    <inertial>
      <origin xyz="0.0000 0.0000 0.0171"/>
      <mass value="0.704"/>
      <inertia ixx="0.002908" ixy="0" ixz="0" iyy="0.000537" iyz="0" izz="0.003308"/>
    </inertial>
    <visual>
      <geometry><mesh filename="keyboard_2_body.obj"/></geometry>
      <material name="keyboard_2_body"><color rgba="0.3276 0.9000 0.1350 1.0000"/></material>
    </visual>
    <visual>
      <geometry><mesh filename="keyboard_2_trim.obj"/></geometry>
      <material name="keyboard_2_trim"><color rgba="0.1800 0.1800 0.2000 1.0000"/></material>
    </visual>
    <collision>
      <origin xyz="0.0000 0.0000 0.0171"/>
      <geometry><box size="0.0894 0.2200 0.0342"/></geometry>
    </collision>
  </link>
</robot>
