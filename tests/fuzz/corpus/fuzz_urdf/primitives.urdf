<?xml version="1.0"?>
<!-- Every joint type and visual shape halfdr reads. -->
<robot name="primitives">
  <link name="base">
    <visual><origin xyz="0 0 0.05" rpy="0 0 0"/><geometry><box size="0.2 0.2 0.1"/></geometry></visual>
  </link>
  <link name="column">
    <visual><geometry><cylinder radius="0.03" length="0.4"/></geometry></visual>
  </link>
  <link name="slider">
    <visual><origin xyz="0.1 0 0" rpy="0 1.5708 0"/><geometry><sphere radius="0.02"/></geometry></visual>
  </link>
  <link name="tool">
    <visual><geometry><mesh filename="package://hp3j/meshes/tool0.stl" scale="0.5 0.5 0.5"/></geometry></visual>
  </link>
  <link name="marker"/>
  <joint name="turn" type="continuous">
    <parent link="base"/><child link="column"/><origin xyz="0 0 0.1"/><axis xyz="0 0 1"/>
  </joint>
  <joint name="lift" type="prismatic">
    <parent link="column"/><child link="slider"/><origin xyz="0 0 0.2"/><axis xyz="0 0 1"/>
    <limit lower="-0.1" upper="0.15" effort="10" velocity="0.2"/>
  </joint>
  <joint name="wrist" type="revolute">
    <parent link="slider"/><child link="tool"/><origin xyz="0.1 0 0" rpy="0 0 0.5"/><axis xyz="1 0 0"/>
    <limit lower="-1.57" upper="1.57" effort="5" velocity="1"/>
  </joint>
  <joint name="mark" type="fixed">
    <parent link="tool"/><child link="marker"/><origin xyz="0 0 0.05"/>
  </joint>
</robot>
