<?xml version="1.0"?>
<!-- desktop variant 2: written by robot.bullet.models; do not edit. -->
<robot name="desktop_2">
  <link name="base_link">
    <inertial>
      <origin xyz="0.0000 0.0000 0.1574"/>
      <mass value="6.039"/>
      <inertia ixx="0.060903" ixy="0" ixz="0" iyy="0.071090" iyz="0" izz="0.032234"/>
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
      <origin xyz="0.0000 0.0000 0.1574"/>
      <geometry><box size="0.2053 0.1480 0.3148"/></geometry>
    </collision>
  </link>
</robot>
