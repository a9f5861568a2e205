<?xml version="1.0"?>
<!-- projector variant 1: written by robot.bullet.models; do not edit. -->
<robot name="projector_1">
  <link name="base_link">
    <inertial>
      <origin xyz="0.0000 0.0000 0.0882"/>
      <mass value="3.749"/>
      <inertia ixx="0.018366" ixy="0" ixz="0" iyy="0.021707" iyz="0" izz="0.020632"/>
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
      <origin xyz="0.0000 0.0000 0.0882"/>
      <geometry><box size="0.1959 0.1664 0.1764"/></geometry>
    </collision>
  </link>
</robot>
