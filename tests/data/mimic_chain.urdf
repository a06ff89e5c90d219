<?xml version="1.0"?>
<!-- A test robot for coupled joints: a mimic of a mimic (q3 = 0.01·(0.5·q1 + 0.2) + 0.001,
     a prismatic joint following a revolute one), an offset, a negative multiplier, and a
     continuous joint between them. -->
<robot name="mimic_chain">
  <link name="base"/>
  <link name="a">
    <inertial><origin xyz="0.1 0.02 0.3" rpy="0.1 0.2 0.3"/><mass value="2.0"/>
      <inertia ixx="0.03" ixy="0.001" ixz="-0.002" iyy="0.025" iyz="0.0005" izz="0.02"/></inertial>
  </link>
  <link name="b">
    <inertial><origin xyz="0.2 0 0.05"/><mass value="1.2"/>
      <inertia ixx="0.004" ixy="0" ixz="0.0003" iyy="0.012" iyz="0" izz="0.011"/></inertial>
  </link>
  <link name="c">
    <inertial><origin xyz="0 0.05 0.02"/><mass value="0.6"/>
      <inertia ixx="0.002" ixy="0.0001" ixz="0" iyy="0.001" iyz="0" izz="0.0022"/></inertial>
  </link>
  <link name="d">
    <inertial><origin xyz="0.03 0 0"/><mass value="0.3"/>
      <inertia ixx="0.0004" ixy="0" ixz="0" iyy="0.0005" iyz="0" izz="0.0006"/></inertial>
  </link>
  <link name="e">
    <inertial><origin xyz="0 0 0.04"/><mass value="0.25"/>
      <inertia ixx="0.0003" ixy="0" ixz="0" iyy="0.0003" iyz="0" izz="0.0001"/></inertial>
  </link>
  <joint name="j1" type="revolute">
    <parent link="base"/><child link="a"/><origin xyz="0 0 0.2"/><axis xyz="0 0 1"/>
    <limit lower="-2" upper="2" effort="100" velocity="3"/>
  </joint>
  <joint name="j2" type="revolute">
    <parent link="a"/><child link="b"/><origin xyz="0.1 0 0.4" rpy="0.3 0 0"/><axis xyz="0 1 0"/>
    <limit lower="-2" upper="2" effort="50" velocity="3"/>
    <mimic joint="j1" multiplier="0.5" offset="0.2"/>
  </joint>
  <joint name="spin" type="continuous">
    <parent link="b"/><child link="c"/><origin xyz="0.3 0 0"/><axis xyz="1 0 0"/>
    <limit effort="20" velocity="5"/>
  </joint>
  <joint name="slide" type="prismatic">
    <parent link="c"/><child link="d"/><origin xyz="0 0.1 0"/><axis xyz="0 1 1"/>
    <limit lower="-0.05" upper="0.05" effort="40" velocity="0.5"/>
    <mimic joint="j2" multiplier="0.01" offset="0.001"/>
  </joint>
  <joint name="twist" type="revolute">
    <parent link="d"/><child link="e"/><origin xyz="0.05 0 0"/><axis xyz="0 0 1"/>
    <limit lower="-3" upper="3" effort="5" velocity="4"/>
    <mimic joint="spin" multiplier="-1.0"/>
  </joint>
</robot>
