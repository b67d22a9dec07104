<?xml version="1.0"?>
<!-- One link about z whose collision shape is the cube of cube.stl scaled to a 0.1 m block at x = 0.5. -->
<robot name="mesh_arm1">
  <link name="base"/>
  <link name="l1">
    <collision><origin xyz="0.5 0 0"/><geometry><mesh filename="cube.stl" scale="0.1 0.1 0.1"/></geometry></collision>
  </link>
  <joint name="j1" type="revolute">
    <parent link="base"/><child link="l1"/>
    <origin xyz="0 0 0"/><axis xyz="0 0 1"/><limit lower="-3" upper="3" effort="1" velocity="1"/>
  </joint>
</robot>
