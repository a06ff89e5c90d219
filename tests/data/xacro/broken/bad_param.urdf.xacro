<?xml version="1.0"?>
<robot name="r" xmlns:xacro="http://www.ros.org/wiki/xacro">
  <xacro:macro name="wheel" params="r"><link name="w${r}"/></xacro:macro>
  <xacro:wheel radius="0.1"/>
</robot>
