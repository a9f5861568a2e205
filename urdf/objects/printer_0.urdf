<?xml version="1.0"?>
<!-- printer variant 0: written by robot.bullet.models; do not edit. -->
<robot name="printer_0">
  <link name="base_link">
    <inertial>
      <origin xyz="0.0000 0.0000 0.1160"/>
      <mass value="5.965"/>
      <inertia ixx="0.050814" ixy="0" ixz="0" iyy="0.043768" iyz="0" izz="0.041072"/>
    </inertial>
    <visual>
      <geometry><mesh filename="printer_0_body.obj"/></geometry>
      <material name="printer_0_body"><color rgba="0.1350 0.9000 0.4410 1.0000"/></material>
    </visual>
    <visual>
      <geometry><mesh filename="printer_0_trim.obj"/></geometry>
      <material name="printer_0_trim"><color rgba="0.1800 0.1800 0.2000 1.0000"/></material>
    </visual>
    <visual>
      <geometry><mesh filename="printer_0_label.obj"/></geometry>
      <material name="printer_0_label"><color rgba="1.0000 1.0000 1.0000 1.0000"/></material>
    </visual>
    <collision>
      <origin xyz="0.0000 0.0000 0.1160"/>
      <geometry><box size="0.1850 0.2200 0.2320"/></geometry>
    </collision>
  </link>
</robot>
