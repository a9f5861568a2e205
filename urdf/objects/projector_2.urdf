<?xml version="1.0"?>
<!-- projector variant 2: written by robot.bullet.models; do not edit. -->
<robot name="projector_2">
  <link name="base_link">
    <inertial>
      <origin xyz="0.0000 0.0000 0.0863"/>
      <mass value="3.894"/>
      <inertia ixx="0.020698" ixy="0" ixz="0" iyy="0.021163" iyz="0" izz="0.022523"/>
    </inertial>
    <visual>
      <geometry><mesh filename="projector_2_body.obj"/></geometry>
      <material name="projector_2_body"><color rgba="0.1350 0.4519 0.9000 1.0000"/></material>
    </visual>
    <visual>
      <geometry><mesh filename="projector_2_trim.obj"/></geometry>
      <material name="projector_2_trim"><color rgba="0.1800 0.1800 0.2000 1.0000"/></material>
    </visual>
    <visual>
      <geometry><mesh filename="projector_2_label.obj"/></geometry>
      <material name="projector_2_label"><color rgba="1.0000 1.0000 1.0000 1.0000"/></material>
    </visual>
    <collision>
      <origin xyz="0.0000 0.0000 0.0863"/>
      <geometry><box size="0.1882 0.1844 0.1726"/></geometry>
    </collision>
  </link>
</robot>
