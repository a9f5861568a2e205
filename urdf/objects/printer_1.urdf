<?xml version="1.0"?>
<!-- printer variant 1: written by robot.bullet.models; do not edit. -->
<robot name="printer_1">
  <link name="base_link">
    <inertial>
      <origin xyz="0.0000 0.0000 0.1180"/>
      <mass value="5.64"/>
      <inertia ixx="0.048925" ixy="0" ixz="0" iyy="0.039988" iyz="0" izz="0.036558"/>
    </inertial>
    <visual>
      <geometry><mesh filename="printer_1_body.obj"/></geometry>
      <material name="printer_1_body"><color rgba="0.1350 0.9000 0.4766 1.0000"/></material>
    </visual>
    <visual>
      <geometry><mesh filename="printer_1_trim.obj"/></geometry>
      <material name="printer_1_trim"><color rgba="0.1800 0.1800 0.2000 1.0000"/></material>
    </visual>
    <visual>
      <geometry><mesh filename="printer_1_label.obj"/></geometry>
      <material name="printer_1_label"><color rgba="1.0000 1.0000 1.0000 1.0000"/></material>
    </visual>
    <collision>
      <origin xyz="0.0000 0.0000 0.1180"/>
      <geometry><box size="0.1714 0.2200 0.2360"/></geometry>
    </collision>
  </link>
</robot>
