<?xml version="1.0"?>
<!-- A planar 2-link leg (joints about y): a 5 kg hip body whose CoM is 0.05 m ahead of
     the hip joint, a 0.4 m / 2 kg thigh, a 0.4 m / 1 kg shin, a foot frame at the shin tip.
     Masses sit at mid-links (slender rods, inertia m L^2/12 about x and y). -->
<robot name="leg2">
  <link name="hip">
    <inertial>
      <origin xyz="0.05 0 0" rpy="0 0 0"/>
      <mass value="5.0"/>
      <inertia ixx="0.02" ixy="0" ixz="0" iyy="0.02" iyz="0" izz="0.02"/>
    </inertial>
  </link>
  <link name="thigh">
    <inertial>
      <origin xyz="0 0 -0.2" rpy="0 0 0"/>
      <mass value="2.0"/>
      <inertia ixx="0.02666666666666667" ixy="0" ixz="0" iyy="0.02666666666666667" iyz="0" izz="0.0001"/>
    </inertial>
  </link>
  <link name="shin">
    <inertial>
      <origin xyz="0 0 -0.2" rpy="0 0 0"/>
      <mass value="1.0"/>
      <inertia ixx="0.013333333333333334" ixy="0" ixz="0" iyy="0.013333333333333334" iyz="0" izz="0.0001"/>
    </inertial>
  </link>
  <link name="foot"/>
  <joint name="hip_pitch" type="revolute">
    <parent link="hip"/><child link="thigh"/><origin xyz="0 0 0" rpy="0 0 0"/>
    <axis xyz="0 1 0"/><limit lower="-2.5" upper="2.5" effort="60" velocity="10"/>
  </joint>
  <joint name="knee" type="revolute">
    <parent link="thigh"/><child link="shin"/><origin xyz="0 0 -0.4" rpy="0 0 0"/>
    <axis xyz="0 1 0"/><limit lower="-2.5" upper="2.5" effort="60" velocity="10"/>
  </joint>
  <joint name="ankle_fix" type="fixed">
    <parent link="shin"/><child link="foot"/><origin xyz="0 0 -0.4" rpy="0 0 0"/>
  </joint>
</robot>
