<?xml version="1.0"?>
<!-- ir6's building blocks: a link that is a uniform cylinder (its inertial and its
     collision shape), and a revolute joint with friction -->
<robot xmlns:xacro="http://www.ros.org/wiki/xacro">
  <xacro:macro name="cylinder_link" params="name m r l xyz:='0 0 0' rpy:='0 0 0'">
    <link name="${prefix}${name}">
      <inertial>
        <origin xyz="${xyz}" rpy="${rpy}"/>
        <mass value="${m}"/>
        <inertia ixx="${m * (3 * r**2 + l**2) / 12}" ixy="0" ixz="0"
                 iyy="${m * (3 * r**2 + l**2) / 12}" iyz="0" izz="${m * r**2 / 2}"/>
      </inertial>
      <collision>
        <origin xyz="${xyz}" rpy="${rpy}"/>
        <geometry><cylinder radius="${r}" length="${l}"/></geometry>
      </collision>
    </link>
  </xacro:macro>

  <xacro:macro name="arm_joint" params="name parent child xyz axis effort velocity
                                        damping friction type:=revolute limit:=${2 * pi}">
    <joint name="${prefix}${name}" type="${type}">
      <parent link="${prefix}${parent}"/>
      <child link="${prefix}${child}"/>
      <origin xyz="${xyz}"/>
      <axis xyz="${axis}"/>
      <xacro:if value="${type == 'revolute'}">
        <limit lower="${-limit}" upper="${limit}" effort="${effort}" velocity="${velocity}"/>
      </xacro:if>
      <xacro:unless value="${type == 'revolute'}">
        <limit effort="${effort}" velocity="${velocity}"/>
      </xacro:unless>
      <dynamics damping="${damping}" friction="${friction}"/>
    </joint>
  </xacro:macro>
</robot>
