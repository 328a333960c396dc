<?xml version="1.0"?>
<!-- Exported by bipedsim from model 'simplest_walker' (docs/urdf.md). The sagittal plane x-z, z up;
     every joint turns about +y. Points are massless links on fixed joints; <bipedsim> holds
     what URDF cannot say (gravity, coordinate names, unactuated joints, friction points). -->
<robot name="simplest_walker">
  <link name="world"/>
  <link name="leg_a">
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <mass value="1e-06"/>
      <inertia ixx="0" ixy="0" ixz="0" iyy="0" iyz="0" izz="0"/>
    </inertial>
    <visual>
      <origin xyz="0 0 0.5" rpy="0 0 0"/>
      <geometry><cylinder radius="0.01" length="1"/></geometry>
    </visual>
  </link>
  <link name="hip">
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <mass value="1"/>
      <inertia ixx="0" ixy="0" ixz="0" iyy="0" iyz="0" izz="0"/>
    </inertial>
    <visual>
      <origin xyz="0 0 0" rpy="1.5707963267948966 0 0"/>
      <geometry><cylinder radius="0.05" length="0.04"/></geometry>
    </visual>
  </link>
  <link name="leg_b">
    <inertial>
      <origin xyz="0 0 -1" rpy="0 0 0"/>
      <mass value="1e-06"/>
      <inertia ixx="0" ixy="0" ixz="0" iyy="0" iyz="0" izz="0"/>
    </inertial>
    <visual>
      <origin xyz="0 0 -0.5" rpy="0 3.141592653589793 0"/>
      <geometry><cylinder radius="0.01" length="1"/></geometry>
    </visual>
  </link>
  <joint name="base" type="planar">
    <parent link="world"/>
    <child link="leg_a"/>
    <origin xyz="0 0 0" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
  </joint>
  <joint name="hip_weld" type="fixed">
    <parent link="leg_a"/>
    <child link="hip"/>
    <origin xyz="0 0 1" rpy="0 0 0"/>
  </joint>
  <joint name="hip" type="continuous">
    <parent link="leg_a"/>
    <child link="leg_b"/>
    <origin xyz="0 0 1" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
  </joint>
  <link name="foot_a"/>
  <joint name="foot_a_joint" type="fixed">
    <parent link="leg_a"/>
    <child link="foot_a"/>
    <origin xyz="0 0 0" rpy="0 0 0"/>
  </joint>
  <link name="foot_b"/>
  <joint name="foot_b_joint" type="fixed">
    <parent link="leg_b"/>
    <child link="foot_b"/>
    <origin xyz="0 0 -1" rpy="0 0 0"/>
  </joint>
  <bipedsim gravity_mps2="1">
    <joint name="base">
      <coordinate name="foot_x"/>
      <coordinate name="foot_z"/>
      <coordinate name="stance_pitch"/>
    </joint>
    <joint name="hip" actuated="false"/>
    <point name="foot_a" friction="true"/>
    <point name="foot_b" friction="true"/>
  </bipedsim>
</robot>
