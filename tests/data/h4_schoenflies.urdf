<?xml version="1.0"?>
<robot name="h4" xmlns:pkm="urn:pkm-dhj:1">
  <link name="base"/>
  <link name="arm1"/>
  <joint name="sh1" type="revolute"><parent link="base"/><child link="arm1"/><origin xyz="0.234923155196477 0.0855050358314172 0" rpy="0 0 0"/><axis xyz="-0.342020143325669 0.939692620785908 0"/><limit lower="-1.5" upper="1.5" effort="1" velocity="1"/></joint>
  <link name="arm2"/>
  <joint name="sh2" type="revolute"><parent link="base"/><child link="arm2"/><origin xyz="0.191511110779745 -0.160696902421635 0" rpy="0 0 0"/><axis xyz="0.642787609686539 0.766044443118978 0"/><limit lower="-1.5" upper="1.5" effort="1" velocity="1"/></joint>
  <link name="arm3"/>
  <joint name="sh3" type="revolute"><parent link="base"/><child link="arm3"/><origin xyz="-0.234923155196477 0.0855050358314172 0" rpy="0 0 0"/><axis xyz="-0.342020143325669 -0.939692620785908 0"/><limit lower="-1.5" upper="1.5" effort="1" velocity="1"/></joint>
  <link name="arm4"/>
  <joint name="sh4" type="revolute"><parent link="base"/><child link="arm4"/><origin xyz="-0.0855050358314171 -0.234923155196477 0" rpy="0 0 0"/><axis xyz="0.939692620785909 -0.342020143325669 0"/><limit lower="-1.5" upper="1.5" effort="1" velocity="1"/></joint>
  <link name="C"/>
  <joint name="platform_joint" type="floating"><parent link="base"/><child link="C"/><origin xyz="0 0 -0.5" rpy="0 0 0"/></joint>
  <link name="subA"/>
  <joint name="jA" type="revolute"><parent link="C"/><child link="subA"/><origin xyz="0.08 0 0" rpy="0 0 0"/><axis xyz="0 0 1"/><limit lower="-3.14159" upper="3.14159" effort="1" velocity="1"/></joint>
  <link name="subB"/>
  <joint name="jB" type="revolute"><parent link="C"/><child link="subB"/><origin xyz="-0.08 0 0" rpy="0 0 0"/><axis xyz="0 0 1"/><limit lower="-3.14159" upper="3.14159" effort="1" velocity="1"/></joint>
  <link name="rod11_s1"/>
  <joint name="rod11_S1" type="revolute"><parent link="arm1"/><child link="rod11_s1"/><origin xyz="0.207074749656845 0.117936156042254 -0.0855050358314172" rpy="0 0 0"/><axis xyz="-0.342020143325669 0.939692620785908 0"/><limit lower="-1.5" upper="1.5" effort="1" velocity="1"/></joint>
  <link name="rod11_s2"/>
  <joint name="rod11_S2" type="revolute"><parent link="rod11_s1"/><child link="rod11_s2"/><origin xyz="0 0 0" rpy="0 0 0"/><axis xyz="0.7527322878158 0.273972147136051 -0.598609526714414"/><limit lower="-1.5" upper="1.5" effort="1" velocity="1"/></joint>
  <link name="rod11"/>
  <joint name="rod11_S3" type="revolute"><parent link="rod11_s2"/><child link="rod11"/><origin xyz="0 0 0" rpy="0 0 0"/><axis xyz="-0.543663983875012 -0.254070868107142 -0.799923412969288"/><limit lower="-3.14159" upper="3.14159" effort="1" velocity="1"/></joint>
  <link name="rod11_tip"/>
  <joint name="rod11_tipj" type="fixed"><parent link="rod11"/><child link="rod11_tip"/><origin xyz="-0.281709448507758 -0.131651472709668 -0.414494964168583" rpy="0 0 0"/></joint>
  <link name="subA_rod11"/>
  <joint name="subA_rod11" type="fixed"><parent link="subA"/><child link="subA_rod11"/><origin xyz="0.0802884563455641 0.0717897191640032 0" rpy="0 0 0"/></joint>
  <link name="rod12_s1"/>
  <joint name="rod12_S1" type="revolute"><parent link="arm1"/><child link="rod12_s1"/><origin xyz="0.234436361122899 0.0427607463793811 -0.0855050358314172" rpy="0 0 0"/><axis xyz="-0.342020143325669 0.939692620785908 0"/><limit lower="-1.5" upper="1.5" effort="1" velocity="1"/></joint>
  <link name="rod12_s2"/>
  <joint name="rod12_S2" type="revolute"><parent link="rod12_s1"/><child link="rod12_s2"/><origin xyz="0 0 0" rpy="0 0 0"/><axis xyz="0.7527322878158 0.273972147136051 -0.598609526714414"/><limit lower="-1.5" upper="1.5" effort="1" velocity="1"/></joint>
  <link name="rod12"/>
  <joint name="rod12_S3" type="revolute"><parent link="rod12_s2"/><child link="rod12"/><origin xyz="0 0 0" rpy="0 0 0"/><axis xyz="-0.543663983875012 -0.254070868107142 -0.799923412969288"/><limit lower="-3.14159" upper="3.14159" effort="1" velocity="1"/></joint>
  <link name="rod12_tip"/>
  <joint name="rod12_tipj" type="fixed"><parent link="rod12"/><child link="rod12_tip"/><origin xyz="-0.281709448507758 -0.131651472709668 -0.414494964168583" rpy="0 0 0"/></joint>
  <link name="subA_rod12"/>
  <joint name="subA_rod12" type="fixed"><parent link="subA"/><child link="subA_rod12"/><origin xyz="0.107650067811618 -0.00338569049886946 0" rpy="0 0 0"/></joint>
  <link name="rod21_s1"/>
  <joint name="rod21_S1" type="revolute"><parent link="arm2"/><child link="rod21_s1"/><origin xyz="0.2056730819857 -0.120363915664004 -0.0855050358314172" rpy="0 0 0"/><axis xyz="0.642787609686539 0.766044443118978 0"/><limit lower="-1.5" upper="1.5" effort="1" velocity="1"/></joint>
  <link name="rod21_s2"/>
  <joint name="rod21_S2" type="revolute"><parent link="rod21_s1"/><child link="rod21_s2"/><origin xyz="0 0 0" rpy="0 0 0"/><axis xyz="0.603792120634695 -0.50664174573232 -0.615426044737111"/><limit lower="-1.5" upper="1.5" effort="1" velocity="1"/></joint>
  <link name="rod21"/>
  <joint name="rod21_S3" type="revolute"><parent link="rod21_s2"/><child link="rod21"/><origin xyz="0 0 0" rpy="0 0 0"/><axis xyz="-0.406649252697539 0.468262390169714 -0.784453133866568"/><limit lower="-3.14159" upper="3.14159" effort="1" velocity="1"/></joint>
  <link name="rod21_tip"/>
  <joint name="rod21_tipj" type="fixed"><parent link="rod21"/><child link="rod21_tip"/><origin xyz="-0.214868244066085 0.247423834841744 -0.414494964168583" rpy="0 0 0"/></joint>
  <link name="subA_rod21"/>
  <joint name="subA_rod21" type="fixed"><parent link="subA"/><child link="subA_rod21"/><origin xyz="0.102315948699359 -0.0336369832438948 0" rpy="0 0 0"/></joint>
  <link name="rod22_s1"/>
  <joint name="rod22_S1" type="revolute"><parent link="arm2"/><child link="rod22_s1"/><origin xyz="0.154250073210777 -0.181647471113523 -0.0855050358314172" rpy="0 0 0"/><axis xyz="0.642787609686539 0.766044443118978 0"/><limit lower="-1.5" upper="1.5" effort="1" velocity="1"/></joint>
  <link name="rod22_s2"/>
  <joint name="rod22_S2" type="revolute"><parent link="rod22_s1"/><child link="rod22_s2"/><origin xyz="0 0 0" rpy="0 0 0"/><axis xyz="0.603792120634695 -0.50664174573232 -0.615426044737111"/><limit lower="-1.5" upper="1.5" effort="1" velocity="1"/></joint>
  <link name="rod22"/>
  <joint name="rod22_S3" type="revolute"><parent link="rod22_s2"/><child link="rod22"/><origin xyz="0 0 0" rpy="0 0 0"/><axis xyz="-0.406649252697539 0.468262390169714 -0.784453133866568"/><limit lower="-3.14159" upper="3.14159" effort="1" velocity="1"/></joint>
  <link name="rod22_tip"/>
  <joint name="rod22_tipj" type="fixed"><parent link="rod22"/><child link="rod22_tip"/><origin xyz="-0.214868244066085 0.247423834841744 -0.414494964168583" rpy="0 0 0"/></joint>
  <link name="subA_rod22"/>
  <joint name="subA_rod22" type="fixed"><parent link="subA"/><child link="subA_rod22"/><origin xyz="0.0508929399244362 -0.094920538693413 0" rpy="0 0 0"/></joint>
  <link name="rod31_s1"/>
  <joint name="rod31_S1" type="revolute"><parent link="arm3"/><child link="rod31_s1"/><origin xyz="-0.234436361122899 0.0427607463793811 -0.0855050358314172" rpy="0 0 0"/><axis xyz="-0.342020143325669 -0.939692620785908 0"/><limit lower="-1.5" upper="1.5" effort="1" velocity="1"/></joint>
  <link name="rod31_s2"/>
  <joint name="rod31_S2" type="revolute"><parent link="rod31_s1"/><child link="rod31_s2"/><origin xyz="0 0 0" rpy="0 0 0"/><axis xyz="-0.7527322878158 0.273972147136051 -0.598609526714414"/><limit lower="-1.5" upper="1.5" effort="1" velocity="1"/></joint>
  <link name="rod31"/>
  <joint name="rod31_S3" type="revolute"><parent link="rod31_s2"/><child link="rod31"/><origin xyz="0 0 0" rpy="0 0 0"/><axis xyz="0.543663983875012 -0.254070868107142 -0.799923412969288"/><limit lower="-3.14159" upper="3.14159" effort="1" velocity="1"/></joint>
  <link name="rod31_tip"/>
  <joint name="rod31_tipj" type="fixed"><parent link="rod31"/><child link="rod31_tip"/><origin xyz="0.281709448507759 -0.131651472709668 -0.414494964168583" rpy="0 0 0"/></joint>
  <link name="subB_rod31"/>
  <joint name="subB_rod31" type="fixed"><parent link="subB"/><child link="subB_rod31"/><origin xyz="-0.107650067811618 -0.00338569049886945 0" rpy="0 0 0"/></joint>
  <link name="rod32_s1"/>
  <joint name="rod32_S1" type="revolute"><parent link="arm3"/><child link="rod32_s1"/><origin xyz="-0.207074749656845 0.117936156042254 -0.0855050358314172" rpy="0 0 0"/><axis xyz="-0.342020143325669 -0.939692620785908 0"/><limit lower="-1.5" upper="1.5" effort="1" velocity="1"/></joint>
  <link name="rod32_s2"/>
  <joint name="rod32_S2" type="revolute"><parent link="rod32_s1"/><child link="rod32_s2"/><origin xyz="0 0 0" rpy="0 0 0"/><axis xyz="-0.7527322878158 0.273972147136051 -0.598609526714413"/><limit lower="-1.5" upper="1.5" effort="1" velocity="1"/></joint>
  <link name="rod32"/>
  <joint name="rod32_S3" type="revolute"><parent link="rod32_s2"/><child link="rod32"/><origin xyz="0 0 0" rpy="0 0 0"/><axis xyz="0.543663983875012 -0.254070868107142 -0.799923412969288"/><limit lower="-3.14159" upper="3.14159" effort="1" velocity="1"/></joint>
  <link name="rod32_tip"/>
  <joint name="rod32_tipj" type="fixed"><parent link="rod32"/><child link="rod32_tip"/><origin xyz="0.281709448507758 -0.131651472709668 -0.414494964168583" rpy="0 0 0"/></joint>
  <link name="subB_rod32"/>
  <joint name="subB_rod32" type="fixed"><parent link="subB"/><child link="subB_rod32"/><origin xyz="-0.0802884563455641 0.0717897191640032 0" rpy="0 0 0"/></joint>
  <link name="rod41_s1"/>
  <joint name="rod41_S1" type="revolute"><parent link="arm4"/><child link="rod41_s1"/><origin xyz="-0.042760746379381 -0.234436361122899 -0.0855050358314172" rpy="0 0 0"/><axis xyz="0.939692620785909 -0.342020143325669 0"/><limit lower="-1.5" upper="1.5" effort="1" velocity="1"/></joint>
  <link name="rod41_s2"/>
  <joint name="rod41_S2" type="revolute"><parent link="rod41_s1"/><child link="rod41_s2"/><origin xyz="0 0 0" rpy="0 0 0"/><axis xyz="-0.258975817682317 -0.711530211266963 -0.65318931735766"/><limit lower="-1.5" upper="1.5" effort="1" velocity="1"/></joint>
  <link name="rod41"/>
  <joint name="rod41_S3" type="revolute"><parent link="rod41_s2"/><child link="rod41"/><origin xyz="0 0 0" rpy="0 0 0"/><axis xyz="0.0934789547840396 0.654622596572895 -0.750153944913072"/><limit lower="-3.14159" upper="3.14159" effort="1" velocity="1"/></joint>
  <link name="rod41_tip"/>
  <joint name="rod41_tipj" type="fixed"><parent link="rod41"/><child link="rod41_tip"/><origin xyz="0.0516514727096677 0.361709448507759 -0.414494964168583" rpy="0 0 0"/></joint>
  <link name="subB_rod41"/>
  <joint name="subB_rod41" type="fixed"><parent link="subB"/><child link="subB_rod41"/><origin xyz="0.00338569049886948 -0.107650067811618 0" rpy="0 0 0"/></joint>
  <link name="rod42_s1"/>
  <joint name="rod42_S1" type="revolute"><parent link="arm4"/><child link="rod42_s1"/><origin xyz="-0.117936156042254 -0.207074749656845 -0.0855050358314172" rpy="0 0 0"/><axis xyz="0.939692620785909 -0.342020143325669 0"/><limit lower="-1.5" upper="1.5" effort="1" velocity="1"/></joint>
  <link name="rod42_s2"/>
  <joint name="rod42_S2" type="revolute"><parent link="rod42_s1"/><child link="rod42_s2"/><origin xyz="0 0 0" rpy="0 0 0"/><axis xyz="-0.258975817682317 -0.711530211266964 -0.65318931735766"/><limit lower="-1.5" upper="1.5" effort="1" velocity="1"/></joint>
  <link name="rod42"/>
  <joint name="rod42_S3" type="revolute"><parent link="rod42_s2"/><child link="rod42"/><origin xyz="0 0 0" rpy="0 0 0"/><axis xyz="0.0934789547840396 0.654622596572895 -0.750153944913072"/><limit lower="-3.14159" upper="3.14159" effort="1" velocity="1"/></joint>
  <link name="rod42_tip"/>
  <joint name="rod42_tipj" type="fixed"><parent link="rod42"/><child link="rod42_tip"/><origin xyz="0.0516514727096677 0.361709448507758 -0.414494964168583" rpy="0 0 0"/></joint>
  <link name="subB_rod42"/>
  <joint name="subB_rod42" type="fixed"><parent link="subB"/><child link="subB_rod42"/><origin xyz="-0.0717897191640032 -0.0802884563455641 0" rpy="0 0 0"/></joint>
  <pkm:closure name="rod11_S" type="spherical" frame1="rod11_tip" frame2="subA_rod11"/>
  <pkm:closure name="rod12_S" type="spherical" frame1="rod12_tip" frame2="subA_rod12"/>
  <pkm:closure name="rod21_S" type="spherical" frame1="rod21_tip" frame2="subA_rod21"/>
  <pkm:closure name="rod22_S" type="spherical" frame1="rod22_tip" frame2="subA_rod22"/>
  <pkm:closure name="rod31_S" type="spherical" frame1="rod31_tip" frame2="subB_rod31"/>
  <pkm:closure name="rod32_S" type="spherical" frame1="rod32_tip" frame2="subB_rod32"/>
  <pkm:closure name="rod41_S" type="spherical" frame1="rod41_tip" frame2="subB_rod41"/>
  <pkm:closure name="rod42_S" type="spherical" frame1="rod42_tip" frame2="subB_rod42"/>
  <pkm:actuated joint="sh1"/>
  <pkm:actuated joint="sh2"/>
  <pkm:actuated joint="sh3"/>
  <pkm:actuated joint="sh4"/>
  <pkm:platform link="C"/>
  <pkm:task coordinates="x y z yaw" orientation="rpy"/>
</robot>
