<?xml version="1.0"?>
<!-- projector variant 1: written by robot.bullet.models; do not edit. -->
<robot name="projector_1">
  <link name="base_link">
    <inertial>
      <origin xyz="0.0000 0.0000 0.0482"/>
      <mass value="2.315"/>
      <inertia ixx="0.007657" ixy="0" ixz="0" iyy="0.009499" iyz="0" izz="0.013572"/>
    </inertial>
    <visual>
      <geometry><mesh filename="projector_1_body.obj"/></geometry>
      <material name="projector_1_body"><color rgba="0.1350 0.4211 0.9000 1.0000"/></material>
    </visual>
    <visual>
      <geometry><mesh filename="projector_1_trim.obj"/></geometry>
      <material name="projector_1_trim"><color rgba="0.1800 0.1800 0.2000 1.0000"/></material>
    </visual>
    <visual>
      <geometry><mesh filename="projector_1_label.obj"/></geometry>
      <material name="projector_1_label"><color rgba="1.0000 1.0000 1.0000 1.0000"/></material>
    </visual>
    <collision>
      <origin xyz="0.0000 0.0000 0.0482"/>
      <geometry><box size="0.1999 0.1744 0.0964"/></geometry>
    </collision>
  </link>
</robot>
