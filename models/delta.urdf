<?xml version="1.0"?>
<!-- Spatial Delta (Clavel): 3 actuated shoulder revolutes arm{i}_R, parallelogram forearms of two S-S rods each, translating platform. Dimensions: shoulder circle R_b = 200 mm (base plane z = 0), limbs at 0, 120, 240 deg, shoulder axes tangent; upper arm L_a = 250 mm; rods L_b = 550 mm; parallelogram width w = 80 mm; platform rod-pair midpoints at R_p = 50 mm. Reference pose O' = (0, 0, -450 mm), arms 14.81 deg below the horizontal (elbows out). Task workspace: cylinder radius 150 mm, z = -550..-350 mm. Elbow spherical joints as three revolutes (axes: shoulder direction, normal, rod); the rod spins are idle. Units: m, rad. -->
<robot name="delta" xmlns:pkm="urn:pkm-dhj:1">
  <material name="base"><color rgba="0.35 0.35 0.4 1"/></material>
  <material name="leg"><color rgba="0.75 0.75 0.78 1"/></material>
  <material name="rod"><color rgba="0.9 0.6 0.2 1"/></material>
  <material name="joint"><color rgba="0.2 0.2 0.25 1"/></material>
  <material name="platform"><color rgba="0.25 0.45 0.8 0.9"/></material>
  <material name="passive"><color rgba="0.3 0.7 0.4 1"/></material>
  <link name="base">
    <visual><origin xyz="0 0 0" rpy="0 0 0"/><geometry><cylinder radius="0.25" length="0.01"/></geometry><material name="base"/></visual>
  </link>
  <joint name="arm1_R" type="revolute">
    <parent link="base"/>
    <child link="arm1"/>
    <origin xyz="0.2 0 0" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-1.57079632679" upper="1.57079632679" effort="1000" velocity="1"/>
  </joint>
  <link name="arm1">
    <visual><origin xyz="0 0 0" rpy="0 0 0"/><geometry><sphere radius="0.02"/></geometry><material name="joint"/></visual>
    <visual><origin xyz="0.120848003785 0 -0.0319493345951" rpy="3.14159265359 1.31233356538 3.14159265359"/><geometry><cylinder radius="0.014" length="0.25"/></geometry><material name="leg"/></visual>
    <visual><origin xyz="0.241696007571 0 -0.0638986691903" rpy="-1.57079632679 -0 0"/><geometry><cylinder radius="0.008" length="0.08"/></geometry><material name="leg"/></visual>
  </link>
  <joint name="rod11_S1" type="revolute">
    <parent link="arm1"/>
    <child link="rod11_s1"/>
    <origin xyz="0.241696007571 0.04 -0.0638986691903" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-1.57079632679" upper="1.57079632679" effort="1000" velocity="1"/>
  </joint>
  <link name="rod11_s1">
    <visual><origin xyz="0 0 0" rpy="0 0 0"/><geometry><sphere radius="0.011"/></geometry><material name="joint"/></visual>
  </link>
  <joint name="rod11_S2" type="revolute">
    <parent link="rod11_s1"/>
    <child link="rod11_s2"/>
    <origin xyz="0 0 0" rpy="0 0 0"/>
    <axis xyz="0.702002419654 0 -0.71217455922"/>
    <limit lower="-1.57079632679" upper="1.57079632679" effort="1000" velocity="1"/>
  </joint>
  <link name="rod11_s2"/>
  <joint name="rod11_S3" type="revolute">
    <parent link="rod11_s2"/>
    <child link="rod11"/>
    <origin xyz="0 0 0" rpy="0 0 0"/>
    <axis xyz="-0.71217455922 0 -0.702002419654"/>
    <limit lower="-3.14159265359" upper="3.14159265359" effort="1000" velocity="1"/>
  </joint>
  <link name="rod11">
    <visual><origin xyz="-0.195848003785 0 -0.193050665405" rpy="3.14159265359 -0.792591014286 3.14159265359"/><geometry><cylinder radius="0.005" length="0.55"/></geometry><material name="rod"/></visual>
  </link>
  <joint name="rod11_tip" type="fixed">
    <parent link="rod11"/>
    <child link="rod11_tip"/>
    <origin xyz="-0.391696007571 0 -0.38610133081" rpy="0 0 0"/>
  </joint>
  <link name="rod11_tip">
    <visual><origin xyz="0 0 0" rpy="0 0 0"/><geometry><sphere radius="0.01"/></geometry><material name="joint"/></visual>
  </link>
  <joint name="rod12_S1" type="revolute">
    <parent link="arm1"/>
    <child link="rod12_s1"/>
    <origin xyz="0.241696007571 -0.04 -0.0638986691903" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-1.57079632679" upper="1.57079632679" effort="1000" velocity="1"/>
  </joint>
  <link name="rod12_s1">
    <visual><origin xyz="0 0 0" rpy="0 0 0"/><geometry><sphere radius="0.011"/></geometry><material name="joint"/></visual>
  </link>
  <joint name="rod12_S2" type="revolute">
    <parent link="rod12_s1"/>
    <child link="rod12_s2"/>
    <origin xyz="0 0 0" rpy="0 0 0"/>
    <axis xyz="0.702002419654 0 -0.71217455922"/>
    <limit lower="-1.57079632679" upper="1.57079632679" effort="1000" velocity="1"/>
  </joint>
  <link name="rod12_s2"/>
  <joint name="rod12_S3" type="revolute">
    <parent link="rod12_s2"/>
    <child link="rod12"/>
    <origin xyz="0 0 0" rpy="0 0 0"/>
    <axis xyz="-0.71217455922 0 -0.702002419654"/>
    <limit lower="-3.14159265359" upper="3.14159265359" effort="1000" velocity="1"/>
  </joint>
  <link name="rod12">
    <visual><origin xyz="-0.195848003785 0 -0.193050665405" rpy="3.14159265359 -0.792591014286 3.14159265359"/><geometry><cylinder radius="0.005" length="0.55"/></geometry><material name="rod"/></visual>
  </link>
  <joint name="rod12_tip" type="fixed">
    <parent link="rod12"/>
    <child link="rod12_tip"/>
    <origin xyz="-0.391696007571 0 -0.38610133081" rpy="0 0 0"/>
  </joint>
  <link name="rod12_tip">
    <visual><origin xyz="0 0 0" rpy="0 0 0"/><geometry><sphere radius="0.01"/></geometry><material name="joint"/></visual>
  </link>
  <joint name="arm2_R" type="revolute">
    <parent link="base"/>
    <child link="arm2"/>
    <origin xyz="-0.1 0.173205080757 0" rpy="0 0 0"/>
    <axis xyz="-0.866025403784 -0.5 0"/>
    <limit lower="-1.57079632679" upper="1.57079632679" effort="1000" velocity="1"/>
  </joint>
  <link name="arm2">
    <visual><origin xyz="0 0 0" rpy="0 0 0"/><geometry><sphere radius="0.02"/></geometry><material name="joint"/></visual>
    <visual><origin xyz="-0.0604240018927 0.104657441275 -0.0319493345951" rpy="-1.86708581631 -0.504525385259 0.670109057485"/><geometry><cylinder radius="0.014" length="0.25"/></geometry><material name="leg"/></visual>
    <visual><origin xyz="-0.120848003785 0.20931488255 -0.0638986691903" rpy="1.57079632679 -1.0471975512 -1.0471975512"/><geometry><cylinder radius="0.008" length="0.08"/></geometry><material name="leg"/></visual>
  </link>
  <joint name="rod21_S1" type="revolute">
    <parent link="arm2"/>
    <child link="rod21_s1"/>
    <origin xyz="-0.155489019937 0.18931488255 -0.0638986691903" rpy="0 0 0"/>
    <axis xyz="-0.866025403784 -0.5 0"/>
    <limit lower="-1.57079632679" upper="1.57079632679" effort="1000" velocity="1"/>
  </joint>
  <link name="rod21_s1">
    <visual><origin xyz="0 0 0" rpy="0 0 0"/><geometry><sphere radius="0.011"/></geometry><material name="joint"/></visual>
  </link>
  <joint name="rod21_S2" type="revolute">
    <parent link="rod21_s1"/>
    <child link="rod21_s2"/>
    <origin xyz="0 0 0" rpy="0 0 0"/>
    <axis xyz="-0.351001209827 0.607951928939 -0.71217455922"/>
    <limit lower="-1.57079632679" upper="1.57079632679" effort="1000" velocity="1"/>
  </joint>
  <link name="rod21_s2"/>
  <joint name="rod21_S3" type="revolute">
    <parent link="rod21_s2"/>
    <child link="rod21"/>
    <origin xyz="0 0 0" rpy="0 0 0"/>
    <axis xyz="0.35608727961 -0.616761260213 -0.702002419654"/>
    <limit lower="-3.14159265359" upper="3.14159265359" effort="1000" velocity="1"/>
  </joint>
  <link name="rod21">
    <visual><origin xyz="0.097924001893 -0.169609346559 -0.193050665405" rpy="2.42074187342 0.364077356669 0.908666856185"/><geometry><cylinder radius="0.005" length="0.550000000001"/></geometry><material name="rod"/></visual>
  </link>
  <joint name="rod21_tip" type="fixed">
    <parent link="rod21"/>
    <child link="rod21_tip"/>
    <origin xyz="0.195848003786 -0.339218693118 -0.38610133081" rpy="0 0 0"/>
  </joint>
  <link name="rod21_tip">
    <visual><origin xyz="0 0 0" rpy="0 0 0"/><geometry><sphere radius="0.01"/></geometry><material name="joint"/></visual>
  </link>
  <joint name="rod22_S1" type="revolute">
    <parent link="arm2"/>
    <child link="rod22_s1"/>
    <origin xyz="-0.0862069876341 0.22931488255 -0.0638986691903" rpy="0 0 0"/>
    <axis xyz="-0.866025403784 -0.5 0"/>
    <limit lower="-1.57079632679" upper="1.57079632679" effort="1000" velocity="1"/>
  </joint>
  <link name="rod22_s1">
    <visual><origin xyz="0 0 0" rpy="0 0 0"/><geometry><sphere radius="0.011"/></geometry><material name="joint"/></visual>
  </link>
  <joint name="rod22_S2" type="revolute">
    <parent link="rod22_s1"/>
    <child link="rod22_s2"/>
    <origin xyz="0 0 0" rpy="0 0 0"/>
    <axis xyz="-0.351001209827 0.607951928939 -0.71217455922"/>
    <limit lower="-1.57079632679" upper="1.57079632679" effort="1000" velocity="1"/>
  </joint>
  <link name="rod22_s2"/>
  <joint name="rod22_S3" type="revolute">
    <parent link="rod22_s2"/>
    <child link="rod22"/>
    <origin xyz="0 0 0" rpy="0 0 0"/>
    <axis xyz="0.35608727961 -0.616761260213 -0.702002419654"/>
    <limit lower="-3.14159265359" upper="3.14159265359" effort="1000" velocity="1"/>
  </joint>
  <link name="rod22">
    <visual><origin xyz="0.0979240018925 -0.169609346559 -0.193050665405" rpy="2.42074187342 0.364077356667 0.908666856181"/><geometry><cylinder radius="0.005" length="0.55"/></geometry><material name="rod"/></visual>
  </link>
  <joint name="rod22_tip" type="fixed">
    <parent link="rod22"/>
    <child link="rod22_tip"/>
    <origin xyz="0.195848003785 -0.339218693118 -0.38610133081" rpy="0 0 0"/>
  </joint>
  <link name="rod22_tip">
    <visual><origin xyz="0 0 0" rpy="0 0 0"/><geometry><sphere radius="0.01"/></geometry><material name="joint"/></visual>
  </link>
  <joint name="arm3_R" type="revolute">
    <parent link="base"/>
    <child link="arm3"/>
    <origin xyz="-0.1 -0.173205080757 0" rpy="0 0 0"/>
    <axis xyz="0.866025403784 -0.5 0"/>
    <limit lower="-1.57079632679" upper="1.57079632679" effort="1000" velocity="1"/>
  </joint>
  <link name="arm3">
    <visual><origin xyz="0 0 0" rpy="0 0 0"/><geometry><sphere radius="0.02"/></geometry><material name="joint"/></visual>
    <visual><origin xyz="-0.0604240018927 -0.104657441275 -0.0319493345951" rpy="1.86708581631 -0.504525385259 -0.670109057485"/><geometry><cylinder radius="0.014" length="0.25"/></geometry><material name="leg"/></visual>
    <visual><origin xyz="-0.120848003785 -0.20931488255 -0.0638986691903" rpy="1.57079632679 1.0471975512 1.0471975512"/><geometry><cylinder radius="0.008" length="0.08"/></geometry><material name="leg"/></visual>
  </link>
  <joint name="rod31_S1" type="revolute">
    <parent link="arm3"/>
    <child link="rod31_s1"/>
    <origin xyz="-0.0862069876341 -0.22931488255 -0.0638986691903" rpy="0 0 0"/>
    <axis xyz="0.866025403784 -0.5 0"/>
    <limit lower="-1.57079632679" upper="1.57079632679" effort="1000" velocity="1"/>
  </joint>
  <link name="rod31_s1">
    <visual><origin xyz="0 0 0" rpy="0 0 0"/><geometry><sphere radius="0.011"/></geometry><material name="joint"/></visual>
  </link>
  <joint name="rod31_S2" type="revolute">
    <parent link="rod31_s1"/>
    <child link="rod31_s2"/>
    <origin xyz="0 0 0" rpy="0 0 0"/>
    <axis xyz="-0.351001209827 -0.607951928939 -0.71217455922"/>
    <limit lower="-1.57079632679" upper="1.57079632679" effort="1000" velocity="1"/>
  </joint>
  <link name="rod31_s2"/>
  <joint name="rod31_S3" type="revolute">
    <parent link="rod31_s2"/>
    <child link="rod31"/>
    <origin xyz="0 0 0" rpy="0 0 0"/>
    <axis xyz="0.35608727961 0.616761260213 -0.702002419654"/>
    <limit lower="-3.14159265359" upper="3.14159265359" effort="1000" velocity="1"/>
  </joint>
  <link name="rod31">
    <visual><origin xyz="0.0979240018925 0.169609346559 -0.193050665405" rpy="-2.42074187342 0.364077356667 -0.908666856181"/><geometry><cylinder radius="0.005" length="0.55"/></geometry><material name="rod"/></visual>
  </link>
  <joint name="rod31_tip" type="fixed">
    <parent link="rod31"/>
    <child link="rod31_tip"/>
    <origin xyz="0.195848003785 0.339218693118 -0.38610133081" rpy="0 0 0"/>
  </joint>
  <link name="rod31_tip">
    <visual><origin xyz="0 0 0" rpy="0 0 0"/><geometry><sphere radius="0.01"/></geometry><material name="joint"/></visual>
  </link>
  <joint name="rod32_S1" type="revolute">
    <parent link="arm3"/>
    <child link="rod32_s1"/>
    <origin xyz="-0.155489019937 -0.18931488255 -0.0638986691903" rpy="0 0 0"/>
    <axis xyz="0.866025403784 -0.5 0"/>
    <limit lower="-1.57079632679" upper="1.57079632679" effort="1000" velocity="1"/>
  </joint>
  <link name="rod32_s1">
    <visual><origin xyz="0 0 0" rpy="0 0 0"/><geometry><sphere radius="0.011"/></geometry><material name="joint"/></visual>
  </link>
  <joint name="rod32_S2" type="revolute">
    <parent link="rod32_s1"/>
    <child link="rod32_s2"/>
    <origin xyz="0 0 0" rpy="0 0 0"/>
    <axis xyz="-0.351001209827 -0.607951928939 -0.71217455922"/>
    <limit lower="-1.57079632679" upper="1.57079632679" effort="1000" velocity="1"/>
  </joint>
  <link name="rod32_s2"/>
  <joint name="rod32_S3" type="revolute">
    <parent link="rod32_s2"/>
    <child link="rod32"/>
    <origin xyz="0 0 0" rpy="0 0 0"/>
    <axis xyz="0.35608727961 0.616761260213 -0.702002419654"/>
    <limit lower="-3.14159265359" upper="3.14159265359" effort="1000" velocity="1"/>
  </joint>
  <link name="rod32">
    <visual><origin xyz="0.097924001893 0.169609346559 -0.193050665405" rpy="-2.42074187342 0.364077356669 -0.908666856185"/><geometry><cylinder radius="0.005" length="0.550000000001"/></geometry><material name="rod"/></visual>
  </link>
  <joint name="rod32_tip" type="fixed">
    <parent link="rod32"/>
    <child link="rod32_tip"/>
    <origin xyz="0.195848003786 0.339218693118 -0.38610133081" rpy="0 0 0"/>
  </joint>
  <link name="rod32_tip">
    <visual><origin xyz="0 0 0" rpy="0 0 0"/><geometry><sphere radius="0.01"/></geometry><material name="joint"/></visual>
  </link>
  <joint name="platform_joint" type="floating">
    <parent link="base"/>
    <child link="platform"/>
    <origin xyz="0 0 -0.45" rpy="0 0 0"/>
  </joint>
  <link name="platform">
    <visual><origin xyz="0 0 0" rpy="0 0 0"/><geometry><cylinder radius="0.085" length="0.01"/></geometry><material name="platform"/></visual>
  </link>
  <joint name="platform_P11" type="fixed">
    <parent link="platform"/>
    <child link="platform_P11"/>
    <origin xyz="0.05 0.04 0" rpy="0 0 0"/>
  </joint>
  <link name="platform_P11"/>
  <joint name="platform_P12" type="fixed">
    <parent link="platform"/>
    <child link="platform_P12"/>
    <origin xyz="0.05 -0.04 0" rpy="0 0 0"/>
  </joint>
  <link name="platform_P12"/>
  <joint name="platform_P21" type="fixed">
    <parent link="platform"/>
    <child link="platform_P21"/>
    <origin xyz="-0.0596410161514 0.0233012701892 0" rpy="0 0 0"/>
  </joint>
  <link name="platform_P21"/>
  <joint name="platform_P22" type="fixed">
    <parent link="platform"/>
    <child link="platform_P22"/>
    <origin xyz="0.00964101615138 0.0633012701892 0" rpy="0 0 0"/>
  </joint>
  <link name="platform_P22"/>
  <joint name="platform_P31" type="fixed">
    <parent link="platform"/>
    <child link="platform_P31"/>
    <origin xyz="0.00964101615138 -0.0633012701892 0" rpy="0 0 0"/>
  </joint>
  <link name="platform_P31"/>
  <joint name="platform_P32" type="fixed">
    <parent link="platform"/>
    <child link="platform_P32"/>
    <origin xyz="-0.0596410161514 -0.0233012701892 0" rpy="0 0 0"/>
  </joint>
  <link name="platform_P32"/>
  <pkm:closure name="rod11_S" type="spherical" frame1="rod11_tip" frame2="platform_P11"/>
  <pkm:closure name="rod12_S" type="spherical" frame1="rod12_tip" frame2="platform_P12"/>
  <pkm:closure name="rod21_S" type="spherical" frame1="rod21_tip" frame2="platform_P21"/>
  <pkm:closure name="rod22_S" type="spherical" frame1="rod22_tip" frame2="platform_P22"/>
  <pkm:closure name="rod31_S" type="spherical" frame1="rod31_tip" frame2="platform_P31"/>
  <pkm:closure name="rod32_S" type="spherical" frame1="rod32_tip" frame2="platform_P32"/>
  <pkm:actuated joint="arm1_R"/>
  <pkm:actuated joint="arm2_R"/>
  <pkm:actuated joint="arm3_R"/>
  <pkm:platform link="platform"/>
  <pkm:task coordinates="x y z" orientation="rpy"/>
  <pkm:jacobian method="eq12" motion="3T"/>
</robot>
