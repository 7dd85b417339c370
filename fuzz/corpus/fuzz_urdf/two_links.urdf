<?xml version="1.0"?>
<robot name="two_links">
  <link name="base_link">
    <collision><origin xyz="0 0 0.1" rpy="0 0 0"/><geometry><box size="0.2 0.2 0.2"/></geometry></collision>
  </link>
  <link name="arm_link">
    <collision><geometry><cylinder radius="0.05" length="0.3"/></geometry></collision>
    <collision><geometry><sphere radius="0.04"/></geometry></collision>
  </link>
  <link name="tool_link"/>
  <joint name="arm_joint" type="revolute">
    <parent link="base_link"/><child link="arm_link"/>
    <origin xyz="0 0 0.2" rpy="0 0.5 0"/><axis xyz="0 0 1"/>
    <limit lower="-1.57" upper="1.57" effort="10" velocity="1"/>
  </joint>
  <joint name="slide_joint" type="prismatic">
    <parent link="arm_link"/><child link="tool_link"/>
    <axis xyz="1 0 0"/><limit lower="0" upper="0.1" effort="1" velocity="0.1"/>
  </joint>
</robot>
