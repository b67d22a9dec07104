<?xml version="1.0"?>
<!-- A test arm whose joint axes are not z: revolute about y, prismatic along x, revolute about a tilted axis,
     revolute about z; off-diagonal inertias. It exercises the general (non-z) paths of the dynamics. -->
<robot name="mixed">
  <link name="base"/>
  <link name="l1">
    <inertial><origin xyz="0.1 0.02 0.3" rpy="0.1 0.2 0.3"/><mass value="3.0"/>
      <inertia ixx="0.05" ixy="0.004" ixz="-0.002" iyy="0.06" iyz="0.003" izz="0.02"/></inertial>
  </link>
  <link name="l2">
    <inertial><origin xyz="0.2 0 0.05" rpy="0 0.4 0"/><mass value="2.0"/>
      <inertia ixx="0.02" ixy="0" ixz="0.001" iyy="0.03" iyz="0" izz="0.025"/></inertial>
  </link>
  <link name="l3">
    <inertial><origin xyz="0.05 0.1 0" rpy="0.3 0 0"/><mass value="1.5"/>
      <inertia ixx="0.01" ixy="-0.001" ixz="0" iyy="0.012" iyz="0.0005" izz="0.008"/></inertial>
  </link>
  <link name="l4">
    <inertial><origin xyz="0 0 0.08" rpy="0 0 0"/><mass value="0.7"/>
      <inertia ixx="0.003" ixy="0" ixz="0" iyy="0.003" iyz="0" izz="0.002"/></inertial>
  </link>
  <joint name="j1" type="revolute"><parent link="base"/><child link="l1"/>
    <origin xyz="0 0 0.2" rpy="0 0 0"/><axis xyz="0 1 0"/><limit lower="-3" upper="3" effort="100" velocity="2"/></joint>
  <joint name="j2" type="prismatic"><parent link="l1"/><child link="l2"/>
    <origin xyz="0.1 0 0.4" rpy="0.2 0 0"/><axis xyz="1 0 0"/><limit lower="-0.5" upper="0.5" effort="100" velocity="1"/></joint>
  <joint name="j3" type="revolute"><parent link="l2"/><child link="l3"/>
    <origin xyz="0.3 0 0" rpy="0 0.3 0.1"/><axis xyz="0.6 0 0.8"/><limit lower="-3" upper="3" effort="100" velocity="2"/></joint>
  <joint name="j4" type="continuous"><parent link="l3"/><child link="l4"/>
    <origin xyz="0 0.2 0" rpy="0 0 0"/><axis xyz="0 0 1"/></joint>
</robot>
