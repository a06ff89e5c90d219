<?xml version="1.0"?>
<robot name="r" xmlns:xacro="http://www.ros.org/wiki/xacro">
  <link name="a">
    <inertial><mass value="${mass_base * 2}"/></inertial>
  </link>
</robot>
