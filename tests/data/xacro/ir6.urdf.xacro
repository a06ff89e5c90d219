<?xml version="1.0"?>
<!-- The bundled ir6 written as xacro: each link a uniform cylinder (macros in
     ir6_macros.xacro), masses and sizes as in robots/ir6.urdf. `prefix` names a copy. -->
<robot name="ir6" xmlns:xacro="http://www.ros.org/wiki/xacro">
  <xacro:arg name="prefix" default=""/>
  <xacro:property name="prefix" value="$(arg prefix)"/>
  <xacro:include filename="ir6_macros.xacro"/>

  <xacro:cylinder_link name="base_link" m="4.0" r="0.075" l="0.1" xyz="0 0 0.05"/>
  <xacro:cylinder_link name="shoulder_link" m="3.7" r="0.06" l="0.15"/>
  <xacro:cylinder_link name="upper_arm_link" m="8.4" r="0.055" l="0.425" xyz="0 0 0.2125"/>
  <xacro:cylinder_link name="forearm_link" m="2.3" r="0.04" l="0.392" xyz="0 0 0.196"/>
  <xacro:cylinder_link name="wrist_1_link" m="1.2" r="0.04" l="0.12" xyz="0 0.06 0"
                       rpy="${pi / 2} 0 0"/>
  <xacro:cylinder_link name="wrist_2_link" m="1.2" r="0.04" l="0.12" xyz="0 0 0.06"/>
  <xacro:cylinder_link name="wrist_3_link" m="0.25" r="0.0375" l="0.04" xyz="0 0.02 0"
                       rpy="${pi / 2} 0 0"/>
  <link name="${prefix}tool0"/>

  <xacro:arm_joint name="shoulder_pan" parent="base_link" child="shoulder_link"
                   xyz="0 0 0.1625" axis="0 0 1" effort="150" velocity="3.15"
                   damping="0.4" friction="2.0"/>
  <xacro:arm_joint name="shoulder_lift" parent="shoulder_link" child="upper_arm_link"
                   xyz="0 0.138 0" axis="0 1 0" effort="150" velocity="3.15"
                   damping="0.4" friction="2.0"/>
  <xacro:arm_joint name="elbow" parent="upper_arm_link" child="forearm_link"
                   xyz="0 -0.12 0.425" axis="0 1 0" effort="150" velocity="3.15"
                   damping="0.3" friction="1.5" limit="${pi}"/>
  <xacro:arm_joint name="wrist_1" parent="forearm_link" child="wrist_1_link" xyz="0 0 0.392"
                   axis="0 1 0" effort="28" velocity="3.2" damping="0.1" friction="0.5"/>
  <xacro:arm_joint name="wrist_2" parent="wrist_1_link" child="wrist_2_link" xyz="0 0.093 0"
                   axis="0 0 1" effort="28" velocity="3.2" damping="0.1" friction="0.5"/>
  <xacro:arm_joint name="wrist_3" parent="wrist_2_link" child="wrist_3_link"
                   xyz="0 0 0.09465" axis="0 1 0" effort="28" velocity="3.2" damping="0.1"
                   friction="0.5" type="continuous"/>
  <joint name="${prefix}flange" type="fixed">
    <parent link="${prefix}wrist_3_link"/>
    <child link="${prefix}tool0"/>
    <origin xyz="0 0.0823 0" rpy="${-pi / 2} 0 0"/>
  </joint>
</robot>
