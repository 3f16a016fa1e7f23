<?xml version="1.0"?>
<!-- 3-RPS parallel mechanism (Liu, Huang, Chetwynd 2011, sec. IV.A), parametrised with xacro.
     Arguments (SI units): a = platform joint circle radius, b = base joint circle radius, z0 = height of the
     reference pose (theta = 0), stroke = leg stroke either side of the reference length, tilt = limit of the
     R joints. Defaults = models/3rps.urdf (METHOD.md sec. 6: a = 250 mm, b = 125 mm, z0 = 636.4 mm).
     Expand with:  xacro 3rps.urdf.xacro a:=0.3   or   pkm_dhj.load("models/3rps.urdf.xacro", args={"a": 0.3}). -->
<robot name="3rps" xmlns:xacro="http://www.ros.org/wiki/xacro" xmlns:pkm="urn:pkm-dhj:1">
  <xacro:arg name="a" default="0.25"/>
  <xacro:arg name="b" default="0.125"/>
  <xacro:arg name="z0" default="0.6364"/>
  <xacro:arg name="stroke" default="0.4"/>
  <xacro:arg name="tilt" default="${pi / 2}"/>
  <xacro:property name="a" value="$(arg a)"/>
  <xacro:property name="b" value="$(arg b)"/>
  <xacro:property name="z0" value="$(arg z0)"/>
  <xacro:property name="stroke" value="$(arg stroke)"/>
  <xacro:property name="tilt" value="$(arg tilt)"/>

  <material name="base"><color rgba="0.35 0.35 0.4 1"/></material>
  <material name="leg"><color rgba="0.75 0.75 0.78 1"/></material>
  <material name="rod"><color rgba="0.9 0.6 0.2 1"/></material>
  <material name="joint"><color rgba="0.2 0.2 0.25 1"/></material>
  <material name="platform"><color rgba="0.25 0.45 0.8 0.9"/></material>

  <link name="base">
    <visual><geometry><cylinder radius="${b + 0.03}" length="0.01"/></geometry><material name="base"/></visual>
  </link>

  <!-- leg i at beta_i = 11 pi/6 - (i - 1) 2 pi/3: R at B_i (axis tangent), actuated P along B_i -> A_i, S at A_i -->
  <xacro:macro name="leg" params="i">
    <xacro:property name="beta" value="${11 * pi / 6 - (i - 1) * 2 * pi / 3}"/>
    <xacro:property name="dx" value="${(a - b) * cos(beta)}"/>
    <xacro:property name="dy" value="${(a - b) * sin(beta)}"/>
    <xacro:property name="length" value="${sqrt(dx * dx + dy * dy + z0 * z0)}"/>
    <xacro:property name="pitch" value="${acos(z0 / length)}"/>
    <xacro:property name="yaw" value="${atan2(dy, dx)}"/>
    <joint name="leg${i}_R" type="revolute">
      <parent link="base"/>
      <child link="leg${i}_cylinder"/>
      <origin xyz="${b * cos(beta)} ${b * sin(beta)} 0" rpy="0 0 0"/>
      <axis xyz="${-sin(beta)} ${cos(beta)} 0"/>
      <limit lower="${-tilt}" upper="${tilt}" effort="1000" velocity="1"/>
    </joint>
    <link name="leg${i}_cylinder">
      <visual><geometry><sphere radius="0.02"/></geometry><material name="joint"/></visual>
      <visual>
        <origin xyz="${0.275 * dx} ${0.275 * dy} ${0.275 * z0}" rpy="0 ${pitch} ${yaw}"/>
        <geometry><cylinder radius="0.018" length="${0.55 * length}"/></geometry><material name="leg"/>
      </visual>
    </link>
    <joint name="leg${i}_P" type="prismatic">
      <parent link="leg${i}_cylinder"/>
      <child link="leg${i}_rod"/>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <axis xyz="${dx / length} ${dy / length} ${z0 / length}"/>
      <limit lower="${-stroke}" upper="${stroke}" effort="1000" velocity="1"/>
    </joint>
    <link name="leg${i}_rod">
      <visual>
        <origin xyz="${0.7 * dx} ${0.7 * dy} ${0.7 * z0}" rpy="0 ${pitch} ${yaw}"/>
        <geometry><cylinder radius="0.011" length="${0.6 * length}"/></geometry><material name="rod"/>
      </visual>
    </link>
    <joint name="leg${i}_tip" type="fixed">
      <parent link="leg${i}_rod"/>
      <child link="leg${i}_tip"/>
      <origin xyz="${dx} ${dy} ${z0}" rpy="0 0 0"/>
    </joint>
    <link name="leg${i}_tip">
      <visual><geometry><sphere radius="0.025"/></geometry><material name="joint"/></visual>
    </link>
    <joint name="platform_A${i}" type="fixed">
      <parent link="platform"/>
      <child link="platform_A${i}"/>
      <origin xyz="${a * cos(beta)} ${a * sin(beta)} 0" rpy="0 0 0"/>
    </joint>
    <link name="platform_A${i}"/>
    <pkm:closure name="leg${i}_S" type="spherical" frame1="leg${i}_tip" frame2="platform_A${i}"/>
  </xacro:macro>

  <joint name="platform_joint" type="floating">
    <parent link="base"/>
    <child link="platform"/>
    <origin xyz="0 0 ${z0}" rpy="0 0 0"/>
  </joint>
  <link name="platform">
    <visual><geometry><cylinder radius="${a + 0.02}" length="0.012"/></geometry><material name="platform"/></visual>
  </link>
  <xacro:leg i="1"/>
  <xacro:leg i="2"/>
  <xacro:leg i="3"/>
  <pkm:actuated joint="leg1_P"/>
  <pkm:actuated joint="leg2_P"/>
  <pkm:actuated joint="leg3_P"/>
  <pkm:platform link="platform"/>
  <pkm:task coordinates="z theta psi" orientation="zxz"/>
  <pkm:jacobian method="eq12" motion="1T2R"/>
</robot>
