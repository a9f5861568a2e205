<?xml version="1.0"?>
<!-- phone variant 2: written by robot.bullet.models; do not edit. -->
<robot name="phone_2">
  <link name="base_link">
    <inertial>
      <origin xyz="0.0000 0.0000 0.0478"/>
      <mass value="2.212"/>
      <inertia ixx="0.008735" ixy="0" ixz="0" iyy="0.007044" iyz="0" izz="0.012417"/>
    </inertial>
    <visual>
      <geometry><mesh filename="phone_2_body.obj"/></geometry>
      <material name="phone_2_body"><color rgba="0.7841 0.1350 0.9000 1.0000"/></material>
    </visual>
    <visual>
      <geometry><mesh filename="phone_2_trim.obj"/></geometry>
      <material name="phone_2_trim"><color rgba="0.1800 0.1800 0.2000 1.0000"/></material>
    </visual>
    <visual>
      <geometry><mesh filename="phone_2_label.obj"/></geometry>
      <material name="phone_2_label"><color rgba="1.0000 1.0000 1.0000 1.0000"/></material>
    </visual>
    <collision>
      <origin xyz="0.0000 0.0000 0.0478"/>
      <geometry><box size="0.1706 0.1956 0.0955"/></geometry>
    </collision>
  </link>
</robot>
