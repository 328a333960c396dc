<?xml version="1.0"?>
<robot name="malformed">
  <link name="world"/>
  <link name="leg">
    <inertial><mass value="1"/>
  </link>
</robot>
