<?xml version="1.0"?>
<!-- mesharm: a 3-joint arm whose links are meshes (STL in millimetres, STL, OBJ, COLLADA).
     The argument `defect` plants one mistake, for robodyn's tests and README:
       com_off       the upper arm's centre of mass 0.35 m beside it
       swapped_axes  the upper arm's tensor with x and z exchanged
       about_origin  the forearm's tensor about the link origin, not its centre of mass
       wrong_body    the hand carries the upper arm's mass and tensor
       thousand      the hand's tensor 1000 times too large
       mm_no_scale   the base mesh (drawn in millimetres) without its scale -->
<robot name="mesharm" xmlns:xacro="http://www.ros.org/wiki/xacro">
  <xacro:arg name="defect" default="none"/>
  <xacro:property name="defect" value="$(arg defect)"/>
  <xacro:include filename="$(find mesharm_description)/urdf/parts.xacro"/>
  <xacro:property name="cfg" value="${xacro.load_yaml('$(find mesharm_description)/config/links.yaml')}"/>
  <xacro:property name="base" value="${cfg['base']}"/>
  <xacro:property name="upper" value="${cfg['upper_arm']}"/>
  <xacro:property name="fore" value="${cfg['forearm']}"/>
  <xacro:property name="hand" value="${cfg['hand']}"/>

  <xacro:mesh_link name="base_link" mesh="base.stl"
                   scale="${'1 1 1' if defect == 'mm_no_scale' else '0.001 0.001 0.001'}">
    <xacro:box_inertial m="${base['mass']}" x="${base['x']}" y="${base['y']}" z="${base['z']}"/>
  </xacro:mesh_link>

  <xacro:mesh_link name="upper_arm" mesh="upper_arm.stl">
    <xacro:cylinder_inertial m="${upper['mass']}" r="${upper['radius']}" l="${upper['length']}"
                             com="${'0.35 0 0.15' if defect == 'com_off' else None}"
                             swap="${defect == 'swapped_axes'}"/>
  </xacro:mesh_link>

  <xacro:mesh_link name="forearm" mesh="forearm.obj">
    <xacro:cylinder_inertial m="${fore['mass']}" r="${fore['radius']}" l="${fore['length']}"
                             about="${0 if defect == 'about_origin' else None}"/>
  </xacro:mesh_link>

  <xacro:if value="${defect == 'wrong_body'}">
    <xacro:mesh_link name="hand" mesh="hand.dae">
      <inertial>
        <origin xyz="0 0 0.02"/>
        <mass value="${upper['mass']}"/>
        <inertia ixx="0.0158" ixy="0" ixz="0" iyy="0.0158" iyz="0" izz="0.0016"/>
      </inertial>
    </xacro:mesh_link>
  </xacro:if>
  <xacro:unless value="${defect == 'wrong_body'}">
    <xacro:mesh_link name="hand" mesh="hand.dae">
      <xacro:box_inertial m="${hand['mass']}" x="${hand['x']}" y="${hand['y']}" z="${hand['z']}"
                          factor="${1000 if defect == 'thousand' else 1}"/>
    </xacro:mesh_link>
  </xacro:unless>
  <link name="tool0"/>

  <xacro:revolute name="shoulder" parent="base_link" child="upper_arm" z="${base['z']}" effort="60"/>
  <xacro:revolute name="elbow" parent="upper_arm" child="forearm" z="${upper['length']}" effort="30"/>
  <xacro:revolute name="wrist" parent="forearm" child="hand" z="${fore['length']}" effort="10"/>
  <joint name="flange" type="fixed">
    <parent link="hand"/>
    <child link="tool0"/>
    <origin xyz="0 0 ${hand['z']}"/>
  </joint>
</robot>
