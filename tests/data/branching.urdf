<?xml version="1.0"?>
<robot name="branching">
  <link name="base"/><link name="left"/><link name="right"/>
  <joint name="jl" type="revolute"><parent link="base"/><child link="left"/><axis xyz="0 0 1"/><limit lower="-1" upper="1" effort="1" velocity="1"/></joint>
  <joint name="jr" type="prismatic"><parent link="base"/><child link="right"/><axis xyz="1 0 0"/><limit lower="0" upper="1" effort="1" velocity="1"/></joint>
</robot>
