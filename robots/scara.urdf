<?xml version="1.0"?>
<!-- scara: a 4-axis SCARA arm with a prismatic quill.  Arms are uniform boxes, the quill
     and flange uniform cylinders.  The quill joint's axis is -z: a positive stroke moves
     the tool down, so gravity pulls along the joint axis and the holding force of the
     quill is -(m_quill + m_flange) g. -->
<robot name="scara">
  <link name="base_link">
    <inertial>
      <origin xyz="0 0 0.2"/>
      <mass value="12.0"/>
      <inertia ixx="0.2" ixy="0" ixz="0" iyy="0.2" iyz="0" izz="0.08"/>
    </inertial>
    <collision>
      <origin xyz="0 0 0.2"/>
      <geometry><box size="0.2 0.2 0.4"/></geometry>
    </collision>
  </link>
  <link name="arm1">
    <inertial>
      <origin xyz="0.1625 0 0"/>
      <mass value="3.5"/>
      <inertia ixx="0.00291667" ixy="0" ixz="0" iyy="0.0318573" iyz="0" izz="0.032674"/>
    </inertial>
    <collision>
      <origin xyz="0.1625 0 0"/>
      <geometry><box size="0.325 0.08 0.06"/></geometry>
    </collision>
  </link>
  <link name="arm2">
    <inertial>
      <origin xyz="0.1375 0 0"/>
      <mass value="2.2"/>
      <inertia ixx="0.00111833" ixy="0" ixz="0" iyy="0.0143229" iyz="0" izz="0.0145246"/>
    </inertial>
    <collision>
      <origin xyz="0.1375 0 0"/>
      <geometry><box size="0.275 0.06 0.05"/></geometry>
    </collision>
  </link>
  <link name="quill">
    <inertial>
      <origin xyz="0 0 0"/>
      <mass value="0.6"/>
      <inertia ixx="0.004515" ixy="0" ixz="0" iyy="0.004515" iyz="0" izz="0.00003"/>
    </inertial>
    <collision>
      <geometry><cylinder radius="0.01" length="0.3"/></geometry>
    </collision>
  </link>
  <link name="flange_link">
    <inertial>
      <origin xyz="0 0 -0.01"/>
      <mass value="0.2"/>
      <inertia ixx="0.0000516667" ixy="0" ixz="0" iyy="0.0000516667" iyz="0" izz="0.00009"/>
    </inertial>
    <collision>
      <origin xyz="0 0 -0.01"/>
      <geometry><cylinder radius="0.03" length="0.02"/></geometry>
    </collision>
  </link>
  <link name="tool0"/>

  <joint name="j1" type="revolute">
    <parent link="base_link"/>
    <child link="arm1"/>
    <origin xyz="0 0 0.43"/>
    <axis xyz="0 0 1"/>
    <limit lower="-2.53" upper="2.53" effort="90" velocity="6.3"/>
    <dynamics damping="0.5" friction="1.0"/>
  </joint>
  <joint name="j2" type="revolute">
    <parent link="arm1"/>
    <child link="arm2"/>
    <origin xyz="0.325 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-2.53" upper="2.53" effort="40" velocity="6.3"/>
    <dynamics damping="0.3" friction="0.6"/>
  </joint>
  <joint name="quill" type="prismatic">
    <parent link="arm2"/>
    <child link="quill"/>
    <origin xyz="0.275 0 0"/>
    <axis xyz="0 0 -1"/>
    <limit lower="0" upper="0.2" effort="200" velocity="1.1"/>
    <dynamics damping="5.0" friction="3.0"/>
  </joint>
  <joint name="j4" type="revolute">
    <parent link="quill"/>
    <child link="flange_link"/>
    <origin xyz="0 0 -0.15"/>
    <axis xyz="0 0 1"/>
    <limit lower="-6.28" upper="6.28" effort="6" velocity="12"/>
    <dynamics damping="0.01" friction="0.05"/>
  </joint>
  <joint name="tool" type="fixed">
    <parent link="flange_link"/>
    <child link="tool0"/>
    <origin xyz="0 0 -0.02"/>
  </joint>
</robot>
