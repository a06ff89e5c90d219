<?xml version="1.0"?>
<!-- A one-link pendulum: a 1 kg bob (sphere of radius 0.05 m) 0.5 m below a
     horizontal pivot about y.  At q = 0 the bob hangs straight down.
     Closed form: tau = (I_yy + m l^2) qdd + m g l sin(q) + damping qd + friction sign(qd). -->
<robot name="pendulum">
  <link name="base">
    <inertial>
      <origin xyz="0 0 0"/>
      <mass value="2.0"/>
      <inertia ixx="0.00333333" ixy="0" ixz="0" iyy="0.00333333" iyz="0" izz="0.00333333"/>
    </inertial>
    <collision>
      <geometry><box size="0.1 0.1 0.1"/></geometry>
    </collision>
  </link>
  <link name="bob">
    <inertial>
      <origin xyz="0 0 -0.5"/>
      <mass value="1.0"/>
      <inertia ixx="0.001" ixy="0" ixz="0" iyy="0.001" iyz="0" izz="0.001"/>
    </inertial>
    <collision>
      <origin xyz="0 0 -0.5"/>
      <geometry><sphere radius="0.05"/></geometry>
    </collision>
  </link>
  <joint name="pivot" type="revolute">
    <parent link="base"/>
    <child link="bob"/>
    <origin xyz="0 0 0" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-3.14159" upper="3.14159" effort="10" velocity="6"/>
    <dynamics damping="0.05" friction="0.1"/>
  </joint>
</robot>
