<?xml version="1.0"?>
<!-- A small quadruped for the floating-base examples: a 6 kg trunk (0.4 x 0.2 x 0.1 m) on
     four two-joint legs (hip and knee pitch about y), 0.2 m thighs (0.6 kg) and shins
     (0.3 kg), point feet (50 g spheres). With hips at 0.6 rad and knees at -1.2 rad each
     foot stands 0.33 m below its hip, under it: the robot stands with the trunk at 0.35 m.
     Inertias are the uniform solids of the collision shapes. -->
<robot name="quadruped">
  <link name="trunk">
    <inertial>
      <mass value="6.0"/>
      <inertia ixx="0.025" ixy="0" ixz="0" iyy="0.085" iyz="0" izz="0.1"/>
    </inertial>
    <collision><geometry><box size="0.4 0.2 0.1"/></geometry></collision>
  </link>
  <link name="FL_thigh">
    <inertial>
      <origin xyz="0 0 -0.1"/>
      <mass value="0.6"/>
      <inertia ixx="0.00206" ixy="0" ixz="0" iyy="0.00206" iyz="0" izz="0.00012"/>
    </inertial>
    <collision><origin xyz="0 0 -0.1"/><geometry><cylinder radius="0.02" length="0.2"/></geometry></collision>
  </link>
  <link name="FL_shin">
    <inertial>
      <origin xyz="0 0 -0.1"/>
      <mass value="0.3"/>
      <inertia ixx="0.001017" ixy="0" ixz="0" iyy="0.001017" iyz="0" izz="0.0000338"/>
    </inertial>
    <collision><origin xyz="0 0 -0.1"/><geometry><cylinder radius="0.015" length="0.2"/></geometry></collision>
  </link>
  <link name="FL_foot">
    <inertial>
      <mass value="0.05"/>
      <inertia ixx="0.000008" ixy="0" ixz="0" iyy="0.000008" iyz="0" izz="0.000008"/>
    </inertial>
    <collision><geometry><sphere radius="0.02"/></geometry></collision>
  </link>
  <joint name="FL_hip" type="revolute">
    <parent link="trunk"/><child link="FL_thigh"/>
    <origin xyz="0.18 0.1 0"/><axis xyz="0 1 0"/>
    <limit lower="-1.5" upper="1.5" effort="20" velocity="10"/>
    <dynamics damping="0.01" friction="0.02"/>
  </joint>
  <joint name="FL_knee" type="revolute">
    <parent link="FL_thigh"/><child link="FL_shin"/>
    <origin xyz="0 0 -0.2"/><axis xyz="0 1 0"/>
    <limit lower="-2.6" upper="0" effort="20" velocity="10"/>
    <dynamics damping="0.01" friction="0.02"/>
  </joint>
  <joint name="FL_ankle" type="fixed">
    <parent link="FL_shin"/><child link="FL_foot"/>
    <origin xyz="0 0 -0.2"/>
  </joint>
  <link name="FR_thigh">
    <inertial>
      <origin xyz="0 0 -0.1"/>
      <mass value="0.6"/>
      <inertia ixx="0.00206" ixy="0" ixz="0" iyy="0.00206" iyz="0" izz="0.00012"/>
    </inertial>
    <collision><origin xyz="0 0 -0.1"/><geometry><cylinder radius="0.02" length="0.2"/></geometry></collision>
  </link>
  <link name="FR_shin">
    <inertial>
      <origin xyz="0 0 -0.1"/>
      <mass value="0.3"/>
      <inertia ixx="0.001017" ixy="0" ixz="0" iyy="0.001017" iyz="0" izz="0.0000338"/>
    </inertial>
    <collision><origin xyz="0 0 -0.1"/><geometry><cylinder radius="0.015" length="0.2"/></geometry></collision>
  </link>
  <link name="FR_foot">
    <inertial>
      <mass value="0.05"/>
      <inertia ixx="0.000008" ixy="0" ixz="0" iyy="0.000008" iyz="0" izz="0.000008"/>
    </inertial>
    <collision><geometry><sphere radius="0.02"/></geometry></collision>
  </link>
  <joint name="FR_hip" type="revolute">
    <parent link="trunk"/><child link="FR_thigh"/>
    <origin xyz="0.18 -0.1 0"/><axis xyz="0 1 0"/>
    <limit lower="-1.5" upper="1.5" effort="20" velocity="10"/>
    <dynamics damping="0.01" friction="0.02"/>
  </joint>
  <joint name="FR_knee" type="revolute">
    <parent link="FR_thigh"/><child link="FR_shin"/>
    <origin xyz="0 0 -0.2"/><axis xyz="0 1 0"/>
    <limit lower="-2.6" upper="0" effort="20" velocity="10"/>
    <dynamics damping="0.01" friction="0.02"/>
  </joint>
  <joint name="FR_ankle" type="fixed">
    <parent link="FR_shin"/><child link="FR_foot"/>
    <origin xyz="0 0 -0.2"/>
  </joint>
  <link name="HL_thigh">
    <inertial>
      <origin xyz="0 0 -0.1"/>
      <mass value="0.6"/>
      <inertia ixx="0.00206" ixy="0" ixz="0" iyy="0.00206" iyz="0" izz="0.00012"/>
    </inertial>
    <collision><origin xyz="0 0 -0.1"/><geometry><cylinder radius="0.02" length="0.2"/></geometry></collision>
  </link>
  <link name="HL_shin">
    <inertial>
      <origin xyz="0 0 -0.1"/>
      <mass value="0.3"/>
      <inertia ixx="0.001017" ixy="0" ixz="0" iyy="0.001017" iyz="0" izz="0.0000338"/>
    </inertial>
    <collision><origin xyz="0 0 -0.1"/><geometry><cylinder radius="0.015" length="0.2"/></geometry></collision>
  </link>
  <link name="HL_foot">
    <inertial>
      <mass value="0.05"/>
      <inertia ixx="0.000008" ixy="0" ixz="0" iyy="0.000008" iyz="0" izz="0.000008"/>
    </inertial>
    <collision><geometry><sphere radius="0.02"/></geometry></collision>
  </link>
  <joint name="HL_hip" type="revolute">
    <parent link="trunk"/><child link="HL_thigh"/>
    <origin xyz="-0.18 0.1 0"/><axis xyz="0 1 0"/>
    <limit lower="-1.5" upper="1.5" effort="20" velocity="10"/>
    <dynamics damping="0.01" friction="0.02"/>
  </joint>
  <joint name="HL_knee" type="revolute">
    <parent link="HL_thigh"/><child link="HL_shin"/>
    <origin xyz="0 0 -0.2"/><axis xyz="0 1 0"/>
    <limit lower="-2.6" upper="0" effort="20" velocity="10"/>
    <dynamics damping="0.01" friction="0.02"/>
  </joint>
  <joint name="HL_ankle" type="fixed">
    <parent link="HL_shin"/><child link="HL_foot"/>
    <origin xyz="0 0 -0.2"/>
  </joint>
  <link name="HR_thigh">
    <inertial>
      <origin xyz="0 0 -0.1"/>
      <mass value="0.6"/>
      <inertia ixx="0.00206" ixy="0" ixz="0" iyy="0.00206" iyz="0" izz="0.00012"/>
    </inertial>
    <collision><origin xyz="0 0 -0.1"/><geometry><cylinder radius="0.02" length="0.2"/></geometry></collision>
  </link>
  <link name="HR_shin">
    <inertial>
      <origin xyz="0 0 -0.1"/>
      <mass value="0.3"/>
      <inertia ixx="0.001017" ixy="0" ixz="0" iyy="0.001017" iyz="0" izz="0.0000338"/>
    </inertial>
    <collision><origin xyz="0 0 -0.1"/><geometry><cylinder radius="0.015" length="0.2"/></geometry></collision>
  </link>
  <link name="HR_foot">
    <inertial>
      <mass value="0.05"/>
      <inertia ixx="0.000008" ixy="0" ixz="0" iyy="0.000008" iyz="0" izz="0.000008"/>
    </inertial>
    <collision><geometry><sphere radius="0.02"/></geometry></collision>
  </link>
  <joint name="HR_hip" type="revolute">
    <parent link="trunk"/><child link="HR_thigh"/>
    <origin xyz="-0.18 -0.1 0"/><axis xyz="0 1 0"/>
    <limit lower="-1.5" upper="1.5" effort="20" velocity="10"/>
    <dynamics damping="0.01" friction="0.02"/>
  </joint>
  <joint name="HR_knee" type="revolute">
    <parent link="HR_thigh"/><child link="HR_shin"/>
    <origin xyz="0 0 -0.2"/><axis xyz="0 1 0"/>
    <limit lower="-2.6" upper="0" effort="20" velocity="10"/>
    <dynamics damping="0.01" friction="0.02"/>
  </joint>
  <joint name="HR_ankle" type="fixed">
    <parent link="HR_shin"/><child link="HR_foot"/>
    <origin xyz="0 0 -0.2"/>
  </joint>
</robot>
