<?xml version="1.0"?>
<!-- printer variant 2: written by robot.bullet.models; do not edit. -->
<robot name="printer_2">
  <link name="base_link">
    <inertial>
      <origin xyz="0.0000 0.0000 0.0754"/>
      <mass value="3.558"/>
      <inertia ixx="0.019146" ixy="0" ixz="0" iyy="0.015927" iyz="0" izz="0.021603"/>
    </inertial>
    <visual>
      <geometry><mesh filename="printer_2_body.obj"/></geometry>
      <material name="printer_2_body"><color rgba="0.1350 0.9000 0.4655 1.0000"/></material>
    </visual>
    <visual>
      <geometry><mesh filename="printer_2_trim.obj"/></geometry>
      <material name="printer_2_trim"><color rgba="0.1800 0.1800 0.2000 1.0000"/></material>
    </visual>
    <collision>
      <origin xyz="0.0000 0.0000 0.0754"/>
      <geometry><box size="0.1761 0.2046 0.1507"/></geometry>
    </collision>
  </link>
</robot>
