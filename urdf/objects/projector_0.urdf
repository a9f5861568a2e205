<?xml version="1.0"?>
<!-- projector variant 0: written by robot.bullet.models; do not edit. -->
<robot name="projector_0">
  <link name="base_link">
    <inertial>
      <origin xyz="0.0000 0.0000 0.0450"/>
      <mass value="2.371"/>
      <inertia ixx="0.008584" ixy="0" ixz="0" iyy="0.009823" iyz="0" izz="0.015206"/>
    </inertial>
    <visual>
      <geometry><mesh filename="projector_0_body.obj"/></geometry>
      <material name="projector_0_body"><color rgba="0.1350 0.4410 0.9000 1.0000"/></material>
    </visual>
    <visual>
      <geometry><mesh filename="projector_0_trim.obj"/></geometry>
      <material name="projector_0_trim"><color rgba="0.1800 0.1800 0.2000 1.0000"/></material>
    </visual>
    <visual>
      <geometry><mesh filename="projector_0_label.obj"/></geometry>
      <material name="projector_0_label"><color rgba="1.0000 1.0000 1.0000 1.0000"/></material>
    </visual>
    <collision>
      <origin xyz="0.0000 0.0000 0.0450"/>
      <geometry><box size="0.2040 0.1880 0.0900"/></geometry>
    </collision>
  </link>
</robot>
