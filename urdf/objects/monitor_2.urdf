<?xml version="1.0"?>
<!-- monitor variant 2: written by robot.bullet.models; do not edit. -->
<robot name="monitor_2">
  <link name="base_link">
    <inertial>
      <origin xyz="0.0000 0.0000 0.1429"/>
      <mass value="5.882"/>
      <inertia ixx="0.063749" ixy="0" ixz="0" iyy="0.050761" iyz="0" izz="0.034461"/>
    </inertial>
    <visual>
      <geometry><mesh filename="monitor_2_body.obj"/></geometry>
      <material name="monitor_2_body"><color rgba="0.7263 0.9000 0.1350 1.0000"/></material>
    </visual>
    <visual>
      <geometry><mesh filename="monitor_2_trim.obj"/></geometry>
      <material name="monitor_2_trim"><color rgba="0.1800 0.1800 0.2000 1.0000"/></material>
    </visual>
    <visual>
      <geometry><mesh filename="monitor_2_label.obj"/></geometry>
      <material name="monitor_2_label"><color rgba="1.0000 1.0000 1.0000 1.0000"/></material>
    </visual>
    <collision>
      <origin xyz="0.0000 0.0000 0.1429"/>
      <geometry><box size="0.1480 0.2200 0.2858"/></geometry>
    </collision>
  </link>
</robot>
