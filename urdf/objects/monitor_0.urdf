<?xml version="1.0"?>
<!-- monitor variant 0: written by robot.bullet.models; do not edit. -->
<robot name="monitor_0">
  <link name="base_link">
    <inertial>
      <origin xyz="0.0000 0.0000 0.1450"/>
      <mass value="5.965"/>
      <inertia ixx="0.065864" ixy="0" ixz="0" iyy="0.052693" iyz="0" izz="0.034947"/>
    </inertial>
    <visual>
      <geometry><mesh filename="monitor_0_body.obj"/></geometry>
      <material name="monitor_0_body"><color rgba="0.7470 0.9000 0.1350 1.0000"/></material>
    </visual>
    <visual>
      <geometry><mesh filename="monitor_0_trim.obj"/></geometry>
      <material name="monitor_0_trim"><color rgba="0.1800 0.1800 0.2000 1.0000"/></material>
    </visual>
    <visual>
      <geometry><mesh filename="monitor_0_label.obj"/></geometry>
      <material name="monitor_0_label"><color rgba="1.0000 1.0000 1.0000 1.0000"/></material>
    </visual>
    <collision>
      <origin xyz="0.0000 0.0000 0.1450"/>
      <geometry><box size="0.1480 0.2200 0.2900"/></geometry>
    </collision>
  </link>
</robot>
