<?xml version="1.0"?>
<!-- 3-PRS parallel mechanism (1T2R): vertical actuated rails leg{i}_P on a circle b = 300 mm, revolute leg{i}_R tangent to that circle on each slider, links L = 300 mm to the platform S joints on a circle a = 150 mm; limb angles 11 pi/6 - (i-1) 2 pi/3. Reference pose O' = (0, 0, 500 mm), theta = psi = 0 (sliders at z = 240.19 mm). Task workspace: z = 450..550 mm, theta = 0..25 deg, psi = 0..360 deg. Units: m, rad. -->
<robot name="3prs" xmlns:pkm="urn:pkm-dhj:1">
  <material name="base"><color rgba="0.35 0.35 0.4 1"/></material>
  <material name="leg"><color rgba="0.75 0.75 0.78 1"/></material>
  <material name="rod"><color rgba="0.9 0.6 0.2 1"/></material>
  <material name="joint"><color rgba="0.2 0.2 0.25 1"/></material>
  <material name="platform"><color rgba="0.25 0.45 0.8 0.9"/></material>
  <material name="passive"><color rgba="0.3 0.7 0.4 1"/></material>
  <link name="base">
    <visual><origin xyz="0 0 0" rpy="0 0 0"/><geometry><cylinder radius="0.33999999999999997" length="0.01"/></geometry><material name="base"/></visual>
    <visual><origin xyz="0.259807621135 -0.15 0.245096189432" rpy="0 -0 0"/><geometry><cylinder radius="0.01" length="0.490192378865"/></geometry><material name="base"/></visual>
    <visual><origin xyz="-0.259807621135 -0.15 0.245096189432" rpy="0 -0 0"/><geometry><cylinder radius="0.01" length="0.490192378865"/></geometry><material name="base"/></visual>
    <visual><origin xyz="1.83697019872e-17 0.3 0.245096189432" rpy="0 -0 0"/><geometry><cylinder radius="0.01" length="0.490192378865"/></geometry><material name="base"/></visual>
  </link>
  <joint name="leg1_P" type="prismatic">
    <parent link="base"/>
    <child link="leg1_slider"/>
    <origin xyz="0.259807621135 -0.15 0.240192378865" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-0.2" upper="0.2" effort="1000" velocity="1"/>
  </joint>
  <link name="leg1_slider">
    <visual><origin xyz="0 0 0" rpy="0 0 0"/><geometry><sphere radius="0.02"/></geometry><material name="joint"/></visual>
  </link>
  <joint name="leg1_R" type="revolute">
    <parent link="leg1_slider"/>
    <child link="leg1_link"/>
    <origin xyz="0 0 0" rpy="0 0 0"/>
    <axis xyz="0.5 0.866025403784 0"/>
    <limit lower="-1.57079632679" upper="1.57079632679" effort="1000" velocity="1"/>
  </joint>
  <link name="leg1_link">
    <visual><origin xyz="-0.0649519052835 0.0375 0.129903810567" rpy="-0.281034901503 -0.447832396927 0.0644038279491"/><geometry><cylinder radius="0.012" length="0.299999999999"/></geometry><material name="leg"/></visual>
  </link>
  <joint name="leg1_tip" type="fixed">
    <parent link="leg1_link"/>
    <child link="leg1_tip"/>
    <origin xyz="-0.129903810567 0.075 0.259807621135" rpy="0 0 0"/>
  </joint>
  <link name="leg1_tip">
    <visual><origin xyz="0 0 0" rpy="0 0 0"/><geometry><sphere radius="0.02"/></geometry><material name="joint"/></visual>
  </link>
  <joint name="leg2_P" type="prismatic">
    <parent link="base"/>
    <child link="leg2_slider"/>
    <origin xyz="-0.259807621135 -0.15 0.240192378865" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-0.2" upper="0.2" effort="1000" velocity="1"/>
  </joint>
  <link name="leg2_slider">
    <visual><origin xyz="0 0 0" rpy="0 0 0"/><geometry><sphere radius="0.02"/></geometry><material name="joint"/></visual>
  </link>
  <joint name="leg2_R" type="revolute">
    <parent link="leg2_slider"/>
    <child link="leg2_link"/>
    <origin xyz="0 0 0" rpy="0 0 0"/>
    <axis xyz="0.5 -0.866025403784 0"/>
    <limit lower="-1.57079632679" upper="1.57079632679" effort="1000" velocity="1"/>
  </joint>
  <link name="leg2_link">
    <visual><origin xyz="0.0649519052835 0.0375 0.129903810567" rpy="-0.281034901503 0.447832396927 -0.0644038279491"/><geometry><cylinder radius="0.012" length="0.299999999999"/></geometry><material name="leg"/></visual>
  </link>
  <joint name="leg2_tip" type="fixed">
    <parent link="leg2_link"/>
    <child link="leg2_tip"/>
    <origin xyz="0.129903810567 0.075 0.259807621135" rpy="0 0 0"/>
  </joint>
  <link name="leg2_tip">
    <visual><origin xyz="0 0 0" rpy="0 0 0"/><geometry><sphere radius="0.02"/></geometry><material name="joint"/></visual>
  </link>
  <joint name="leg3_P" type="prismatic">
    <parent link="base"/>
    <child link="leg3_slider"/>
    <origin xyz="1.83697019872e-17 0.3 0.240192378865" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-0.2" upper="0.2" effort="1000" velocity="1"/>
  </joint>
  <link name="leg3_slider">
    <visual><origin xyz="0 0 0" rpy="0 0 0"/><geometry><sphere radius="0.02"/></geometry><material name="joint"/></visual>
  </link>
  <joint name="leg3_R" type="revolute">
    <parent link="leg3_slider"/>
    <child link="leg3_link"/>
    <origin xyz="0 0 0" rpy="0 0 0"/>
    <axis xyz="-1 6.12323399574e-17 0"/>
    <limit lower="-1.57079632679" upper="1.57079632679" effort="1000" velocity="1"/>
  </joint>
  <link name="leg3_link">
    <visual><origin xyz="-4.5924254968e-18 -0.075 0.129903810567" rpy="0.523598775599 -3.06161699787e-17 -8.20357802113e-18"/><geometry><cylinder radius="0.012" length="0.3"/></geometry><material name="leg"/></visual>
  </link>
  <joint name="leg3_tip" type="fixed">
    <parent link="leg3_link"/>
    <child link="leg3_tip"/>
    <origin xyz="-9.18485099359e-18 -0.15 0.259807621135" rpy="0 0 0"/>
  </joint>
  <link name="leg3_tip">
    <visual><origin xyz="0 0 0" rpy="0 0 0"/><geometry><sphere radius="0.02"/></geometry><material name="joint"/></visual>
  </link>
  <joint name="platform_joint" type="floating">
    <parent link="base"/>
    <child link="platform"/>
    <origin xyz="0 0 0.5" rpy="0 0 0"/>
  </joint>
  <link name="platform">
    <visual><origin xyz="0 0 0" rpy="0 0 0"/><geometry><cylinder radius="0.16999999999999998" length="0.012"/></geometry><material name="platform"/></visual>
  </link>
  <joint name="platform_A1" type="fixed">
    <parent link="platform"/>
    <child link="platform_A1"/>
    <origin xyz="0.129903810568 -0.075 0" rpy="0 0 0"/>
  </joint>
  <link name="platform_A1"/>
  <joint name="platform_A2" type="fixed">
    <parent link="platform"/>
    <child link="platform_A2"/>
    <origin xyz="-0.129903810568 -0.075 0" rpy="0 0 0"/>
  </joint>
  <link name="platform_A2"/>
  <joint name="platform_A3" type="fixed">
    <parent link="platform"/>
    <child link="platform_A3"/>
    <origin xyz="9.18485099361e-18 0.15 0" rpy="0 0 0"/>
  </joint>
  <link name="platform_A3"/>
  <pkm:closure name="leg1_S" type="spherical" frame1="leg1_tip" frame2="platform_A1"/>
  <pkm:closure name="leg2_S" type="spherical" frame1="leg2_tip" frame2="platform_A2"/>
  <pkm:closure name="leg3_S" type="spherical" frame1="leg3_tip" frame2="platform_A3"/>
  <pkm:actuated joint="leg1_P"/>
  <pkm:actuated joint="leg2_P"/>
  <pkm:actuated joint="leg3_P"/>
  <pkm:platform link="platform"/>
  <pkm:task coordinates="z theta psi" orientation="zxz"/>
  <pkm:jacobian method="eq12" motion="1T2R"/>
</robot>
