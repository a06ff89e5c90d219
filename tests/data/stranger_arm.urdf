<?xml version="1.0"?>
<robot name="stranger">
  <!-- A 3-DOF arm with a prismatic gripper, written in another style than robots/:
       box links with visual shapes only and inertias of those boxes. Clean. -->
  <link name="base">
    <visual><origin xyz="0 0 0.05"/><geometry><box size="0.3 0.3 0.1"/></geometry></visual>
    <inertial><origin xyz="0 0 0.05"/><mass value="5.0"/><inertia ixx="0.0416667" ixy="0" ixz="0" iyy="0.0416667" iyz="0" izz="0.075"/></inertial>
  </link>
  <link name="l1">
    <visual><origin xyz="0 0 0.2"/><geometry><box size="0.1 0.1 0.4"/></geometry></visual>
    <inertial><origin xyz="0 0 0.2"/><mass value="3.0"/><inertia ixx="0.0425" ixy="0" ixz="0" iyy="0.0425" iyz="0" izz="0.005"/></inertial>
  </link>
  <link name="l2">
    <visual><origin xyz="0 0 0.175"/><geometry><box size="0.08 0.08 0.35"/></geometry></visual>
    <inertial><origin xyz="0 0 0.175"/><mass value="2.0"/><inertia ixx="0.0214833" ixy="0" ixz="0" iyy="0.0214833" iyz="0" izz="0.00213333"/></inertial>
  </link>
  <link name="l3">
    <visual><origin xyz="0 0 0.075"/><geometry><box size="0.06 0.06 0.15"/></geometry></visual>
    <inertial><origin xyz="0 0 0.075"/><mass value="0.8"/><inertia ixx="0.00174" ixy="0" ixz="0" iyy="0.00174" iyz="0" izz="0.00048"/></inertial>
  </link>
  <link name="finger">
    <visual><origin xyz="0 0 0.03"/><geometry><box size="0.02 0.02 0.06"/></geometry></visual>
    <inertial><origin xyz="0 0 0.03"/><mass value="0.1"/><inertia ixx="3.33333e-05" ixy="0" ixz="0" iyy="3.33333e-05" iyz="0" izz="6.66667e-06"/></inertial>
  </link>
  <joint name="j1" type="revolute"><parent link="base"/><child link="l1"/><origin xyz="0 0 0.1"/><axis xyz="0 0 1"/><limit lower="-3" upper="3" effort="50" velocity="2"/></joint>
  <joint name="j2" type="revolute"><parent link="l1"/><child link="l2"/><origin xyz="0 0 0.4"/><axis xyz="0 1 0"/><limit lower="-2" upper="2" effort="50" velocity="2"/></joint>
  <joint name="j3" type="revolute"><parent link="l2"/><child link="l3"/><origin xyz="0 0 0.35"/><axis xyz="0 1 0"/><limit lower="-2" upper="2" effort="50" velocity="2"/></joint>
  <joint name="grip" type="prismatic"><parent link="l3"/><child link="finger"/><origin xyz="0 0 0.15"/><axis xyz="1 0 0"/><limit lower="0" upper="0.04" effort="50" velocity="2"/></joint>
</robot>
