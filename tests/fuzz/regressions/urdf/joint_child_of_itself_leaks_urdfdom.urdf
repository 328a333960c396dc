<?xml version="1.0"?>
<!-- Exported by bipedsim from model 'triple_pendulum' (docs/urdf.md). The sagittal plane x-z, z up;
     every joint turns about +y. Points are massless links on fixed joints; <bipedsim> holds
     what URDF cannot say (gravity, coordinate names, unactuated joints, friction points). -->
<robot name="triple_pendulum">
  <link name="world"/>
  <link name="rod_1">
    <inertial>
      <origin xyz="0 0 -0.25" rpy="0 0 0"/>
      <mass value="1"/>
      <inertia ixx="0.020833333333333332" ixy="0" ixz="0" iyy="0.020833333333333332" iyz="0" izz="0.020833333333333332"/>
    </inertial>
    <visual>
      <origin xyz="0 0 -0.25" rpy="0 3.141592653589793 0"/>
      <geometry><cylinder radius="0.02" length="0.5"/></geometry>
    </visual>
  </link>
  <link name="rod_2">
    <inertial>
      <origin xyz="0 0 -0.25" rpy="0 0 0"/>
      <mass value="1"/>
      <inertia ixx="0.020833333333333332" ixy="0" ixz="0" iyy="0.020833333333333332" iyz="0" izz="0.020833333333333332"/>
    </inertial>
    <visual>
      <origin xyz="0 0 -0.25" rpy="0 3.141592653589793 0"/>
      <geometry><cylinder radius="0.02" length="0.5"/></geometry>
    </visual>
  </link>
  <link name="rod_3">
    <inertial>
      <origin xyz="0 0 -0.25" rpy="0 0 0"/>
      <mass value="1"/>
      <inertia ixx="0.020833333333333332" ixy="0" ixz="0" iyy="0.020833333333333332" iyz="0" izz="0.020833333333333332"/>
    </inertial>
    <visual>
      <origin xyz="0 0 -0.25" rpy="0 3.141592653589793 0"/>
      <geometry><cylinder radius="0.02" length="0.5"/></geometry>
    </visual>
  </link>
  <joint name="hinge_1" type="continuous">
    <parent link="world"/>
    <child link="rod_1"/>
    <origin xyz="0 0 1.8" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
  </joint>
  <joint name="hinge_2" type="continuous">
    <parent link="rod_1"/>
    <child link="rod_1"/>
    <origin xyz="0 0 -0.5" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
  </joint>
  <joint name="hinge_3" type="continuous">
    <parent link="rod_2"/>
    <child link="rod_3"/>
    <origin xyz="0 0 -0.5" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
  </joint>
  <link name="tip"/>
  <joint name="tip_joint" type="fixed">
    <parent link="rod_3"/>
    <child link="tip"/>
    <origin xyz="0 0 -0.5" rpy="0 0 0"/>
  </joint>
  <bipedsim gravity_mps2="9.81">
    <joint name="hinge_1" actuated="false"/>
    <joint name="hinge_2" actuated="false"/>
    <joint name="hinge_3" actuated="false"/>
  </bipedsim>
</robot>
