<?xml version="1.0"?>
<!-- A UR5 as URDF, written from its standard DH table (d, a, alpha of ur_description), so its link frames
     are the DH frames: fk of this file equals fk of stdlib robots/ur5. Masses are those of the UR5;
     centres of mass sit halfway along each link, inertias are those of thin rods (approximate). -->
<robot name="ur5">
  <link name="base_link">
    <inertial><origin xyz="0 0 0.03"/><mass value="4.0"/><inertia ixx="0.00443" ixy="0" ixz="0" iyy="0.00443" iyz="0" izz="0.0072"/></inertial>
    <collision><origin xyz="0 0 0.04"/><geometry><cylinder radius="0.075" length="0.08"/></geometry></collision>
  </link>
  <link name="shoulder_link">
    <inertial><origin xyz="0 -0.0445795 -2.72971e-18"/><mass value="3.7"/><inertia ixx="0.00255104" ixy="0" ixz="0" iyy="0.00255104" iyz="0" izz="0.0037"/></inertial>
    <collision><origin xyz="0 -0.0445795 -2.72971e-18"/><geometry><sphere radius="0.05"/></geometry></collision>
  </link>
  <link name="upper_arm_link">
    <inertial><origin xyz="0.2125 -0 -0"/><mass value="8.393"/><inertia ixx="0.126432" ixy="0" ixz="0" iyy="0.126432" iyz="0" izz="0.008393"/></inertial>
    <collision><origin xyz="0.2125 -0 -0"/><geometry><sphere radius="0.2125"/></geometry></collision>
  </link>
  <link name="forearm_link">
    <inertial><origin xyz="0.196125 -0 -0"/><mass value="2.275"/><inertia ixx="0.0292693" ixy="0" ixz="0" iyy="0.0292693" iyz="0" izz="0.002275"/></inertial>
    <collision><origin xyz="0.196125 -0 -0"/><geometry><sphere radius="0.1961"/></geometry></collision>
  </link>
  <link name="wrist_1_link">
    <inertial><origin xyz="0 -0.054575 -3.34175e-18"/><mass value="1.219"/><inertia ixx="0.00131024" ixy="0" ixz="0" iyy="0.00131024" iyz="0" izz="0.001219"/></inertial>
    <collision><origin xyz="0 -0.054575 -3.34175e-18"/><geometry><sphere radius="0.05457"/></geometry></collision>
  </link>
  <link name="wrist_2_link">
    <inertial><origin xyz="0 0.047325 -2.89782e-18"/><mass value="1.219"/><inertia ixx="0.00101005" ixy="0" ixz="0" iyy="0.00101005" iyz="0" izz="0.001219"/></inertial>
    <collision><origin xyz="0 0.047325 -2.89782e-18"/><geometry><sphere radius="0.05"/></geometry></collision>
  </link>
  <link name="wrist_3_link">
    <inertial><origin xyz="0 -0 -0.04115"/><mass value="0.1879"/><inertia ixx="0.000206058" ixy="0" ixz="0" iyy="0.000206058" iyz="0" izz="0.0001879"/></inertial>
    <collision><origin xyz="0 -0 -0.04115"/><geometry><sphere radius="0.05"/></geometry></collision>
  </link>
  <link name="tool0"/>
  <joint name="shoulder_pan_joint" type="revolute">
    <parent link="base_link"/><child link="shoulder_link"/>
    <origin xyz="0 0 0" rpy="0 0 0"/><axis xyz="0 0 1"/>
    <limit lower="-6.2831853071795862" upper="6.2831853071795862" effort="150" velocity="3.15"/>
  </joint>
  <joint name="shoulder_lift_joint" type="revolute">
    <parent link="shoulder_link"/><child link="upper_arm_link"/>
    <origin xyz="0 0 0.089159" rpy="1.5707963267948966 0 0"/><axis xyz="0 0 1"/>
    <limit lower="-6.2831853071795862" upper="6.2831853071795862" effort="150" velocity="3.15"/>
  </joint>
  <joint name="elbow_joint" type="revolute">
    <parent link="upper_arm_link"/><child link="forearm_link"/>
    <origin xyz="-0.425 0 0" rpy="0 0 0"/><axis xyz="0 0 1"/>
    <limit lower="-3.1415926535897931" upper="3.1415926535897931" effort="150" velocity="3.15"/>
  </joint>
  <joint name="wrist_1_joint" type="revolute">
    <parent link="forearm_link"/><child link="wrist_1_link"/>
    <origin xyz="-0.39225 0 0" rpy="0 0 0"/><axis xyz="0 0 1"/>
    <limit lower="-6.2831853071795862" upper="6.2831853071795862" effort="150" velocity="3.15"/>
  </joint>
  <joint name="wrist_2_joint" type="revolute">
    <parent link="wrist_1_link"/><child link="wrist_2_link"/>
    <origin xyz="0 0 0.10915" rpy="1.5707963267948966 0 0"/><axis xyz="0 0 1"/>
    <limit lower="-6.2831853071795862" upper="6.2831853071795862" effort="150" velocity="3.15"/>
  </joint>
  <joint name="wrist_3_joint" type="revolute">
    <parent link="wrist_2_link"/><child link="wrist_3_link"/>
    <origin xyz="0 0 0.09465" rpy="-1.5707963267948966 0 0"/><axis xyz="0 0 1"/>
    <limit lower="-6.2831853071795862" upper="6.2831853071795862" effort="150" velocity="3.15"/>
  </joint>
  <joint name="ee_fixed_joint" type="fixed">
    <parent link="wrist_3_link"/><child link="tool0"/>
    <origin xyz="0 0 0.0823" rpy="0 0 0"/>
  </joint>
</robot>
