<?xml version="1.0"?>
<!-- A 4 kg box, 0.4 x 0.2 x 0.1 m, standing on four massless feet at its bottom corners.
     Floating base only: the feet are fixed-joint links (frames FL/FR/HL/HR_foot). -->
<robot name="box4">
  <link name="body">
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <mass value="4.0"/>
      <inertia ixx="0.01666666666666667" ixy="0" ixz="0" iyy="0.05666666666666667" iyz="0" izz="0.06666666666666667"/>
    </inertial>
  </link>
  <link name="FL_foot"/>
  <link name="FR_foot"/>
  <link name="HL_foot"/>
  <link name="HR_foot"/>
  <link name="nose"/>
  <joint name="FL_fix" type="fixed"><parent link="body"/><child link="FL_foot"/><origin xyz="0.2 0.1 -0.05" rpy="0 0 0"/></joint>
  <joint name="FR_fix" type="fixed"><parent link="body"/><child link="FR_foot"/><origin xyz="0.2 -0.1 -0.05" rpy="0 0 0"/></joint>
  <joint name="HL_fix" type="fixed"><parent link="body"/><child link="HL_foot"/><origin xyz="-0.2 0.1 -0.05" rpy="0 0 0"/></joint>
  <joint name="HR_fix" type="fixed"><parent link="body"/><child link="HR_foot"/><origin xyz="-0.2 -0.1 -0.05" rpy="0 0 0"/></joint>
  <!-- a point 0.2 m ahead of the front feet, on their plane: with FL, FR and nose as the only
       contacts the CoM is behind the support, so the nose must pull -->
  <joint name="nose_fix" type="fixed"><parent link="body"/><child link="nose"/><origin xyz="0.4 0 -0.05" rpy="0 0 0"/></joint>
</robot>
