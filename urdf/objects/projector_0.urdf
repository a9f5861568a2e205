<?xml version="1.0"?>
<!-- projector variant 0: written by robot.bullet.models; do not edit. -->
<robot name="projector_0">
  <link name="base_link">
    <inertial>
      <origin xyz="0.0000 0.0000 0.0850"/>
      <mass value="3.972"/>
      <inertia ixx="0.020290" ixy="0" ixz="0" iyy="0.022806" iyz="0" izz="0.023964"/>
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
      <origin xyz="0.0000 0.0000 0.0850"/>
      <geometry><box size="0.2000 0.1800 0.1700"/></geometry>
    </collision>
  </link>
</robot>
