<?xml version="1.0"?>
<!-- monitor variant 2: written by robot.bullet.models; do not edit. -->
<robot name="monitor_2">
  <link name="base_link">
    <inertial>
      <origin xyz="0.0000 0.0000 0.1216"/>
      <mass value="3.304"/>
      <inertia ixx="0.029609" ixy="0" ixz="0" iyy="0.018694" iyz="0" izz="0.015737"/>
    </inertial>
    <visual>
      <geometry><mesh filename="monitor_2_body.obj"/></geometry>
      <material name="monitor_2_body"><color rgba="0.7263 0.9000 0.1350 1.0000"/></material>
    </visual>
    <visual>
      <geometry><mesh filename="monitor_2_trim.obj"/></geometry>
      <material name="monitor_2_trim"><color rgba="0.1800 0.1800 0.2000 1.0000"/></material>
    </visual>
    <collision>
      <origin xyz="0.0000 0.0000 0.1216"/>
      <geometry><box size="0.0936 0.2200 0.2432"/></geometry>
    </collision>
  </link>
</robot>
