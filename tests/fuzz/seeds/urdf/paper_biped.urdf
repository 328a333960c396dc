<?xml version="1.0"?>
<!-- Exported by bipedsim from model 'paper_biped' (docs/urdf.md). The sagittal plane x-z, z up;
     every joint turns about +y. Points are massless links on fixed joints; <bipedsim> holds
     what URDF cannot say (gravity, coordinate names, unactuated joints, friction points). -->
<robot name="paper_biped">
  <link name="world"/>
  <link name="pelvis">
    <inertial>
      <origin xyz="0 0 0.05" rpy="0 0 0"/>
      <mass value="5"/>
      <inertia ixx="0.004166666666666667" ixy="0" ixz="0" iyy="0.004166666666666667" iyz="0" izz="0.004166666666666667"/>
    </inertial>
    <visual>
      <origin xyz="0 0 0.05" rpy="0 0 0"/>
      <geometry><box size="0.1 0.04 0.1"/></geometry>
    </visual>
  </link>
  <link name="torso">
    <inertial>
      <origin xyz="0 0 0.25" rpy="0 0 0"/>
      <mass value="10"/>
      <inertia ixx="0.20833333333333334" ixy="0" ixz="0" iyy="0.20833333333333334" iyz="0" izz="0.20833333333333334"/>
    </inertial>
    <visual>
      <origin xyz="0 0 0.25" rpy="0 0 0"/>
      <geometry><box size="0.12 0.04 0.5"/></geometry>
    </visual>
  </link>
  <link name="thigh_l">
    <inertial>
      <origin xyz="0 0 -0.2" rpy="0 0 0"/>
      <mass value="5"/>
      <inertia ixx="0.06666666666666667" ixy="0" ixz="0" iyy="0.06666666666666667" iyz="0" izz="0.06666666666666667"/>
    </inertial>
    <visual>
      <origin xyz="0 0 -0.2" rpy="0 3.141592653589793 0"/>
      <geometry><cylinder radius="0.03" length="0.4"/></geometry>
    </visual>
  </link>
  <link name="calf_l">
    <inertial>
      <origin xyz="0 0 -0.2" rpy="0 0 0"/>
      <mass value="5"/>
      <inertia ixx="0.06666666666666667" ixy="0" ixz="0" iyy="0.06666666666666667" iyz="0" izz="0.06666666666666667"/>
    </inertial>
    <visual>
      <origin xyz="0 0 -0.2" rpy="0 3.141592653589793 0"/>
      <geometry><cylinder radius="0.025" length="0.4"/></geometry>
    </visual>
  </link>
  <link name="foot_l">
    <inertial>
      <origin xyz="0.075 0 -0.025" rpy="0 0 0"/>
      <mass value="1"/>
      <inertia ixx="0.005416666666666667" ixy="0" ixz="0" iyy="0.005416666666666667" iyz="0" izz="0.005416666666666667"/>
    </inertial>
    <visual>
      <origin xyz="0.075 0 -0.025" rpy="0 0 0"/>
      <geometry><box size="0.25 0.04 0.05"/></geometry>
    </visual>
  </link>
  <link name="thigh_r">
    <inertial>
      <origin xyz="0 0 -0.2" rpy="0 0 0"/>
      <mass value="5"/>
      <inertia ixx="0.06666666666666667" ixy="0" ixz="0" iyy="0.06666666666666667" iyz="0" izz="0.06666666666666667"/>
    </inertial>
    <visual>
      <origin xyz="0 0 -0.2" rpy="0 3.141592653589793 0"/>
      <geometry><cylinder radius="0.03" length="0.4"/></geometry>
    </visual>
  </link>
  <link name="calf_r">
    <inertial>
      <origin xyz="0 0 -0.2" rpy="0 0 0"/>
      <mass value="5"/>
      <inertia ixx="0.06666666666666667" ixy="0" ixz="0" iyy="0.06666666666666667" iyz="0" izz="0.06666666666666667"/>
    </inertial>
    <visual>
      <origin xyz="0 0 -0.2" rpy="0 3.141592653589793 0"/>
      <geometry><cylinder radius="0.025" length="0.4"/></geometry>
    </visual>
  </link>
  <link name="foot_r">
    <inertial>
      <origin xyz="0.075 0 -0.025" rpy="0 0 0"/>
      <mass value="1"/>
      <inertia ixx="0.005416666666666667" ixy="0" ixz="0" iyy="0.005416666666666667" iyz="0" izz="0.005416666666666667"/>
    </inertial>
    <visual>
      <origin xyz="0.075 0 -0.025" rpy="0 0 0"/>
      <geometry><box size="0.25 0.04 0.05"/></geometry>
    </visual>
  </link>
  <joint name="base" type="planar">
    <parent link="world"/>
    <child link="pelvis"/>
    <origin xyz="0 0 0" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
  </joint>
  <joint name="torso_weld" type="fixed">
    <parent link="pelvis"/>
    <child link="torso"/>
    <origin xyz="0 0 0.1" rpy="0 0 0"/>
  </joint>
  <joint name="hip_l" type="continuous">
    <parent link="pelvis"/>
    <child link="thigh_l"/>
    <origin xyz="0 0 0" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
  </joint>
  <joint name="knee_l" type="continuous">
    <parent link="thigh_l"/>
    <child link="calf_l"/>
    <origin xyz="0 0 -0.4" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
  </joint>
  <joint name="ankle_l" type="continuous">
    <parent link="calf_l"/>
    <child link="foot_l"/>
    <origin xyz="0 0 -0.4" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
  </joint>
  <joint name="hip_r" type="continuous">
    <parent link="pelvis"/>
    <child link="thigh_r"/>
    <origin xyz="0 0 0" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
  </joint>
  <joint name="knee_r" type="continuous">
    <parent link="thigh_r"/>
    <child link="calf_r"/>
    <origin xyz="0 0 -0.4" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
  </joint>
  <joint name="ankle_r" type="continuous">
    <parent link="calf_r"/>
    <child link="foot_r"/>
    <origin xyz="0 0 -0.4" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
  </joint>
  <link name="heel_l"/>
  <joint name="heel_l_joint" type="fixed">
    <parent link="foot_l"/>
    <child link="heel_l"/>
    <origin xyz="-0.05 0 -0.05" rpy="0 0 0"/>
  </joint>
  <link name="center_l"/>
  <joint name="center_l_joint" type="fixed">
    <parent link="foot_l"/>
    <child link="center_l"/>
    <origin xyz="0.075 0 -0.05" rpy="0 0 0"/>
  </joint>
  <link name="toe_l"/>
  <joint name="toe_l_joint" type="fixed">
    <parent link="foot_l"/>
    <child link="toe_l"/>
    <origin xyz="0.2 0 -0.05" rpy="0 0 0"/>
  </joint>
  <link name="heel_r"/>
  <joint name="heel_r_joint" type="fixed">
    <parent link="foot_r"/>
    <child link="heel_r"/>
    <origin xyz="-0.05 0 -0.05" rpy="0 0 0"/>
  </joint>
  <link name="center_r"/>
  <joint name="center_r_joint" type="fixed">
    <parent link="foot_r"/>
    <child link="center_r"/>
    <origin xyz="0.075 0 -0.05" rpy="0 0 0"/>
  </joint>
  <link name="toe_r"/>
  <joint name="toe_r_joint" type="fixed">
    <parent link="foot_r"/>
    <child link="toe_r"/>
    <origin xyz="0.2 0 -0.05" rpy="0 0 0"/>
  </joint>
  <bipedsim gravity_mps2="9.81">
    <joint name="base">
      <coordinate name="x_hip"/>
      <coordinate name="z_hip"/>
      <coordinate name="pitch"/>
    </joint>
    <point name="center_l" friction="true"/>
    <point name="center_r" friction="true"/>
  </bipedsim>
</robot>
