<?xml version="1.0"?>
<!-- printer variant 2: written by robot.bullet.models; do not edit. -->
<robot name="printer_2">
  <link name="base_link">
    <inertial>
      <origin xyz="0.0000 0.0000 0.1154"/>
      <mass value="5.287"/>
      <inertia ixx="0.041894" ixy="0" ixz="0" iyy="0.037111" iyz="0" izz="0.032101"/>
    </inertial>
    <visual>
      <geometry><mesh filename="printer_2_body.obj"/></geometry>
      <material name="printer_2_body"><color rgba="0.1350 0.9000 0.4655 1.0000"/></material>
    </visual>
    <visual>
      <geometry><mesh filename="printer_2_trim.obj"/></geometry>
      <material name="printer_2_trim"><color rgba="0.1800 0.1800 0.2000 1.0000"/></material>
    </visual>
    <visual>
      <geometry><mesh filename="printer_2_label.obj"/></geometry>
      <material name="printer_2_label"><color rgba="1.0000 1.0000 1.0000 1.0000"/></material>
    </visual>
    <collision>
      <origin xyz="0.0000 0.0000 0.1154"/>
      <geometry><box size="0.1761 0.2046 0.2307"/></geometry>
    </collision>
  </link>
</robot>
