<?xml version="1.0"?>
<!-- laptop variant 2: written by robot.bullet.models; do not edit. -->
<robot name="laptop_2">
  <link name="base_link">
    <inertial>
      <origin xyz="0.0000 0.0000 0.1259"/>
      <mass value="6.33"/>
      <inertia ixx="0.057572" ixy="0" ixz="0" iyy="0.051818" iyz="0" izz="0.042495"/>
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
      <origin xyz="0.0000 0.0000 0.1259"/>
      <geometry><box size="0.1866 0.2139 0.2518"/></geometry>
    </collision>
  </link>
</robot>
