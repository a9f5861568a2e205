<?xml version="1.0"?>
<!-- keyboard variant 2: written by robot.bullet.models; do not edit. -->
<robot name="keyboard_2">
  <link name="base_link">
    <inertial>
      <origin xyz="0.0000 0.0000 0.0571"/>
      <mass value="2.531"/>
      <inertia ixx="0.012959" ixy="0" ixz="0" iyy="0.007371" iyz="0" izz="0.014828"/>
    </inertial>
    <visual>
      <geometry><mesh filename="keyboard_2_body.obj"/></geometry>
      <material name="keyboard_2_body"><color rgba="0.3276 0.9000 0.1350 1.0000"/></material>
    </visual>
    <visual>
      <geometry><mesh filename="keyboard_2_trim.obj"/></geometry>
      <material name="keyboard_2_trim"><color rgba="0.1800 0.1800 0.2000 1.0000"/></material>
    </visual>
    <visual>
      <geometry><mesh filename="keyboard_2_label.obj"/></geometry>
      <material name="keyboard_2_label"><color rgba="1.0000 1.0000 1.0000 1.0000"/></material>
    </visual>
    <collision>
      <origin xyz="0.0000 0.0000 0.0571"/>
      <geometry><box size="0.1480 0.2200 0.1142"/></geometry>
    </collision>
  </link>
</robot>
