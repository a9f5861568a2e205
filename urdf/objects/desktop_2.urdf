<?xml version="1.0"?>
<!-- desktop variant 2: written by robot.bullet.models; do not edit. -->
<robot name="desktop_2">
  <link name="base_link">
    <inertial>
      <origin xyz="0.0000 0.0000 0.1565"/>
      <mass value="4.752"/>
      <inertia ixx="0.043897" ixy="0" ixz="0" iyy="0.056168" iyz="0" izz="0.022424"/>
    </inertial>
    <visual>
      <geometry><mesh filename="desktop_2_body.obj"/></geometry>
      <material name="desktop_2_body"><color rgba="0.9000 0.6326 0.1350 1.0000"/></material>
    </visual>
    <visual>
      <geometry><mesh filename="desktop_2_trim.obj"/></geometry>
      <material name="desktop_2_trim"><color rgba="0.1800 0.1800 0.2000 1.0000"/></material>
    </visual>
    <visual>
      <geometry><mesh filename="desktop_2_label.obj"/></geometry>
      <material name="desktop_2_label"><color rgba="1.0000 1.0000 1.0000 1.0000"/></material>
    </visual>
    <collision>
      <origin xyz="0.0000 0.0000 0.1565"/>
      <geometry><box size="0.2093 0.1132 0.3131"/></geometry>
    </collision>
  </link>
</robot>
