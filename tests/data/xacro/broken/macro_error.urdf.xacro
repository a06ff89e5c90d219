<?xml version="1.0"?>
<robot name="r" xmlns:xacro="http://www.ros.org/wiki/xacro">
  <xacro:macro name="wheel" params="r">
    <link name="wheel">
      <inertial><mass value="${r * density}"/></inertial>
    </link>
  </xacro:macro>
  <xacro:wheel r="0.1"/>
</robot>
