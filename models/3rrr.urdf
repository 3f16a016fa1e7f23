<?xml version="1.0"?>
<!-- Planar 3-RRR parallel mechanism (actuated base joints, all axes along z): base joint circle 0.5 m, platform joint circle 0.15 m, links 0.25 m; reference pose O' = (0, 0, 50 mm), yaw 0. An overconstrained 2T1R mechanism with revolute actuators. Units: m, rad. -->
<robot name="3rrr" xmlns:pkm="urn:pkm-dhj:1">
  <material name="base"><color rgba="0.35 0.35 0.4 1"/></material>
  <material name="leg"><color rgba="0.75 0.75 0.78 1"/></material>
  <material name="rod"><color rgba="0.9 0.6 0.2 1"/></material>
  <material name="joint"><color rgba="0.2 0.2 0.25 1"/></material>
  <material name="platform"><color rgba="0.25 0.45 0.8 0.9"/></material>
  <material name="passive"><color rgba="0.3 0.7 0.4 1"/></material>
  <link name="base">
    <visual><origin xyz="0 0 0" rpy="0 0 0"/><geometry><cylinder radius="0.54" length="0.01"/></geometry><material name="base"/></visual>
  </link>
  <joint name="leg1_R1" type="revolute">
    <parent link="base"/>
    <child link="leg1_crank"/>
    <origin xyz="3.06161699787e-17 0.5 0.05" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-3.14159265359" upper="3.14159265359" effort="1000" velocity="1"/>
  </joint>
  <link name="leg1_crank">
    <visual><origin xyz="0 0 0" rpy="0 0 0"/><geometry><sphere radius="0.02"/></geometry><material name="joint"/></visual>
    <visual><origin xyz="-0.0892678553568 -0.0875 0" rpy="1.57079632679 -0.795398830184 -0.795398830184"/><geometry><cylinder radius="0.012" length="0.25"/></geometry><material name="leg"/></visual>
  </link>
  <joint name="leg1_R2" type="revolute">
    <parent link="leg1_crank"/>
    <child link="leg1_rod"/>
    <origin xyz="-0.178535710714 -0.175 0" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-3.14159265359" upper="3.14159265359" effort="1000" velocity="1"/>
  </joint>
  <link name="leg1_rod">
    <visual><origin xyz="0 0 0" rpy="0 0 0"/><geometry><sphere radius="0.018"/></geometry><material name="joint"/></visual>
    <visual><origin xyz="0.0892678553568 -0.0875 0" rpy="1.57079632679 0.795398830184 0.795398830184"/><geometry><cylinder radius="0.01" length="0.25"/></geometry><material name="rod"/></visual>
  </link>
  <joint name="leg1_tip" type="fixed">
    <parent link="leg1_rod"/>
    <child link="leg1_tip"/>
    <origin xyz="0.178535710714 -0.175 0" rpy="0 0 0"/>
  </joint>
  <link name="leg1_tip">
    <visual><origin xyz="0 0 0" rpy="0 0 0"/><geometry><sphere radius="0.016"/></geometry><material name="joint"/></visual>
  </link>
  <joint name="leg2_R1" type="revolute">
    <parent link="base"/>
    <child link="leg2_crank"/>
    <origin xyz="-0.433012701892 -0.25 0.05" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-3.14159265359" upper="3.14159265359" effort="1000" velocity="1"/>
  </joint>
  <link name="leg2_crank">
    <visual><origin xyz="0 0 0" rpy="0 0 0"/><geometry><sphere radius="0.02"/></geometry><material name="joint"/></visual>
    <visual><origin xyz="0.12041115051 -0.0335582304803 0" rpy="1.57079632679 1.29899627221 1.29899627221"/><geometry><cylinder radius="0.012" length="0.25"/></geometry><material name="leg"/></visual>
  </link>
  <joint name="leg2_R2" type="revolute">
    <parent link="leg2_crank"/>
    <child link="leg2_rod"/>
    <origin xyz="0.240822301019 -0.0671164609607 0" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-3.14159265359" upper="3.14159265359" effort="1000" velocity="1"/>
  </joint>
  <link name="leg2_rod">
    <visual><origin xyz="0 0 0" rpy="0 0 0"/><geometry><sphere radius="0.018"/></geometry><material name="joint"/></visual>
    <visual><origin xyz="0.0311432951527 0.12105823048 0" rpy="-1.57079632679 0.251798721012 -0.251798721012"/><geometry><cylinder radius="0.01" length="0.25"/></geometry><material name="rod"/></visual>
  </link>
  <joint name="leg2_tip" type="fixed">
    <parent link="leg2_rod"/>
    <child link="leg2_tip"/>
    <origin xyz="0.0622865903055 0.242116460961 0" rpy="0 0 0"/>
  </joint>
  <link name="leg2_tip">
    <visual><origin xyz="0 0 0" rpy="0 0 0"/><geometry><sphere radius="0.016"/></geometry><material name="joint"/></visual>
  </link>
  <joint name="leg3_R1" type="revolute">
    <parent link="base"/>
    <child link="leg3_crank"/>
    <origin xyz="0.433012701892 -0.25 0.05" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-3.14159265359" upper="3.14159265359" effort="1000" velocity="1"/>
  </joint>
  <link name="leg3_crank">
    <visual><origin xyz="0 0 0" rpy="0 0 0"/><geometry><sphere radius="0.02"/></geometry><material name="joint"/></visual>
    <visual><origin xyz="-0.0311432951527 0.12105823048 0" rpy="-1.57079632679 -0.251798721012 0.251798721012"/><geometry><cylinder radius="0.012" length="0.25"/></geometry><material name="leg"/></visual>
  </link>
  <joint name="leg3_R2" type="revolute">
    <parent link="leg3_crank"/>
    <child link="leg3_rod"/>
    <origin xyz="-0.0622865903055 0.242116460961 0" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-3.14159265359" upper="3.14159265359" effort="1000" velocity="1"/>
  </joint>
  <link name="leg3_rod">
    <visual><origin xyz="0 0 0" rpy="0 0 0"/><geometry><sphere radius="0.018"/></geometry><material name="joint"/></visual>
    <visual><origin xyz="-0.12041115051 -0.0335582304803 0" rpy="1.57079632679 -1.29899627221 -1.29899627221"/><geometry><cylinder radius="0.01" length="0.25"/></geometry><material name="rod"/></visual>
  </link>
  <joint name="leg3_tip" type="fixed">
    <parent link="leg3_rod"/>
    <child link="leg3_tip"/>
    <origin xyz="-0.240822301019 -0.0671164609607 0" rpy="0 0 0"/>
  </joint>
  <link name="leg3_tip">
    <visual><origin xyz="0 0 0" rpy="0 0 0"/><geometry><sphere radius="0.016"/></geometry><material name="joint"/></visual>
  </link>
  <joint name="platform_joint" type="floating">
    <parent link="base"/>
    <child link="platform"/>
    <origin xyz="0 0 0.05" rpy="0 0 0"/>
  </joint>
  <link name="platform">
    <visual><origin xyz="0 0 0" rpy="0 0 0"/><geometry><cylinder radius="0.16999999999999998" length="0.008"/></geometry><material name="platform"/></visual>
  </link>
  <joint name="platform_C1" type="fixed">
    <parent link="platform"/>
    <child link="platform_C1"/>
    <origin xyz="9.18485099361e-18 0.15 0" rpy="0 0 0"/>
  </joint>
  <link name="platform_C1"/>
  <joint name="platform_C2" type="fixed">
    <parent link="platform"/>
    <child link="platform_C2"/>
    <origin xyz="-0.129903810568 -0.075 0" rpy="0 0 0"/>
  </joint>
  <link name="platform_C2"/>
  <joint name="platform_C3" type="fixed">
    <parent link="platform"/>
    <child link="platform_C3"/>
    <origin xyz="0.129903810568 -0.075 0" rpy="0 0 0"/>
  </joint>
  <link name="platform_C3"/>
  <pkm:closure name="leg1_R3" type="revolute" frame1="leg1_tip" frame2="platform_C1" axis="0 0 1"/>
  <pkm:closure name="leg2_R3" type="revolute" frame1="leg2_tip" frame2="platform_C2" axis="0 0 1"/>
  <pkm:closure name="leg3_R3" type="revolute" frame1="leg3_tip" frame2="platform_C3" axis="0 0 1"/>
  <pkm:actuated joint="leg1_R1"/>
  <pkm:actuated joint="leg2_R1"/>
  <pkm:actuated joint="leg3_R1"/>
  <pkm:platform link="platform"/>
  <pkm:task coordinates="x y yaw" orientation="rpy"/>
  <pkm:jacobian method="eq12" motion="2T1R"/>
</robot>
