<?xml version="1.0"?>
<!-- mesharm's building blocks: a link shown and collided by one mesh, and the inertials
     of uniform solids (a cylinder along z from 0 to l, a box standing on z = 0) -->
<robot xmlns:xacro="http://www.ros.org/wiki/xacro">
  <xacro:macro name="mesh_link" params="name mesh scale:='1 1 1' *inertial">
    <link name="${name}">
      <xacro:insert_block name="inertial"/>
      <visual>
        <geometry><mesh filename="package://mesharm_description/meshes/${mesh}" scale="${scale}"/></geometry>
      </visual>
      <collision>
        <geometry><mesh filename="package://mesharm_description/meshes/${mesh}" scale="${scale}"/></geometry>
      </collision>
    </link>
  </xacro:macro>

  <!-- com: where the centre of mass is written; about: the point the tensor is taken
       about (the centre of mass, or 0 for the link origin); swap: x and z exchanged -->
  <xacro:macro name="cylinder_inertial" params="m r l com:=${None} about:=${None} swap:=false">
    <xacro:property name="side" value="${m * (3 * r**2 + l**2) / 12 + (m * (l / 2)**2 if about == 0 else 0)}"/>
    <xacro:property name="axial" value="${m * r**2 / 2}"/>
    <inertial>
      <origin xyz="${com if com else '0 0 %g' % (l / 2)}"/>
      <mass value="${m}"/>
      <inertia ixx="${axial if swap else side}" ixy="0" ixz="0" iyy="${side}" iyz="0"
               izz="${side if swap else axial}"/>
    </inertial>
  </xacro:macro>

  <xacro:macro name="box_inertial" params="m x y z factor:=1">
    <inertial>
      <origin xyz="0 0 ${z / 2}"/>
      <mass value="${m}"/>
      <inertia ixx="${factor * m * (y**2 + z**2) / 12}" ixy="0" ixz="0"
               iyy="${factor * m * (x**2 + z**2) / 12}" iyz="0"
               izz="${factor * m * (x**2 + y**2) / 12}"/>
    </inertial>
  </xacro:macro>

  <xacro:macro name="revolute" params="name parent child z effort">
    <joint name="${name}" type="revolute">
      <parent link="${parent}"/>
      <child link="${child}"/>
      <origin xyz="0 0 ${z}"/>
      <axis xyz="0 1 0"/>
      <limit lower="${-radians(150)}" upper="${radians(150)}" effort="${effort}" velocity="3"/>
    </joint>
  </xacro:macro>
</robot>
