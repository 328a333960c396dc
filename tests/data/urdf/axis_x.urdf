<?xml version="1.0"?>
<!-- A hip roll joint (axis x): out of the sagittal plane. -->
<robot name="axis_x">
  <link name="world"/>
  <link name="leg">
    <inertial><mass value="1"/><inertia ixx="0.01" ixy="0" ixz="0" iyy="0.01" iyz="0" izz="0.01"/></inertial>
  </link>
  <joint name="hip_roll" type="continuous">
    <parent link="world"/>
    <child link="leg"/>
    <axis xyz="1 0 0"/>
  </joint>
</robot>
