<?xml version="1.0"?>
<!-- Two links about z whose collision shapes are meshes: the first the cube of cube.stl scaled to a 0.1 m
     block at the middle of the link, the second a file that is not there. -->
<robot name="mesh_arm">
  <link name="base"/>
  <link name="l1">
    <collision><origin xyz="0.5 0 0"/><geometry><mesh filename="cube.stl" scale="0.1 0.1 0.1"/></geometry></collision>
  </link>
  <link name="l2">
    <collision><origin xyz="0.4 0 0"/><geometry><mesh filename="missing.stl"/></geometry></collision>
  </link>
  <joint name="j1" type="revolute">
    <parent link="base"/><child link="l1"/>
    <origin xyz="0 0 0"/><axis xyz="0 0 1"/><limit lower="-3" upper="3" effort="1" velocity="1"/>
  </joint>
  <joint name="j2" type="revolute">
    <parent link="l1"/><child link="l2"/>
    <origin xyz="1 0 0"/><axis xyz="0 0 1"/><limit lower="-3" upper="3" effort="1" velocity="1"/>
  </joint>
</robot>
