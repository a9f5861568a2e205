<?xml version="1.0"?>
<!-- keyboard variant 0: written by robot.bullet.models; do not edit. -->
<robot name="keyboard_0">
  <link name="base_link">
    <inertial>
      <origin xyz="0.0000 0.0000 0.0575"/>
      <mass value="2.547"/>
      <inertia ixx="0.013080" ixy="0" ixz="0" iyy="0.007456" iyz="0" izz="0.014922"/>
    </inertial>
    <visual>
      <geometry><mesh filename="keyboard_0_body.obj"/></geometry>
      <material name="keyboard_0_body"><color rgba="0.2880 0.9000 0.1350 1.0000"/></material>
    </visual>
    <visual>
      <geometry><mesh filename="keyboard_0_trim.obj"/></geometry>
      <material name="keyboard_0_trim"><color rgba="0.1800 0.1800 0.2000 1.0000"/></material>
    </visual>
    <visual>
      <geometry><mesh filename="keyboard_0_label.obj"/></geometry>
      <material name="keyboard_0_label"><color rgba="1.0000 1.0000 1.0000 1.0000"/></material>
    </visual>
    <collision>
      <origin xyz="0.0000 0.0000 0.0575"/>
      <geometry><box size="0.1480 0.2200 0.1150"/></geometry>
    </collision>
  </link>
</robot>
