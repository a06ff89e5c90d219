<?xml version="1.0"?>
<robot name="r" xmlns:xacro="http://www.ros.org/wiki/xacro">
  <link name="a">
    <xacro:attribute name="extra" value="${2 * 3}"/>
  </link>
</robot>
