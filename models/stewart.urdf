<?xml version="1.0"?>
<!-- 6-UPS Stewart-Gough platform (semi-regular hexagons). Dimensions: base U joints on a 500 mm circle in pairs at 0, 120, 240 deg -+ 15 deg; platform S joints on a 300 mm circle in pairs at 60, 180, 300 deg -+ 15 deg (leg 2k+1 at 120k - 45 deg, leg 2k+2 at 120k + 45 deg); reference pose O' = (0, 0, 600 mm), platform parallel to the base. Actuated prismatic legs leg{i}_P. Task workspace: x, y in a disc of radius 100 mm, z = 500..700 mm, |roll|, |pitch| <= 0.2 rad, |yaw| <= 0.3 rad. Units: m, rad. -->
<robot name="stewart" xmlns:pkm="urn:pkm-dhj:1">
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
    <origin xyz="0.482962913145 -0.129409522551 0" rpy="0 0 0"/>
    <axis xyz="0.292117223798 -0.956382521568 0"/>
    <limit lower="-1.57079632679" upper="1.57079632679" effort="1000" velocity="1"/>
  </joint>
  <link name="leg1_cross">
    <visual><origin xyz="0 0 0" rpy="0 0 0"/><geometry><sphere radius="0.025"/></geometry><material name="joint"/></visual>
  </link>
  <joint name="leg1_U2" type="revolute">
    <parent link="leg1_cross"/>
    <child link="leg1_cylinder"/>
    <origin xyz="0 0 0" rpy="0 0 0"/>
    <axis xyz="0.864891484732 0.264172225766 0.426820518219"/>
    <limit lower="-1.57079632679" upper="1.57079632679" effort="1000" velocity="1"/>
  </joint>
  <link name="leg1_cylinder">
    <visual><origin xyz="-0.074478491667 -0.0227486907464 0.165" rpy="0.13700711593 -0.420485471306 -0.0292805281351"/><geometry><cylinder radius="0.022" length="0.364908474287"/></geometry><material name="leg"/></visual>
  </link>
  <joint name="leg1_P" type="prismatic">
    <parent link="leg1_cylinder"/>
    <child link="leg1_rod"/>
    <origin xyz="0 0 0" rpy="0 0 0"/>
    <axis xyz="-0.408203683471 -0.124681624842 0.904336356245"/>
    <limit lower="-0.3" upper="0.3" effort="1000" velocity="1"/>
  </joint>
  <link name="leg1_rod">
    <visual><origin xyz="-0.189581615152 -0.0579057582635 0.42" rpy="0.13700711593 -0.420485471306 -0.0292805281351"/><geometry><cylinder radius="0.014" length="0.39808197195"/></geometry><material name="rod"/></visual>
  </link>
  <joint name="leg1_tip" type="fixed">
    <parent link="leg1_rod"/>
    <child link="leg1_tip"/>
    <origin xyz="-0.270830878789 -0.082722511805 0.6" rpy="0 0 0"/>
  </joint>
  <link name="leg1_tip">
    <visual><origin xyz="0 0 0" rpy="0 0 0"/><geometry><sphere radius="0.022"/></geometry><material name="joint"/></visual>
  </link>
  <joint name="leg2_U1" type="revolute">
    <parent link="base"/>
    <child link="leg2_cross"/>
    <origin xyz="0.482962913145 0.129409522551 0" rpy="0 0 0"/>
    <axis xyz="-0.292117223798 -0.956382521568 0"/>
    <limit lower="-1.57079632679" upper="1.57079632679" effort="1000" velocity="1"/>
  </joint>
  <link name="leg2_cross">
    <visual><origin xyz="0 0 0" rpy="0 0 0"/><geometry><sphere radius="0.025"/></geometry><material name="joint"/></visual>
  </link>
  <joint name="leg2_U2" type="revolute">
    <parent link="leg2_cross"/>
    <child link="leg2_cylinder"/>
    <origin xyz="0 0 0" rpy="0 0 0"/>
    <axis xyz="0.864891484732 -0.264172225766 0.426820518219"/>
    <limit lower="-1.57079632679" upper="1.57079632679" effort="1000" velocity="1"/>
  </joint>
  <link name="leg2_cylinder">
    <visual><origin xyz="-0.074478491667 0.0227486907464 0.165" rpy="-0.13700711593 -0.420485471306 0.0292805281351"/><geometry><cylinder radius="0.022" length="0.364908474287"/></geometry><material name="leg"/></visual>
  </link>
  <joint name="leg2_P" type="prismatic">
    <parent link="leg2_cylinder"/>
    <child link="leg2_rod"/>
    <origin xyz="0 0 0" rpy="0 0 0"/>
    <axis xyz="-0.408203683471 0.124681624842 0.904336356245"/>
    <limit lower="-0.3" upper="0.3" effort="1000" velocity="1"/>
  </joint>
  <link name="leg2_rod">
    <visual><origin xyz="-0.189581615152 0.0579057582635 0.42" rpy="-0.13700711593 -0.420485471306 0.0292805281351"/><geometry><cylinder radius="0.014" length="0.39808197195"/></geometry><material name="rod"/></visual>
  </link>
  <joint name="leg2_tip" type="fixed">
    <parent link="leg2_rod"/>
    <child link="leg2_tip"/>
    <origin xyz="-0.270830878789 0.082722511805 0.6" rpy="0 0 0"/>
  </joint>
  <link name="leg2_tip">
    <visual><origin xyz="0 0 0" rpy="0 0 0"/><geometry><sphere radius="0.022"/></geometry><material name="joint"/></visual>
  </link>
  <joint name="leg3_U1" type="revolute">
    <parent link="base"/>
    <child link="leg3_cross"/>
    <origin xyz="-0.129409522551 0.482962913145 0" rpy="0 0 0"/>
    <axis xyz="0.682192947516 0.731172197475 -0"/>
    <limit lower="-1.57079632679" upper="1.57079632679" effort="1000" velocity="1"/>
  </joint>
  <link name="leg3_cross">
    <visual><origin xyz="0 0 0" rpy="0 0 0"/><geometry><sphere radius="0.025"/></geometry><material name="joint"/></visual>
  </link>
  <joint name="leg3_U2" type="revolute">
    <parent link="leg3_cross"/>
    <child link="leg3_cylinder"/>
    <origin xyz="0 0 0" rpy="0 0 0"/>
    <axis xyz="-0.661225600852 0.616931884413 0.426820518218"/>
    <limit lower="-1.57079632679" upper="1.57079632679" effort="1000" velocity="1"/>
  </joint>
  <link name="leg3_cylinder">
    <visual><origin xyz="0.0569401899225 -0.053125920446 0.165" rpy="0.311493711411 0.317380851762 0.050246676732"/><geometry><cylinder radius="0.022" length="0.364908474287"/></geometry><material name="leg"/></visual>
  </link>
  <joint name="leg3_P" type="prismatic">
    <parent link="leg3_cylinder"/>
    <child link="leg3_rod"/>
    <origin xyz="0 0 0" rpy="0 0 0"/>
    <axis xyz="0.312079296233 -0.291173947384 0.904336356246"/>
    <limit lower="-0.3" upper="0.3" effort="1000" velocity="1"/>
  </joint>
  <link name="leg3_rod">
    <visual><origin xyz="0.144938665257 -0.135229615681 0.42" rpy="0.311493711411 0.317380851762 0.050246676732"/><geometry><cylinder radius="0.014" length="0.39808197195"/></geometry><material name="rod"/></visual>
  </link>
  <joint name="leg3_tip" type="fixed">
    <parent link="leg3_rod"/>
    <child link="leg3_tip"/>
    <origin xyz="0.207055236082 -0.193185165258 0.6" rpy="0 0 0"/>
  </joint>
  <link name="leg3_tip">
    <visual><origin xyz="0 0 0" rpy="0 0 0"/><geometry><sphere radius="0.022"/></geometry><material name="joint"/></visual>
  </link>
  <joint name="leg4_U1" type="revolute">
    <parent link="base"/>
    <child link="leg4_cross"/>
    <origin xyz="-0.353553390593 0.353553390593 0" rpy="0 0 0"/>
    <axis xyz="0.974310171312 0.225210324091 -0"/>
    <limit lower="-1.57079632679" upper="1.57079632679" effort="1000" velocity="1"/>
  </joint>
  <link name="leg4_cross">
    <visual><origin xyz="0 0 0" rpy="0 0 0"/><geometry><sphere radius="0.025"/></geometry><material name="joint"/></visual>
  </link>
  <joint name="leg4_U2" type="revolute">
    <parent link="leg4_cross"/>
    <child link="leg4_cylinder"/>
    <origin xyz="0 0 0" rpy="0 0 0"/>
    <axis xyz="-0.203665883878 0.881104110178 0.426820518218"/>
    <limit lower="-1.57079632679" upper="1.57079632679" effort="1000" velocity="1"/>
  </joint>
  <link name="leg4_cylinder">
    <visual><origin xyz="0.0175383017442 -0.0758746111921 0.165" rpy="0.431011734651 0.0962730360643 0.0210901851295"/><geometry><cylinder radius="0.022" length="0.364908474287"/></geometry><material name="leg"/></visual>
  </link>
  <joint name="leg4_P" type="prismatic">
    <parent link="leg4_cylinder"/>
    <child link="leg4_rod"/>
    <origin xyz="0 0 0" rpy="0 0 0"/>
    <axis xyz="0.0961243872366 -0.415855572225 0.904336356246"/>
    <limit lower="-0.3" upper="0.3" effort="1000" velocity="1"/>
  </joint>
  <link name="leg4_rod">
    <visual><origin xyz="0.0446429498942 -0.193135373943 0.42" rpy="0.431011734651 0.0962730360643 0.0210901851295"/><geometry><cylinder radius="0.014" length="0.398081971949"/></geometry><material name="rod"/></visual>
  </link>
  <joint name="leg4_tip" type="fixed">
    <parent link="leg4_rod"/>
    <child link="leg4_tip"/>
    <origin xyz="0.063775642706 -0.275907677062 0.6" rpy="0 0 0"/>
  </joint>
  <link name="leg4_tip">
    <visual><origin xyz="0 0 0" rpy="0 0 0"/><geometry><sphere radius="0.022"/></geometry><material name="joint"/></visual>
  </link>
  <joint name="leg5_U1" type="revolute">
    <parent link="base"/>
    <child link="leg5_cross"/>
    <origin xyz="-0.353553390593 -0.353553390593 0" rpy="0 0 0"/>
    <axis xyz="-0.974310171312 0.225210324091 0"/>
    <limit lower="-1.57079632679" upper="1.57079632679" effort="1000" velocity="1"/>
  </joint>
  <link name="leg5_cross">
    <visual><origin xyz="0 0 0" rpy="0 0 0"/><geometry><sphere radius="0.025"/></geometry><material name="joint"/></visual>
  </link>
  <joint name="leg5_U2" type="revolute">
    <parent link="leg5_cross"/>
    <child link="leg5_cylinder"/>
    <origin xyz="0 0 0" rpy="0 0 0"/>
    <axis xyz="-0.203665883878 -0.881104110178 0.426820518218"/>
    <limit lower="-1.57079632679" upper="1.57079632679" effort="1000" velocity="1"/>
  </joint>
  <link name="leg5_cylinder">
    <visual><origin xyz="0.0175383017442 0.0758746111921 0.165" rpy="-0.431011734651 0.0962730360643 -0.0210901851295"/><geometry><cylinder radius="0.022" length="0.364908474287"/></geometry><material name="leg"/></visual>
  </link>
  <joint name="leg5_P" type="prismatic">
    <parent link="leg5_cylinder"/>
    <child link="leg5_rod"/>
    <origin xyz="0 0 0" rpy="0 0 0"/>
    <axis xyz="0.0961243872366 0.415855572225 0.904336356246"/>
    <limit lower="-0.3" upper="0.3" effort="1000" velocity="1"/>
  </joint>
  <link name="leg5_rod">
    <visual><origin xyz="0.0446429498942 0.193135373943 0.42" rpy="-0.431011734651 0.0962730360643 -0.0210901851295"/><geometry><cylinder radius="0.014" length="0.398081971949"/></geometry><material name="rod"/></visual>
  </link>
  <joint name="leg5_tip" type="fixed">
    <parent link="leg5_rod"/>
    <child link="leg5_tip"/>
    <origin xyz="0.063775642706 0.275907677062 0.6" rpy="0 0 0"/>
  </joint>
  <link name="leg5_tip">
    <visual><origin xyz="0 0 0" rpy="0 0 0"/><geometry><sphere radius="0.022"/></geometry><material name="joint"/></visual>
  </link>
  <joint name="leg6_U1" type="revolute">
    <parent link="base"/>
    <child link="leg6_cross"/>
    <origin xyz="-0.129409522551 -0.482962913145 0" rpy="0 0 0"/>
    <axis xyz="-0.682192947516 0.731172197475 0"/>
    <limit lower="-1.57079632679" upper="1.57079632679" effort="1000" velocity="1"/>
  </joint>
  <link name="leg6_cross">
    <visual><origin xyz="0 0 0" rpy="0 0 0"/><geometry><sphere radius="0.025"/></geometry><material name="joint"/></visual>
  </link>
  <joint name="leg6_U2" type="revolute">
    <parent link="leg6_cross"/>
    <child link="leg6_cylinder"/>
    <origin xyz="0 0 0" rpy="0 0 0"/>
    <axis xyz="-0.661225600852 -0.616931884413 0.426820518218"/>
    <limit lower="-1.57079632679" upper="1.57079632679" effort="1000" velocity="1"/>
  </joint>
  <link name="leg6_cylinder">
    <visual><origin xyz="0.0569401899225 0.053125920446 0.165" rpy="-0.311493711411 0.317380851762 -0.050246676732"/><geometry><cylinder radius="0.022" length="0.364908474287"/></geometry><material name="leg"/></visual>
  </link>
  <joint name="leg6_P" type="prismatic">
    <parent link="leg6_cylinder"/>
    <child link="leg6_rod"/>
    <origin xyz="0 0 0" rpy="0 0 0"/>
    <axis xyz="0.312079296233 0.291173947384 0.904336356246"/>
    <limit lower="-0.3" upper="0.3" effort="1000" velocity="1"/>
  </joint>
  <link name="leg6_rod">
    <visual><origin xyz="0.144938665257 0.135229615681 0.42" rpy="-0.311493711411 0.317380851762 -0.050246676732"/><geometry><cylinder radius="0.014" length="0.39808197195"/></geometry><material name="rod"/></visual>
  </link>
  <joint name="leg6_tip" type="fixed">
    <parent link="leg6_rod"/>
    <child link="leg6_tip"/>
    <origin xyz="0.207055236082 0.193185165258 0.6" rpy="0 0 0"/>
  </joint>
  <link name="leg6_tip">
    <visual><origin xyz="0 0 0" rpy="0 0 0"/><geometry><sphere radius="0.022"/></geometry><material name="joint"/></visual>
  </link>
  <joint name="platform_joint" type="floating">
    <parent link="base"/>
    <child link="platform"/>
    <origin xyz="0 0 0.6" rpy="0 0 0"/>
  </joint>
  <link name="platform">
    <visual><origin xyz="0 0 0" rpy="0 0 0"/><geometry><cylinder radius="0.32999999999999996" length="0.015"/></geometry><material name="platform"/></visual>
  </link>
  <joint name="platform_A1" type="fixed">
    <parent link="platform"/>
    <child link="platform_A1"/>
    <origin xyz="0.212132034356 -0.212132034356 0" rpy="0 0 0"/>
  </joint>
  <link name="platform_A1"/>
  <joint name="platform_A2" type="fixed">
    <parent link="platform"/>
    <child link="platform_A2"/>
    <origin xyz="0.212132034356 0.212132034356 0" rpy="0 0 0"/>
  </joint>
  <link name="platform_A2"/>
  <joint name="platform_A3" type="fixed">
    <parent link="platform"/>
    <child link="platform_A3"/>
    <origin xyz="0.0776457135308 0.289777747887 0" rpy="0 0 0"/>
  </joint>
  <link name="platform_A3"/>
  <joint name="platform_A4" type="fixed">
    <parent link="platform"/>
    <child link="platform_A4"/>
    <origin xyz="-0.289777747887 0.0776457135308 0" rpy="0 0 0"/>
  </joint>
  <link name="platform_A4"/>
  <joint name="platform_A5" type="fixed">
    <parent link="platform"/>
    <child link="platform_A5"/>
    <origin xyz="-0.289777747887 -0.0776457135308 0" rpy="0 0 0"/>
  </joint>
  <link name="platform_A5"/>
  <joint name="platform_A6" type="fixed">
    <parent link="platform"/>
    <child link="platform_A6"/>
    <origin xyz="0.0776457135308 -0.289777747887 0" rpy="0 0 0"/>
  </joint>
  <link name="platform_A6"/>
  <pkm:closure name="leg1_S" type="spherical" frame1="leg1_tip" frame2="platform_A1"/>
  <pkm:closure name="leg2_S" type="spherical" frame1="leg2_tip" frame2="platform_A2"/>
  <pkm:closure name="leg3_S" type="spherical" frame1="leg3_tip" frame2="platform_A3"/>
  <pkm:closure name="leg4_S" type="spherical" frame1="leg4_tip" frame2="platform_A4"/>
  <pkm:closure name="leg5_S" type="spherical" frame1="leg5_tip" frame2="platform_A5"/>
  <pkm:closure name="leg6_S" type="spherical" frame1="leg6_tip" frame2="platform_A6"/>
  <pkm:actuated joint="leg1_P"/>
  <pkm:actuated joint="leg2_P"/>
  <pkm:actuated joint="leg3_P"/>
  <pkm:actuated joint="leg4_P"/>
  <pkm:actuated joint="leg5_P"/>
  <pkm:actuated joint="leg6_P"/>
  <pkm:platform link="platform"/>
  <pkm:task coordinates="x y z roll pitch yaw" orientation="rpy"/>
  <pkm:jacobian method="eq12" motion="3T3R" radius="0.3" angles="1.0471975512 3.14159265359 5.23598775598"/>
</robot>
