<?xml version="1.0"?>
<robot name="r" xmlns:xacro="http://www.ros.org/wiki/xacro">
  <xacro:macro name="loop" params="n"><link name="l${n}"/><xacro:loop n="${n+1}"/></xacro:macro>
  <xacro:loop n="0"/>
</robot>
