<?xml version="1.0"?>
<!--
  asppomdp robot: a small differential-drive base (two driven wheels on continuous joints,
  front and rear ball casters), a mast, and a camera with its optical frame.
  REP 103 units and axes (metres, kilograms, radians; x forward, y left, z up) and REP 105 frame
  names. base_link sits on the floor midway between the wheel contacts, so its planar pose is
  the robot's pose in the map frame. Footprint 0.20 m x 0.20 m; camera 0.485 m above the floor,
  pitched 15 degrees down. The casters are frictionless in the simulation (set in code).
-->
<robot name="asppomdp_diffbot">
  <material name="chassis"><color rgba="0.55 0.57 0.6 1"/></material>
  <material name="rubber"><color rgba="0.08 0.08 0.08 1"/></material>
  <material name="steel"><color rgba="0.7 0.7 0.72 1"/></material>
  <material name="lens"><color rgba="0.05 0.05 0.08 1"/></material>

  <link name="base_link">
    <inertial>
      <origin xyz="0 0 0.06"/>
      <mass value="4.0"/>
      <inertia ixx="0.00937" ixy="0" ixz="0" iyy="0.01417" iyz="0" izz="0.02187"/>
    </inertial>
    <visual>
      <origin xyz="0 0 0.06"/>
      <geometry><box size="0.20 0.16 0.05"/></geometry>
      <material name="chassis"/>
    </visual>
    <collision>
      <origin xyz="0 0 0.06"/>
      <geometry><box size="0.20 0.16 0.05"/></geometry>
    </collision>
  </link>

  <link name="left_wheel_link">
    <inertial>
      <mass value="0.2"/>
      <inertia ixx="0.0000679" ixy="0" ixz="0" iyy="0.0001225" iyz="0" izz="0.0000679"/>
    </inertial>
    <visual>
      <origin rpy="1.5707963 0 0"/>
      <geometry><cylinder radius="0.035" length="0.02"/></geometry>
      <material name="rubber"/>
    </visual>
    <collision>
      <origin rpy="1.5707963 0 0"/>
      <geometry><cylinder radius="0.035" length="0.02"/></geometry>
    </collision>
  </link>
  <joint name="left_wheel_joint" type="continuous">
    <parent link="base_link"/>
    <child link="left_wheel_link"/>
    <origin xyz="0 0.09 0.035"/>
    <axis xyz="0 1 0"/>
    <limit effort="2.0" velocity="20.0"/>
  </joint>

  <link name="right_wheel_link">
    <inertial>
      <mass value="0.2"/>
      <inertia ixx="0.0000679" ixy="0" ixz="0" iyy="0.0001225" iyz="0" izz="0.0000679"/>
    </inertial>
    <visual>
      <origin rpy="1.5707963 0 0"/>
      <geometry><cylinder radius="0.035" length="0.02"/></geometry>
      <material name="rubber"/>
    </visual>
    <collision>
      <origin rpy="1.5707963 0 0"/>
      <geometry><cylinder radius="0.035" length="0.02"/></geometry>
    </collision>
  </link>
  <joint name="right_wheel_joint" type="continuous">
    <parent link="base_link"/>
    <child link="right_wheel_link"/>
    <origin xyz="0 -0.09 0.035"/>
    <axis xyz="0 1 0"/>
    <limit effort="2.0" velocity="20.0"/>
  </joint>

  <link name="front_caster_link">
    <inertial>
      <mass value="0.05"/>
      <inertia ixx="0.0000058" ixy="0" ixz="0" iyy="0.0000058" iyz="0" izz="0.0000058"/>
    </inertial>
    <visual><geometry><sphere radius="0.017"/></geometry><material name="steel"/></visual>
    <collision><geometry><sphere radius="0.017"/></geometry></collision>
  </link>
  <joint name="front_caster_joint" type="fixed">
    <parent link="base_link"/>
    <child link="front_caster_link"/>
    <origin xyz="0.075 0 0.017"/>
  </joint>

  <link name="rear_caster_link">
    <inertial>
      <mass value="0.05"/>
      <inertia ixx="0.0000058" ixy="0" ixz="0" iyy="0.0000058" iyz="0" izz="0.0000058"/>
    </inertial>
    <visual><geometry><sphere radius="0.017"/></geometry><material name="steel"/></visual>
    <collision><geometry><sphere radius="0.017"/></geometry></collision>
  </link>
  <joint name="rear_caster_joint" type="fixed">
    <parent link="base_link"/>
    <child link="rear_caster_link"/>
    <origin xyz="-0.075 0 0.017"/>
  </joint>

  <link name="mast_link">
    <inertial>
      <origin xyz="0 0 0.19"/>
      <mass value="0.3"/>
      <inertia ixx="0.00363" ixy="0" ixz="0" iyy="0.00363" iyz="0" izz="0.000034"/>
    </inertial>
    <visual>
      <origin xyz="0 0 0.19"/>
      <geometry><cylinder radius="0.015" length="0.38"/></geometry>
      <material name="steel"/>
    </visual>
    <collision>
      <origin xyz="0 0 0.19"/>
      <geometry><cylinder radius="0.015" length="0.38"/></geometry>
    </collision>
  </link>
  <joint name="mast_joint" type="fixed">
    <parent link="base_link"/>
    <child link="mast_link"/>
    <origin xyz="-0.04 0 0.085"/>
  </joint>

  <link name="camera_link">
    <inertial>
      <mass value="0.1"/>
      <inertia ixx="0.000061" ixy="0" ixz="0" iyy="0.000015" iyz="0" izz="0.000061"/>
    </inertial>
    <visual>
      <origin xyz="-0.02 0 0"/>
      <geometry><box size="0.03 0.08 0.03"/></geometry>
      <material name="lens"/>
    </visual>
  </link>
  <joint name="camera_joint" type="fixed">
    <parent link="mast_link"/>
    <child link="camera_link"/>
    <origin xyz="0.06 0 0.40" rpy="0 0.2617994 0"/>
  </joint>

  <link name="camera_optical_frame">
    <inertial>
      <mass value="0.001"/>
      <inertia ixx="1e-8" ixy="0" ixz="0" iyy="1e-8" iyz="0" izz="1e-8"/>
    </inertial>
  </link>
  <joint name="camera_optical_joint" type="fixed">
    <parent link="camera_link"/>
    <child link="camera_optical_frame"/>
    <origin rpy="-1.5707963 0 -1.5707963"/>
  </joint>
</robot>
