<?xml version="1.0"?>
<!-- 3-UPS&UP parallel mechanism, the Tricept module (Liu, Huang, Chetwynd 2011, sec. IV.B), parametrised with xacro.
     Arguments (SI units): a = platform joint circle radius, b = base joint circle radius, z0 = height of O' at the
     reference pose, stroke = leg stroke either side of the reference length, centre_stroke = stroke of the passive
     UP limb, tilt = limit of the U joints. Defaults = models/tricept.urdf (METHOD.md sec. 6: a = 225 mm,
     b = 500 mm, z0 = 1100 mm). Expand with:  pkm_dhj.load("models/tricept.urdf.xacro", args={"b": 0.45}). -->
<robot name="tricept" xmlns:xacro="http://www.ros.org/wiki/xacro" xmlns:pkm="urn:pkm-dhj:1">
  <xacro:arg name="a" default="0.225"/>
  <xacro:arg name="b" default="0.5"/>
  <xacro:arg name="z0" default="1.1"/>
  <xacro:arg name="stroke" default="0.5"/>
  <xacro:arg name="centre_stroke" default="0.6"/>
  <xacro:arg name="tilt" default="${pi / 2}"/>
  <xacro:property name="a" value="$(arg a)"/>
  <xacro:property name="b" value="$(arg b)"/>
  <xacro:property name="z0" value="$(arg z0)"/>
  <xacro:property name="stroke" value="$(arg stroke)"/>
  <xacro:property name="centre_stroke" value="$(arg centre_stroke)"/>
  <xacro:property name="tilt" value="$(arg tilt)"/>

  <material name="base"><color rgba="0.35 0.35 0.4 1"/></material>
  <material name="leg"><color rgba="0.75 0.75 0.78 1"/></material>
  <material name="rod"><color rgba="0.9 0.6 0.2 1"/></material>
  <material name="joint"><color rgba="0.2 0.2 0.25 1"/></material>
  <material name="platform"><color rgba="0.25 0.45 0.8 0.9"/></material>
  <material name="passive"><color rgba="0.3 0.7 0.4 1"/></material>

  <link name="base">
    <visual><geometry><cylinder radius="${b + 0.04}" length="0.012"/></geometry><material name="base"/></visual>
  </link>

  <!-- leg i at beta_i: U at B_i (first axis s1 tangent, second s2 = s3 x s1), actuated P along s3, S at A_i -->
  <xacro:macro name="leg" params="i">
    <xacro:property name="beta" value="${11 * pi / 6 - (i - 1) * 2 * pi / 3}"/>
    <xacro:property name="dx" value="${(a - b) * cos(beta)}"/>
    <xacro:property name="dy" value="${(a - b) * sin(beta)}"/>
    <xacro:property name="length" value="${sqrt(dx * dx + dy * dy + z0 * z0)}"/>
    <xacro:property name="s3x" value="${dx / length}"/>
    <xacro:property name="s3y" value="${dy / length}"/>
    <xacro:property name="s3z" value="${z0 / length}"/>
    <xacro:property name="s1x" value="${-sin(beta)}"/>
    <xacro:property name="s1y" value="${cos(beta)}"/>
    <!-- s3 x s1 with s1 = (s1x, s1y, 0) -->
    <xacro:property name="cx" value="${-s3z * s1y}"/>
    <xacro:property name="cy" value="${s3z * s1x}"/>
    <xacro:property name="cz" value="${s3x * s1y - s3y * s1x}"/>
    <xacro:property name="cn" value="${sqrt(cx * cx + cy * cy + cz * cz)}"/>
    <xacro:property name="pitch" value="${acos(s3z)}"/>
    <xacro:property name="yaw" value="${atan2(dy, dx)}"/>
    <joint name="leg${i}_U1" type="revolute">
      <parent link="base"/>
      <child link="leg${i}_cross"/>
      <origin xyz="${b * cos(beta)} ${b * sin(beta)} 0" rpy="0 0 0"/>
      <axis xyz="${s1x} ${s1y} 0"/>
      <limit lower="${-tilt}" upper="${tilt}" effort="1000" velocity="1"/>
    </joint>
    <link name="leg${i}_cross">
      <visual><geometry><sphere radius="0.03"/></geometry><material name="joint"/></visual>
    </link>
    <joint name="leg${i}_U2" type="revolute">
      <parent link="leg${i}_cross"/>
      <child link="leg${i}_cylinder"/>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <axis xyz="${cx / cn} ${cy / cn} ${cz / cn}"/>
      <limit lower="${-tilt}" upper="${tilt}" effort="1000" velocity="1"/>
    </joint>
    <link name="leg${i}_cylinder">
      <visual>
        <origin xyz="${0.275 * dx} ${0.275 * dy} ${0.275 * z0}" rpy="0 ${pitch} ${yaw}"/>
        <geometry><cylinder radius="0.028" length="${0.55 * length}"/></geometry><material name="leg"/>
      </visual>
    </link>
    <joint name="leg${i}_P" type="prismatic">
      <parent link="leg${i}_cylinder"/>
      <child link="leg${i}_rod"/>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <axis xyz="${s3x} ${s3y} ${s3z}"/>
      <limit lower="${-stroke}" upper="${stroke}" effort="1000" velocity="1"/>
    </joint>
    <link name="leg${i}_rod">
      <visual>
        <origin xyz="${0.7 * dx} ${0.7 * dy} ${0.7 * z0}" rpy="0 ${pitch} ${yaw}"/>
        <geometry><cylinder radius="0.018" length="${0.6 * length}"/></geometry><material name="rod"/>
      </visual>
    </link>
    <joint name="leg${i}_tip" type="fixed">
      <parent link="leg${i}_rod"/>
      <child link="leg${i}_tip"/>
      <origin xyz="${dx} ${dy} ${z0}" rpy="0 0 0"/>
    </joint>
    <link name="leg${i}_tip">
      <visual><geometry><sphere radius="0.03"/></geometry><material name="joint"/></visual>
    </link>
    <joint name="platform_A${i}" type="fixed">
      <parent link="platform"/>
      <child link="platform_A${i}"/>
      <origin xyz="${a * cos(beta)} ${a * sin(beta)} 0" rpy="0 0 0"/>
    </joint>
    <link name="platform_A${i}"/>
    <pkm:closure name="leg${i}_S" type="spherical" frame1="leg${i}_tip" frame2="platform_A${i}"/>
  </xacro:macro>

  <xacro:leg i="1"/>
  <xacro:leg i="2"/>
  <xacro:leg i="3"/>

  <!-- the passive UP limb from the base centre O to O', its sleeve fixed to the platform -->
  <joint name="center_U1" type="revolute">
    <parent link="base"/>
    <child link="center_cross"/>
    <origin xyz="0 0 0" rpy="0 0 0"/>
    <axis xyz="1 0 0"/>
    <limit lower="${-tilt}" upper="${tilt}" effort="1000" velocity="1"/>
  </joint>
  <link name="center_cross">
    <visual><geometry><sphere radius="0.04"/></geometry><material name="joint"/></visual>
  </link>
  <joint name="center_U2" type="revolute">
    <parent link="center_cross"/>
    <child link="center_tube"/>
    <origin xyz="0 0 0" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="${-tilt}" upper="${tilt}" effort="1000" velocity="1"/>
  </joint>
  <link name="center_tube">
    <visual><origin xyz="0 0 ${0.25 * z0}"/><geometry><cylinder radius="0.04" length="${0.5 * z0}"/></geometry>
      <material name="passive"/></visual>
  </link>
  <joint name="center_P" type="prismatic">
    <parent link="center_tube"/>
    <child link="center_rod"/>
    <origin xyz="0 0 0" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="${-centre_stroke}" upper="${centre_stroke}" effort="1000" velocity="1"/>
  </joint>
  <link name="center_rod">
    <visual><origin xyz="0 0 ${0.675 * z0}"/><geometry><cylinder radius="0.025" length="${0.65 * z0}"/></geometry>
      <material name="passive"/></visual>
  </link>
  <joint name="center_tip" type="fixed">
    <parent link="center_rod"/>
    <child link="center_tip"/>
    <origin xyz="0 0 ${z0}" rpy="0 0 0"/>
  </joint>
  <link name="center_tip"/>

  <joint name="platform_joint" type="floating">
    <parent link="base"/>
    <child link="platform"/>
    <origin xyz="0 0 ${z0}" rpy="0 0 0"/>
  </joint>
  <link name="platform">
    <visual><geometry><cylinder radius="${a + 0.03}" length="0.015"/></geometry><material name="platform"/></visual>
  </link>
  <pkm:closure name="center_sleeve" type="fixed" frame1="center_tip" frame2="platform"/>
  <pkm:actuated joint="leg1_P"/>
  <pkm:actuated joint="leg2_P"/>
  <pkm:actuated joint="leg3_P"/>
  <pkm:platform link="platform"/>
  <pkm:task coordinates="x y z" orientation="rpy"/>
  <pkm:jacobian method="eq14" independent="translation"/>
</robot>
