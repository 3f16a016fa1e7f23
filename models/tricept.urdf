<?xml version="1.0"?>
<!-- 3-UPS&UP parallel mechanism, the Tricept module (Liu, Huang, Chetwynd 2011, sec. IV.B). Dimensions reconstruct the lost Table III (METHOD.md sec. 6): platform joint circle a = 225 mm, base joint circle b = 500 mm; reference pose O' = (0, 0, 1100 mm); task workspace: cylinder of radius 500 mm, z = 1000..1200 mm. Units: m, rad. -->
<robot name="tricept" xmlns:pkm="urn:pkm-dhj:1">
  <material name="base"><color rgba="0.35 0.35 0.4 1"/></material>
  <material name="leg"><color rgba="0.75 0.75 0.78 1"/></material>
  <material name="rod"><color rgba="0.9 0.6 0.2 1"/></material>
  <material name="joint"><color rgba="0.2 0.2 0.25 1"/></material>
  <material name="platform"><color rgba="0.25 0.45 0.8 0.9"/></material>
  <material name="passive"><color rgba="0.3 0.7 0.4 1"/></material>
  <link name="base">
    <visual><origin xyz="0 0 0" rpy="0 0 0"/><geometry><cylinder radius="0.54" length="0.012"/></geometry><material name="base"/></visual>
  </link>
  <joint name="leg1_U1" type="revolute">
    <parent link="base"/>
    <child link="leg1_cross"/>
    <origin xyz="0.433012701892 -0.25 0" rpy="0 0 0"/>
    <axis xyz="0.5 0.866025403784 0"/>
    <limit lower="-1.57079632679" upper="1.57079632679" effort="1000" velocity="1"/>
  </joint>
  <link name="leg1_cross">
    <visual><origin xyz="0 0 0" rpy="0 0 0"/><geometry><sphere radius="0.03"/></geometry><material name="joint"/></visual>
  </link>
  <joint name="leg1_U2" type="revolute">
    <parent link="leg1_cross"/>
    <child link="leg1_cylinder"/>
    <origin xyz="0 0 0" rpy="0 0 0"/>
    <axis xyz="-0.840168050417 0.485071250073 -0.242535625036"/>
    <limit lower="-1.57079632679" upper="1.57079632679" effort="1000" velocity="1"/>
  </joint>
  <link name="leg1_cylinder">
    <visual><origin xyz="-0.0654931711612 0.0378125 0.3025" rpy="-0.124354994547 -0.21161793075 0.0132240508612"/><geometry><cylinder radius="0.028" length="0.623619725875"/></geometry><material name="leg"/></visual>
  </link>
  <joint name="leg1_P" type="prismatic">
    <parent link="leg1_cylinder"/>
    <child link="leg1_rod"/>
    <origin xyz="0 0 0" rpy="0 0 0"/>
    <axis xyz="-0.210042012604 0.121267812518 0.970142500145"/>
    <limit lower="-0.5" upper="0.5" effort="1000" velocity="1"/>
  </joint>
  <link name="leg1_rod">
    <visual><origin xyz="-0.166709890229 0.09625 0.77" rpy="-0.124354994547 -0.21161793075 0.0132240508612"/><geometry><cylinder radius="0.018" length="0.680312428227"/></geometry><material name="rod"/></visual>
  </link>
  <joint name="leg1_tip" type="fixed">
    <parent link="leg1_rod"/>
    <child link="leg1_tip"/>
    <origin xyz="-0.238156986041 0.1375 1.1" rpy="0 0 0"/>
  </joint>
  <link name="leg1_tip">
    <visual><origin xyz="0 0 0" rpy="0 0 0"/><geometry><sphere radius="0.03"/></geometry><material name="joint"/></visual>
  </link>
  <joint name="leg2_U1" type="revolute">
    <parent link="base"/>
    <child link="leg2_cross"/>
    <origin xyz="-0.433012701892 -0.25 0" rpy="0 0 0"/>
    <axis xyz="0.5 -0.866025403784 0"/>
    <limit lower="-1.57079632679" upper="1.57079632679" effort="1000" velocity="1"/>
  </joint>
  <link name="leg2_cross">
    <visual><origin xyz="0 0 0" rpy="0 0 0"/><geometry><sphere radius="0.03"/></geometry><material name="joint"/></visual>
  </link>
  <joint name="leg2_U2" type="revolute">
    <parent link="leg2_cross"/>
    <child link="leg2_cylinder"/>
    <origin xyz="0 0 0" rpy="0 0 0"/>
    <axis xyz="0.840168050417 0.485071250073 -0.242535625036"/>
    <limit lower="-1.57079632679" upper="1.57079632679" effort="1000" velocity="1"/>
  </joint>
  <link name="leg2_cylinder">
    <visual><origin xyz="0.0654931711612 0.0378125 0.3025" rpy="-0.124354994547 0.21161793075 -0.0132240508612"/><geometry><cylinder radius="0.028" length="0.623619725875"/></geometry><material name="leg"/></visual>
  </link>
  <joint name="leg2_P" type="prismatic">
    <parent link="leg2_cylinder"/>
    <child link="leg2_rod"/>
    <origin xyz="0 0 0" rpy="0 0 0"/>
    <axis xyz="0.210042012604 0.121267812518 0.970142500145"/>
    <limit lower="-0.5" upper="0.5" effort="1000" velocity="1"/>
  </joint>
  <link name="leg2_rod">
    <visual><origin xyz="0.166709890229 0.09625 0.77" rpy="-0.124354994547 0.21161793075 -0.0132240508612"/><geometry><cylinder radius="0.018" length="0.680312428227"/></geometry><material name="rod"/></visual>
  </link>
  <joint name="leg2_tip" type="fixed">
    <parent link="leg2_rod"/>
    <child link="leg2_tip"/>
    <origin xyz="0.238156986041 0.1375 1.1" rpy="0 0 0"/>
  </joint>
  <link name="leg2_tip">
    <visual><origin xyz="0 0 0" rpy="0 0 0"/><geometry><sphere radius="0.03"/></geometry><material name="joint"/></visual>
  </link>
  <joint name="leg3_U1" type="revolute">
    <parent link="base"/>
    <child link="leg3_cross"/>
    <origin xyz="3.06161699787e-17 0.5 0" rpy="0 0 0"/>
    <axis xyz="-1 6.12323399574e-17 0"/>
    <limit lower="-1.57079632679" upper="1.57079632679" effort="1000" velocity="1"/>
  </joint>
  <link name="leg3_cross">
    <visual><origin xyz="0 0 0" rpy="0 0 0"/><geometry><sphere radius="0.03"/></geometry><material name="joint"/></visual>
  </link>
  <joint name="leg3_U2" type="revolute">
    <parent link="leg3_cross"/>
    <child link="leg3_cylinder"/>
    <origin xyz="0 0 0" rpy="0 0 0"/>
    <axis xyz="-5.9404095376e-17 -0.970142500145 -0.242535625036"/>
    <limit lower="-1.57079632679" upper="1.57079632679" effort="1000" velocity="1"/>
  </joint>
  <link name="leg3_cylinder">
    <visual><origin xyz="-4.63069570928e-18 -0.075625 0.3025" rpy="0.244978663127 -1.4851023844e-17 -1.82824458138e-18"/><geometry><cylinder radius="0.028" length="0.623619725875"/></geometry><material name="leg"/></visual>
  </link>
  <joint name="leg3_P" type="prismatic">
    <parent link="leg3_cylinder"/>
    <child link="leg3_rod"/>
    <origin xyz="0 0 0" rpy="0 0 0"/>
    <axis xyz="-1.4851023844e-17 -0.242535625036 0.970142500145"/>
    <limit lower="-0.5" upper="0.5" effort="1000" velocity="1"/>
  </joint>
  <link name="leg3_rod">
    <visual><origin xyz="-1.17872254418e-17 -0.1925 0.77" rpy="0.244978663127 -1.4851023844e-17 -1.82824458138e-18"/><geometry><cylinder radius="0.018" length="0.680312428227"/></geometry><material name="rod"/></visual>
  </link>
  <joint name="leg3_tip" type="fixed">
    <parent link="leg3_rod"/>
    <child link="leg3_tip"/>
    <origin xyz="-1.68388934883e-17 -0.275 1.1" rpy="0 0 0"/>
  </joint>
  <link name="leg3_tip">
    <visual><origin xyz="0 0 0" rpy="0 0 0"/><geometry><sphere radius="0.03"/></geometry><material name="joint"/></visual>
  </link>
  <joint name="center_U1" type="revolute">
    <parent link="base"/>
    <child link="center_cross"/>
    <origin xyz="0 0 0" rpy="0 0 0"/>
    <axis xyz="1 0 0"/>
    <limit lower="-1.57079632679" upper="1.57079632679" effort="1000" velocity="1"/>
  </joint>
  <link name="center_cross">
    <visual><origin xyz="0 0 0" rpy="0 0 0"/><geometry><sphere radius="0.04"/></geometry><material name="joint"/></visual>
  </link>
  <joint name="center_U2" type="revolute">
    <parent link="center_cross"/>
    <child link="center_tube"/>
    <origin xyz="0 0 0" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-1.57079632679" upper="1.57079632679" effort="1000" velocity="1"/>
  </joint>
  <link name="center_tube">
    <visual><origin xyz="0 0 0.275" rpy="0 -0 0"/><geometry><cylinder radius="0.04" length="0.55"/></geometry><material name="passive"/></visual>
  </link>
  <joint name="center_P" type="prismatic">
    <parent link="center_tube"/>
    <child link="center_rod"/>
    <origin xyz="0 0 0" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-0.6" upper="0.6" effort="1000" velocity="1"/>
  </joint>
  <link name="center_rod">
    <visual><origin xyz="0 0 0.7425" rpy="0 -0 0"/><geometry><cylinder radius="0.025" length="0.715"/></geometry><material name="passive"/></visual>
  </link>
  <joint name="center_tip" type="fixed">
    <parent link="center_rod"/>
    <child link="center_tip"/>
    <origin xyz="0 0 1.1" rpy="0 0 0"/>
  </joint>
  <link name="center_tip"/>
  <joint name="platform_joint" type="floating">
    <parent link="base"/>
    <child link="platform"/>
    <origin xyz="0 0 1.1" rpy="0 0 0"/>
  </joint>
  <link name="platform">
    <visual><origin xyz="0 0 0" rpy="0 0 0"/><geometry><cylinder radius="0.255" length="0.015"/></geometry><material name="platform"/></visual>
  </link>
  <joint name="platform_A1" type="fixed">
    <parent link="platform"/>
    <child link="platform_A1"/>
    <origin xyz="0.194855715851 -0.1125 0" rpy="0 0 0"/>
  </joint>
  <link name="platform_A1"/>
  <joint name="platform_A2" type="fixed">
    <parent link="platform"/>
    <child link="platform_A2"/>
    <origin xyz="-0.194855715851 -0.1125 0" rpy="0 0 0"/>
  </joint>
  <link name="platform_A2"/>
  <joint name="platform_A3" type="fixed">
    <parent link="platform"/>
    <child link="platform_A3"/>
    <origin xyz="1.37772764904e-17 0.225 0" rpy="0 0 0"/>
  </joint>
  <link name="platform_A3"/>
  <pkm:closure name="leg1_S" type="spherical" frame1="leg1_tip" frame2="platform_A1"/>
  <pkm:closure name="leg2_S" type="spherical" frame1="leg2_tip" frame2="platform_A2"/>
  <pkm:closure name="leg3_S" type="spherical" frame1="leg3_tip" frame2="platform_A3"/>
  <pkm:closure name="center_sleeve" type="fixed" frame1="center_tip" frame2="platform"/>
  <pkm:actuated joint="leg1_P"/>
  <pkm:actuated joint="leg2_P"/>
  <pkm:actuated joint="leg3_P"/>
  <pkm:platform link="platform"/>
  <pkm:task coordinates="x y z" orientation="rpy"/>
  <pkm:jacobian method="eq14" independent="translation"/>
</robot>
