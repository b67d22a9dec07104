<?xml version="1.0"?>
<!-- A 3-joint arm written by hand: RRR with a shoulder offset and a fixed tool link. Its DH table
     (standard) is in tests/kinematics_urdf.rs. -->
<robot name="three_joint">
  <link name="base"/>
  <link name="l1">
    <inertial><origin xyz="0 0 0.1"/><mass value="2"/><inertia ixx="0.01" ixy="0" ixz="0" iyy="0.01" iyz="0" izz="0.005"/></inertial>
    <collision><geometry><cylinder radius="0.05" length="0.3"/></geometry></collision>
  </link>
  <link name="l2"/>
  <link name="l3"/>
  <link name="tool0"/>
  <joint name="j1" type="revolute">
    <parent link="base"/><child link="l1"/>
    <origin xyz="0 0 0" rpy="0 0 0"/><axis xyz="0 0 1"/>
    <limit lower="-3" upper="3" effort="10" velocity="1"/>
  </joint>
  <joint name="j2" type="revolute">
    <parent link="l1"/><child link="l2"/>
    <origin xyz="0 0 0.4" rpy="1.5707963267948966 0 0"/><axis xyz="0 0 1"/>
    <limit lower="-2" upper="2" effort="10" velocity="1"/>
  </joint>
  <joint name="j3" type="continuous">
    <parent link="l2"/><child link="l3"/>
    <origin xyz="0.5 0 0" rpy="0 0 0"/><axis xyz="0 0 1"/>
  </joint>
  <joint name="tool" type="fixed">
    <parent link="l3"/><child link="tool0"/>
    <origin xyz="0.3 0 0" rpy="0 0 0"/>
  </joint>
</robot>
