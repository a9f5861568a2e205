<?xml version="1.0"?>
<!-- laptop variant 2: written by robot.bullet.models; do not edit. -->
<robot name="laptop_2">
  <link name="base_link">
    <inertial>
      <origin xyz="0.0000 0.0000 0.0852"/>
      <mass value="4.551"/>
      <inertia ixx="0.029364" ixy="0" ixz="0" iyy="0.024559" iyz="0" izz="0.031906"/>
    </inertial>
    <visual>
      <geometry><mesh filename="laptop_2_body.obj"/></geometry>
      <material name="laptop_2_body"><color rgba="0.9000 0.1615 0.1350 1.0000"/></material>
    </visual>
    <visual>
      <geometry><mesh filename="laptop_2_trim.obj"/></geometry>
      <material name="laptop_2_trim"><color rgba="0.1800 0.1800 0.2000 1.0000"/></material>
    </visual>
    <visual>
      <geometry><mesh filename="laptop_2_label.obj"/></geometry>
      <material name="laptop_2_label"><color rgba="1.0000 1.0000 1.0000 1.0000"/></material>
    </visual>
    <collision>
      <origin xyz="0.0000 0.0000 0.0852"/>
      <geometry><box size="0.1890 0.2200 0.1704"/></geometry>
    </collision>
  </link>
</robot>
