<?xml version="1.0"?>
<robot name="r" xmlns:xacro="http://www.ros.org/wiki/xacro">
  <xacro:macro name="tree" params="d">
    <xacro:if value="${d > 0}"><xacro:tree d="${d-1}"/><xacro:tree d="${d-1}"/></xacro:if>
    <xacro:unless value="${d > 0}"><link name="leaf"/></xacro:unless>
  </xacro:macro>
  <xacro:tree d="40"/>
</robot>
