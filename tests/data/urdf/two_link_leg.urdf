<?xml version="1.0"?>
<!-- A two-link leg written the way ROS users write URDF: a "world" link with a fixed joint to
     the base, lateral (y) offsets, inertial frames turned, products of inertia, a knee about -y,
     a massless contact frame at the foot, a <transmission> and <gazebo> element urdfdom ignores.
     tests/urdf_test.cpp checks its mass matrix against the closed form of a double pendulum. -->
<robot name="two_link_leg">
  <link name="world"/>

  <joint name="world_to_base" type="fixed">
    <parent link="world"/>
    <child link="base_link"/>
    <origin xyz="0 0 1.0" rpy="0 0 0"/>
  </joint>

  <link name="base_link">
    <inertial>
      <origin xyz="0 0 0.05"/>
      <mass value="2.0"/>
      <inertia ixx="0.01" ixy="0" ixz="0" iyy="0.01" iyz="0" izz="0.01"/>
    </inertial>
    <visual>
      <origin xyz="0 0 0.05"/>
      <geometry><box size="0.1 0.2 0.1"/></geometry>
    </visual>
  </link>

  <!-- The hip is 0.1 m to the left (y) and turned 0.3 rad about y. -->
  <joint name="hip" type="revolute">
    <parent link="base_link"/>
    <child link="thigh"/>
    <origin xyz="0 0.1 -0.05" rpy="0 0.3 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-1.5" upper="1.5" effort="80" velocity="10"/>
    <dynamics damping="0.1" friction="0.0"/>
  </joint>

  <link name="thigh">
    <inertial>
      <!-- turned about y only, with a product of inertia: neither changes iyy -->
      <origin xyz="0.01 0.02 -0.2" rpy="0 0.5 0"/>
      <mass value="3.0"/>
      <inertia ixx="0.04" ixy="0.001" ixz="0" iyy="0.04" iyz="0.002" izz="0.01"/>
    </inertial>
    <visual>
      <origin xyz="0 0 -0.2" rpy="0 0 0"/>
      <geometry><cylinder radius="0.03" length="0.4"/></geometry>
    </visual>
  </link>

  <!-- The knee turns about -y, as a mirrored leg often does: bipedsim's angle is minus this one. -->
  <joint name="knee" type="revolute">
    <parent link="thigh"/>
    <child link="shank"/>
    <origin xyz="0 0 -0.4" rpy="0 0 0"/>
    <axis xyz="0 -1 0"/>
    <limit lower="-2.0" upper="0.1" effort="60" velocity="10"/>
  </joint>

  <link name="shank">
    <inertial>
      <!-- roll pi/2 lays the inertial z axis along the link's -y: iyy of the link is izz here -->
      <origin xyz="0.03 0 -0.2" rpy="1.5707963267948966 0 0"/>
      <mass value="2.0"/>
      <inertia ixx="0.03" ixy="0" ixz="0" iyy="0.04" iyz="0" izz="0.025"/>
    </inertial>
  </link>

  <joint name="foot_contact_joint" type="fixed">
    <parent link="shank"/>
    <child link="foot_contact"/>
    <origin xyz="0 0.1 -0.4"/>
  </joint>
  <link name="foot_contact"/>

  <transmission name="hip_transmission">
    <type>transmission_interface/SimpleTransmission</type>
    <joint name="hip"><hardwareInterface>EffortJointInterface</hardwareInterface></joint>
    <actuator name="hip_motor"><mechanicalReduction>1</mechanicalReduction></actuator>
  </transmission>
  <gazebo reference="shank"><mu1>0.8</mu1></gazebo>
</robot>
