<?xml version="1.0"?>
<!-- scanner variant 2: written by robot.bullet.models; do not edit. -->
<robot name="scanner_2">
  <link name="base_link">
    <inertial>
      <origin xyz="0.0000 0.0000 0.0728"/>
      <mass value="3.483"/>
      <inertia ixx="0.020200" ixy="0" ixz="0" iyy="0.014113" iyz="0" izz="0.022010"/>
    </inertial>
    <visual>
      <geometry><mesh filename="scanner_2_body.obj"/></geometry>
      <material name="scanner_2_body"><color rgba="0.1350 0.8571 0.9000 1.0000"/></material>
    </visual>
    <visual>
      <geometry><mesh filename="scanner_2_trim.obj"/></geometry>
      <material name="scanner_2_trim"><color rgba="0.1800 0.1800 0.2000 1.0000"/></material>
    </visual>
    <visual>
      <geometry><mesh filename="scanner_2_label.obj"/></geometry>
      <material name="scanner_2_label"><color rgba="1.0000 1.0000 1.0000 1.0000"/></material>
    </visual>
    <collision>
      <origin xyz="0.0000 0.0000 0.0728"/>
      <geometry><box size="0.1656 0.2200 0.1456"/></geometry>
    </collision>
  </link>
</robot>
