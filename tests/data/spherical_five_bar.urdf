<?xml version="1.0"?>
<robot name="spherical_five_bar" xmlns:pkm="urn:pkm-dhj:1">
  <link name="base"/>
  <link name="leg1_l1"/>
  <joint name="leg1_A" type="revolute">
    <parent link="base"/><child link="leg1_l1"/>
    <origin xyz="0.0447213595499958 0 0.289442719099992" rpy="0 0 0"/>
    <axis xyz="0.447213595499958 0 0.894427190999916"/>
    <limit lower="-2.5" upper="2.5" effort="100" velocity="1"/>
  </joint>
  <link name="leg1_l2"/>
  <joint name="leg1_B" type="revolute">
    <parent link="leg1_l1"/><child link="leg1_l2"/>
    <origin xyz="0.016374621447196 0.0407306539981278 -0.0215582957697785" rpy="0 0 0"/>
    <axis xyz="0.610959809971918 0.407306539981278 0.678844233302131"/>
    <limit lower="-2.5" upper="2.5" effort="100" velocity="1"/>
  </joint>
  <link name="platform"/>
  <joint name="platform_fix" type="fixed">
    <parent link="leg1_l2"/><child link="platform"/>
    <origin xyz="-0.0610959809971918 -0.0407306539981278 -0.0678844233302131" rpy="0 0 0"/>
  </joint>
  <link name="platform_C"/>
  <joint name="platform_C" type="fixed">
    <parent link="platform"/><child link="platform_C"/>
    <origin xyz="0 0.0447213595499958 0.0894427190999916" rpy="0 0 0"/>
  </joint>
  <link name="leg2_l1"/>
  <joint name="leg2_A" type="revolute">
    <parent link="base"/><child link="leg2_l1"/>
    <origin xyz="-0.0447213595499958 0 0.289442719099992" rpy="0 0 0"/>
    <axis xyz="-0.447213595499958 0 0.894427190999916"/>
    <limit lower="-2.5" upper="2.5" effort="100" velocity="1"/>
  </joint>
  <link name="leg2_l2"/>
  <joint name="leg2_B" type="revolute">
    <parent link="leg2_l1"/><child link="leg2_l2"/>
    <origin xyz="-0.016374621447196 0.0407306539981278 -0.0215582957697785" rpy="0 0 0"/>
    <axis xyz="-0.610959809971918 0.407306539981278 0.678844233302131"/>
    <limit lower="-2.5" upper="2.5" effort="100" velocity="1"/>
  </joint>
  <link name="leg2_tip"/>
  <joint name="leg2_tipj" type="fixed">
    <parent link="leg2_l2"/><child link="leg2_tip"/>
    <origin xyz="0.0610959809971918 0.00399070555186796 0.0215582957697785" rpy="0 0 0"/>
  </joint>
  <pkm:closure name="leg2_C" type="revolute" frame1="leg2_tip" frame2="platform_C" axis="0 0.447213595499958 0.894427190999916"/>
  <pkm:actuated joint="leg1_A"/>
  <pkm:actuated joint="leg2_A"/>
  <pkm:platform link="platform"/>
  <pkm:task coordinates="roll pitch" orientation="rpy"/>
</robot>
