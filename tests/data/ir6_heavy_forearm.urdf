<?xml version="1.0"?>
<!-- ir6: a 6-axis industrial arm of the 5 kg payload class (about 17 kg moving mass,
     0.85 m reach).  Each link's mass properties are those of a uniform cylinder that
     fills its collision geometry (densities 1200-2200 kg/m^3, like real links with
     motors and gearboxes inside).  At q = 0 the arm points straight up.
     wrist_3 is continuous; tool0 is the flange frame for payloads and wrenches. -->
<robot name="ir6_heavy_forearm">
  <link name="base_link">
    <inertial>
      <origin xyz="0 0 0.05"/>
      <mass value="4.0"/>
      <inertia ixx="0.00895833" ixy="0" ixz="0" iyy="0.00895833" iyz="0" izz="0.01125"/>
    </inertial>
    <collision>
      <origin xyz="0 0 0.05"/>
      <geometry><cylinder radius="0.075" length="0.1"/></geometry>
    </collision>
  </link>
  <link name="shoulder_link">
    <inertial>
      <origin xyz="0 0 0"/>
      <mass value="3.7"/>
      <inertia ixx="0.0102675" ixy="0" ixz="0" iyy="0.0102675" iyz="0" izz="0.00666"/>
    </inertial>
    <collision>
      <geometry><cylinder radius="0.06" length="0.15"/></geometry>
    </collision>
  </link>
  <link name="upper_arm_link">
    <inertial>
      <origin xyz="0 0 0.2125"/>
      <mass value="8.4"/>
      <inertia ixx="0.13279" ixy="0" ixz="0" iyy="0.13279" iyz="0" izz="0.012705"/>
    </inertial>
    <collision>
      <origin xyz="0 0 0.2125"/>
      <geometry><cylinder radius="0.055" length="0.425"/></geometry>
    </collision>
  </link>
  <link name="forearm_link">
    <inertial>
      <origin xyz="0 0 0.196"/>
      <mass value="4.6"/>
      <inertia ixx="0.0303723" ixy="0" ixz="0" iyy="0.0303723" iyz="0" izz="0.00184"/>
    </inertial>
    <collision>
      <origin xyz="0 0 0.196"/>
      <geometry><cylinder radius="0.04" length="0.392"/></geometry>
    </collision>
  </link>
  <link name="wrist_1_link">
    <inertial>
      <origin xyz="0 0.06 0" rpy="1.5707963267948966 0 0"/>
      <mass value="1.2"/>
      <inertia ixx="0.00192" ixy="0" ixz="0" iyy="0.00192" iyz="0" izz="0.00096"/>
    </inertial>
    <collision>
      <origin xyz="0 0.06 0" rpy="1.5707963267948966 0 0"/>
      <geometry><cylinder radius="0.04" length="0.12"/></geometry>
    </collision>
  </link>
  <link name="wrist_2_link">
    <inertial>
      <origin xyz="0 0 0.06"/>
      <mass value="1.2"/>
      <inertia ixx="0.00192" ixy="0" ixz="0" iyy="0.00192" iyz="0" izz="0.00096"/>
    </inertial>
    <collision>
      <origin xyz="0 0 0.06"/>
      <geometry><cylinder radius="0.04" length="0.12"/></geometry>
    </collision>
  </link>
  <link name="wrist_3_link">
    <inertial>
      <origin xyz="0 0.02 0" rpy="1.5707963267948966 0 0"/>
      <mass value="0.25"/>
      <inertia ixx="0.000121224" ixy="0" ixz="0" iyy="0.000121224" iyz="0" izz="0.000175781"/>
    </inertial>
    <collision>
      <origin xyz="0 0.02 0" rpy="1.5707963267948966 0 0"/>
      <geometry><cylinder radius="0.0375" length="0.04"/></geometry>
    </collision>
  </link>
  <link name="tool0"/>

  <joint name="shoulder_pan" type="revolute">
    <parent link="base_link"/>
    <child link="shoulder_link"/>
    <origin xyz="0 0 0.1625"/>
    <axis xyz="0 0 1"/>
    <limit lower="-6.2832" upper="6.2832" effort="150" velocity="3.15"/>
    <dynamics damping="0.4" friction="2.0"/>
  </joint>
  <joint name="shoulder_lift" type="revolute">
    <parent link="shoulder_link"/>
    <child link="upper_arm_link"/>
    <origin xyz="0 0.138 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-6.2832" upper="6.2832" effort="150" velocity="3.15"/>
    <dynamics damping="0.4" friction="2.0"/>
  </joint>
  <joint name="elbow" type="revolute">
    <parent link="upper_arm_link"/>
    <child link="forearm_link"/>
    <origin xyz="0 -0.12 0.425"/>
    <axis xyz="0 1 0"/>
    <limit lower="-3.1416" upper="3.1416" effort="150" velocity="3.15"/>
    <dynamics damping="0.3" friction="1.5"/>
  </joint>
  <joint name="wrist_1" type="revolute">
    <parent link="forearm_link"/>
    <child link="wrist_1_link"/>
    <origin xyz="0 0 0.392"/>
    <axis xyz="0 1 0"/>
    <limit lower="-6.2832" upper="6.2832" effort="28" velocity="3.2"/>
    <dynamics damping="0.1" friction="0.5"/>
  </joint>
  <joint name="wrist_2" type="revolute">
    <parent link="wrist_1_link"/>
    <child link="wrist_2_link"/>
    <origin xyz="0 0.093 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-6.2832" upper="6.2832" effort="28" velocity="3.2"/>
    <dynamics damping="0.1" friction="0.5"/>
  </joint>
  <joint name="wrist_3" type="continuous">
    <parent link="wrist_2_link"/>
    <child link="wrist_3_link"/>
    <origin xyz="0 0 0.09465"/>
    <axis xyz="0 1 0"/>
    <limit effort="28" velocity="3.2"/>
    <dynamics damping="0.1" friction="0.5"/>
  </joint>
  <joint name="flange" type="fixed">
    <parent link="wrist_3_link"/>
    <child link="tool0"/>
    <origin xyz="0 0.0823 0" rpy="-1.5707963267948966 0 0"/>
  </joint>
</robot>
