<?xml version="1.0"?>
<!-- 6-RSS "Hexa"-type platform, non-symmetric: revolute cranks on a base circle, rods with a ball joint (three revolutes) at the crank and a spherical closure at the platform; graph path, 6 idle rod spins. Task x y z roll pitch yaw. Units: m, rad. -->
<robot name="rss6" xmlns:pkm="urn:pkm-dhj:1">
<link name="base"/>
<joint name="platform_float" type="floating"><parent link="base"/><child link="platform"/><origin xyz="0.01 -0.02 0.35" rpy="0 0 0"/></joint>
<link name="platform"/>
<joint name="L0_R" type="revolute"><parent link="base"/><child link="L0_crank"/><origin xyz="0.27815515637003624 -0.11238197802477361 0.0" rpy="0 0 0"/><axis xyz="0.374606593415912 0.9271838545667874 0.0"/><limit lower="-1.5" upper="1.5" effort="1" velocity="1"/></joint>
<link name="L0_crank"/>
<joint name="L0_Sx" type="revolute"><parent link="L0_crank"/><child link="L0_s1"/><origin xyz="0.10656972805640813 -0.04305696501490959 -0.034481746267961445" rpy="0 0 0"/><axis xyz="1.0 0.0 0.0"/><limit lower="-3.14" upper="3.14" effort="1" velocity="1"/></joint>
<link name="L0_s1"/>
<joint name="L0_Sy" type="revolute"><parent link="L0_s1"/><child link="L0_s2"/><origin xyz="0.0 0.0 0.0" rpy="0 0 0"/><axis xyz="0.0 1.0 0.0"/><limit lower="-3.14" upper="3.14" effort="1" velocity="1"/></joint>
<link name="L0_s2"/>
<joint name="L0_Sz" type="revolute"><parent link="L0_s2"/><child link="L0_rod"/><origin xyz="0.0 0.0 0.0" rpy="0 0 0"/><axis xyz="0.0 0.0 1.0"/><limit lower="-3.14" upper="3.14" effort="1" velocity="1"/></joint>
<link name="L0_rod"/>
<joint name="L0_tipj" type="fixed"><parent link="L0_rod"/><child link="L0_tip"/><origin xyz="-0.30401824736092503 0.051174054296595606 0.38448174626796144" rpy="0 0 0"/></joint>
<link name="L0_tip"/>
<joint name="Pl_A0" type="fixed"><parent link="platform"/><child link="plat_A0"/><origin xyz="0.07070663706551933 -0.08426488874308759 0.0"/></joint><link name="plat_A0"/>
<joint name="L1_R" type="revolute"><parent link="base"/><child link="L1_crank"/><origin xyz="0.285316954888546 0.09270509831248422 0.0" rpy="0 0 0"/><axis xyz="-0.3090169943749474 0.9510565162951535 0.0"/><limit lower="-1.5" upper="1.5" effort="1" velocity="1"/></joint>
<link name="L1_crank"/>
<joint name="L1_Sx" type="revolute"><parent link="L1_crank"/><child link="L1_s1"/><origin xyz="0.10931363160460278 0.03551815197508337 -0.03448174626796145" rpy="0 0 0"/><axis xyz="1.0 0.0 0.0"/><limit lower="-3.14" upper="3.14" effort="1" velocity="1"/></joint>
<link name="L1_s1"/>
<joint name="L1_Sy" type="revolute"><parent link="L1_s1"/><child link="L1_s2"/><origin xyz="0.0 0.0 0.0" rpy="0 0 0"/><axis xyz="0.0 1.0 0.0"/><limit lower="-3.14" upper="3.14" effort="1" velocity="1"/></joint>
<link name="L1_s2"/>
<joint name="L1_Sz" type="revolute"><parent link="L1_s2"/><child link="L1_rod"/><origin xyz="0.0 0.0 0.0" rpy="0 0 0"/><axis xyz="0.0 0.0 1.0"/><limit lower="-3.14" upper="3.14" effort="1" velocity="1"/></joint>
<link name="L1_rod"/>
<joint name="L1_tipj" type="fixed"><parent link="L1_rod"/><child link="L1_tip"/><origin xyz="-0.309610766886274 -0.06777434310945885 0.38448174626796144" rpy="0 0 0"/></joint>
<link name="L1_tip"/>
<joint name="Pl_A1" type="fixed"><parent link="platform"/><child link="plat_A1"/><origin xyz="0.07501981960687483 0.08044890717810875 0.0"/></joint><link name="plat_A1"/>
<joint name="L2_R" type="revolute"><parent link="base"/><child link="L2_crank"/><origin xyz="-0.03656080302154421 0.2977638454923966 0.0" rpy="0 0 0"/><axis xyz="-0.9925461516413221 -0.12186934340514737 0.0"/><limit lower="-1.5" upper="1.5" effort="1" velocity="1"/></joint>
<link name="L2_crank"/>
<joint name="L2_Sx" type="revolute"><parent link="L2_crank"/><child link="L2_s1"/><origin xyz="-0.014007559257131173 0.11408241520045886 -0.03448174626796145" rpy="0 0 0"/><axis xyz="1.0 0.0 0.0"/><limit lower="-3.14" upper="3.14" effort="1" velocity="1"/></joint>
<link name="L2_s1"/>
<joint name="L2_Sy" type="revolute"><parent link="L2_s1"/><child link="L2_s2"/><origin xyz="0.0 0.0 0.0" rpy="0 0 0"/><axis xyz="0.0 1.0 0.0"/><limit lower="-3.14" upper="3.14" effort="1" velocity="1"/></joint>
<link name="L2_s2"/>
<joint name="L2_Sz" type="revolute"><parent link="L2_s2"/><child link="L2_rod"/><origin xyz="0.0 0.0 0.0" rpy="0 0 0"/><axis xyz="0.0 0.0 1.0"/><limit lower="-3.14" upper="3.14" effort="1" velocity="1"/></joint>
<link name="L2_rod"/>
<joint name="L2_tipj" type="fixed"><parent link="L2_rod"/><child link="L2_tip"/><origin xyz="0.0945602316599196 -0.32723004390038857 0.38448174626796144" rpy="0 0 0"/></joint>
<link name="L2_tip"/>
<joint name="Pl_A2" type="fixed"><parent link="platform"/><child link="plat_A2"/><origin xyz="0.03399186938124422 0.1046162167924669 0.0"/></joint><link name="plat_A2"/>
<joint name="L3_R" type="revolute"><parent link="base"/><child link="L3_crank"/><origin xyz="-0.23959065301418786 0.18054450694561444 0.0" rpy="0 0 0"/><axis xyz="-0.6018150231520482 -0.7986355100472929 0.0"/><limit lower="-1.5" upper="1.5" effort="1" velocity="1"/></joint>
<link name="L3_crank"/>
<joint name="L3_Sx" type="revolute"><parent link="L3_crank"/><child link="L3_s1"/><origin xyz="-0.09179449006011575 0.0691721097619209 -0.034481746267961445" rpy="0 0 0"/><axis xyz="1.0 0.0 0.0"/><limit lower="-3.14" upper="3.14" effort="1" velocity="1"/></joint>
<link name="L3_s1"/>
<joint name="L3_Sy" type="revolute"><parent link="L3_s1"/><child link="L3_s2"/><origin xyz="0.0 0.0 0.0" rpy="0 0 0"/><axis xyz="0.0 1.0 0.0"/><limit lower="-3.14" upper="3.14" effort="1" velocity="1"/></joint>
<link name="L3_s2"/>
<joint name="L3_Sz" type="revolute"><parent link="L3_s2"/><child link="L3_rod"/><origin xyz="0.0 0.0 0.0" rpy="0 0 0"/><axis xyz="0.0 0.0 1.0"/><limit lower="-3.14" upper="3.14" effort="1" velocity="1"/></joint>
<link name="L3_rod"/>
<joint name="L3_tipj" type="fixed"><parent link="L3_rod"/><child link="L3_tip"/><origin xyz="0.23378890699358498 -0.2468463307175818 0.38448174626796144" rpy="0 0 0"/></joint>
<link name="L3_tip"/>
<joint name="Pl_A3" type="fixed"><parent link="platform"/><child link="plat_A3"/><origin xyz="-0.10759623608071862 0.022870285989953526 0.0"/></joint><link name="plat_A3"/>
<joint name="L4_R" type="revolute"><parent link="base"/><child link="L4_crank"/><origin xyz="-0.24574561328669753 -0.17207293090531384 0.0" rpy="0 0 0"/><axis xyz="0.5735764363510462 -0.8191520442889918 0.0"/><limit lower="-1.5" upper="1.5" effort="1" velocity="1"/></joint>
<link name="L4_crank"/>
<joint name="L4_Sx" type="revolute"><parent link="L4_crank"/><child link="L4_s1"/><origin xyz="-0.09415264315351646 -0.06592639047846105 -0.034481746267961445" rpy="0 0 0"/><axis xyz="1.0 0.0 0.0"/><limit lower="-3.14" upper="3.14" effort="1" velocity="1"/></joint>
<link name="L4_s1"/>
<joint name="L4_Sy" type="revolute"><parent link="L4_s1"/><child link="L4_s2"/><origin xyz="0.0 0.0 0.0" rpy="0 0 0"/><axis xyz="0.0 1.0 0.0"/><limit lower="-3.14" upper="3.14" effort="1" velocity="1"/></joint>
<link name="L4_s2"/>
<joint name="L4_Sz" type="revolute"><parent link="L4_s2"/><child link="L4_rod"/><origin xyz="0.0 0.0 0.0" rpy="0 0 0"/><axis xyz="0.0 0.0 1.0"/><limit lower="-3.14" upper="3.14" effort="1" velocity="1"/></joint>
<link name="L4_rod"/>
<joint name="L4_tipj" type="fixed"><parent link="L4_rod"/><child link="L4_tip"/><origin xyz="0.2427175493138381 0.19325470540594974 0.38448174626796144" rpy="0 0 0"/></joint>
<link name="L4_tip"/>
<joint name="Pl_A4" type="fixed"><parent link="platform"/><child link="plat_A4"/><origin xyz="-0.10718070712637588 -0.02474461597782515 0.0"/></joint><link name="plat_A4"/>
<joint name="L5_R" type="revolute"><parent link="base"/><child link="L5_crank"/><origin xyz="-0.04175193028801975 -0.2970804206224711 0.0" rpy="0 0 0"/><axis xyz="0.9902680687415703 -0.13917310096006583 0.0"/><limit lower="-1.5" upper="1.5" effort="1" velocity="1"/></joint>
<link name="L5_crank"/>
<joint name="L5_Sx" type="revolute"><parent link="L5_crank"/><child link="L5_s1"/><origin xyz="-0.01599643851543458 -0.11382057427870346 -0.03448174626796145" rpy="0 0 0"/><axis xyz="1.0 0.0 0.0"/><limit lower="-3.14" upper="3.14" effort="1" velocity="1"/></joint>
<link name="L5_s1"/>
<joint name="L5_Sy" type="revolute"><parent link="L5_s1"/><child link="L5_s2"/><origin xyz="0.0 0.0 0.0" rpy="0 0 0"/><axis xyz="0.0 1.0 0.0"/><limit lower="-3.14" upper="3.14" effort="1" velocity="1"/></joint>
<link name="L5_s2"/>
<joint name="L5_Sz" type="revolute"><parent link="L5_s2"/><child link="L5_rod"/><origin xyz="0.0 0.0 0.0" rpy="0 0 0"/><axis xyz="0.0 0.0 1.0"/><limit lower="-3.14" upper="3.14" effort="1" velocity="1"/></joint>
<link name="L5_rod"/>
<joint name="L5_tipj" type="fixed"><parent link="L5_rod"/><child link="L5_tip"/><origin xyz="0.10537058456927792 0.28753480661472464 0.38448174626796144" rpy="0 0 0"/></joint>
<link name="L5_tip"/>
<joint name="Pl_A5" type="fixed"><parent link="platform"/><child link="plat_A5"/><origin xyz="0.03762221576582359 -0.10336618828644992 0.0"/></joint><link name="plat_A5"/>
<pkm:closure name="S0" type="spherical" frame1="L0_tip" frame2="plat_A0"/>
<pkm:closure name="S1" type="spherical" frame1="L1_tip" frame2="plat_A1"/>
<pkm:closure name="S2" type="spherical" frame1="L2_tip" frame2="plat_A2"/>
<pkm:closure name="S3" type="spherical" frame1="L3_tip" frame2="plat_A3"/>
<pkm:closure name="S4" type="spherical" frame1="L4_tip" frame2="plat_A4"/>
<pkm:closure name="S5" type="spherical" frame1="L5_tip" frame2="plat_A5"/>
<pkm:actuated joint="L0_R"/>
<pkm:actuated joint="L1_R"/>
<pkm:actuated joint="L2_R"/>
<pkm:actuated joint="L3_R"/>
<pkm:actuated joint="L4_R"/>
<pkm:actuated joint="L5_R"/>
<pkm:platform link="platform"/>
<pkm:task coordinates="x y z roll pitch yaw" orientation="rpy"/>
<pkm:jacobian motion="3T3R"/>
</robot>
