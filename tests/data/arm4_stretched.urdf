<?xml version="1.0"?>
<!-- A 4-R serial arm (base yaw, then shoulder, elbow and wrist about parallel axes) stretched out at q = 0: its
     reference configuration is singular, the elbow-up and elbow-down branches meet there. -->
<robot name="arm4_stretched" xmlns:pkm="urn:pkm-dhj:1">
  <link name="base"/>
  <joint name="turn" type="revolute">
    <parent link="base"/><child link="column"/><origin xyz="0 0 0.25" rpy="0 0 0"/><axis xyz="0 0 1"/>
    <limit lower="-2.8" upper="2.8" effort="1" velocity="1"/>
  </joint>
  <link name="column"/>
  <joint name="shoulder" type="revolute">
    <parent link="column"/><child link="upper_arm"/><origin xyz="0 0 0" rpy="1.5707963267948966 0 0"/>
    <axis xyz="0 0 1"/><limit lower="-2.8" upper="2.8" effort="1" velocity="1"/>
  </joint>
  <link name="upper_arm"/>
  <joint name="elbow" type="revolute">
    <parent link="upper_arm"/><child link="forearm"/><origin xyz="0.35 0 0" rpy="0 0 0"/><axis xyz="0 0 1"/>
    <limit lower="-2.8" upper="2.8" effort="1" velocity="1"/>
  </joint>
  <link name="forearm"/>
  <joint name="wrist" type="revolute">
    <parent link="forearm"/><child link="hand"/><origin xyz="0.3 0 0" rpy="0 0 0"/><axis xyz="0 0 1"/>
    <limit lower="-2.8" upper="2.8" effort="1" velocity="1"/>
  </joint>
  <link name="hand"/>
  <joint name="tool_mount" type="fixed">
    <parent link="hand"/><child link="tool"/><origin xyz="0.08 0 0" rpy="-1.5707963267948966 0 0"/>
  </joint>
  <link name="tool"/>
  <pkm:actuated joint="turn"/><pkm:actuated joint="shoulder"/><pkm:actuated joint="elbow"/>
  <pkm:actuated joint="wrist"/>
  <pkm:platform link="tool"/>
  <pkm:task coordinates="x y z pitch" orientation="rpy"/>
</robot>
