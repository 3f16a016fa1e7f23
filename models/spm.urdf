<?xml version="1.0"?>
<!-- Spherical 3-RRR parallel wrist (3R), all axes through the centre O' = (0, 0, 300 mm) (platform origin). Joint origins on a sphere r = 100 mm about O'. Link angles alpha1 = alpha2 = 90 deg; base axes 60 deg from -z at azimuths -90, 30, 150 deg (actuated leg{i}_R1); platform axes 60 deg from +z at azimuths +70.53 deg from the base ones (u_i . v_i = 0); intermediate axes w_i = u_i x v_i. Reference orientation: identity. Task workspace: |roll|, |pitch| <= 0.4 rad, |yaw| <= 0.6 rad. Units: m, rad. -->
<robot name="spm" xmlns:pkm="urn:pkm-dhj:1">
  <material name="base"><color rgba="0.35 0.35 0.4 1"/></material>
  <material name="leg"><color rgba="0.75 0.75 0.78 1"/></material>
  <material name="rod"><color rgba="0.9 0.6 0.2 1"/></material>
  <material name="joint"><color rgba="0.2 0.2 0.25 1"/></material>
  <material name="platform"><color rgba="0.25 0.45 0.8 0.9"/></material>
  <material name="passive"><color rgba="0.3 0.7 0.4 1"/></material>
  <link name="base">
    <visual><origin xyz="0 0 0" rpy="0 0 0"/><geometry><cylinder radius="0.16" length="0.01"/></geometry><material name="base"/></visual>
    <visual><origin xyz="5.30287619362e-18 -0.0866025403784 0.125" rpy="0 -0 0"/><geometry><cylinder radius="0.008" length="0.25"/></geometry><material name="base"/></visual>
    <visual><origin xyz="0.075 0.0433012701892 0.125" rpy="0 -0 0"/><geometry><cylinder radius="0.008" length="0.25"/></geometry><material name="base"/></visual>
    <visual><origin xyz="-0.075 0.0433012701892 0.125" rpy="0 -0 0"/><geometry><cylinder radius="0.008" length="0.25"/></geometry><material name="base"/></visual>
  </link>
  <joint name="leg1_R1" type="revolute">
    <parent link="base"/>
    <child link="leg1_proximal"/>
    <origin xyz="5.30287619362e-18 -0.0866025403784 0.25" rpy="0 0 0"/>
    <axis xyz="5.30287619362e-17 -0.866025403784 -0.5"/>
    <limit lower="-1.57079632679" upper="1.57079632679" effort="1000" velocity="1"/>
  </joint>
  <link name="leg1_proximal">
    <visual><origin xyz="0 0 0" rpy="0 0 0"/><geometry><sphere radius="0.012"/></geometry><material name="joint"/></visual>
    <visual><origin xyz="-0.00747146226807 -0.0038076666328 0.0100024894374" rpy="0.363733996531 -0.609443158895 -0.115550076319"/><geometry><cylinder radius="0.006" length="0.026105238444"/></geometry><material name="leg"/></visual>
    <visual><origin xyz="-0.0219052189978 -0.00821260370517 0.0310295238724" rpy="0.0541235144033 -0.562617536426 -0.0156436719693"/><geometry><cylinder radius="0.006" length="0.026105238444"/></geometry><material name="leg"/></visual>
    <visual><origin xyz="-0.0348461712529 -0.00615604539768 0.0533493649054" rpy="-0.230764487981 -0.475792158702 0.0561924642266"/><geometry><cylinder radius="0.006" length="0.026105238444"/></geometry><material name="leg"/></visual>
    <visual><origin xyz="-0.0454124145232 0.00222185723964 0.0754409522551" rpy="-0.487506047773 -0.359139298307 0.0902285833048"/><geometry><cylinder radius="0.006" length="0.026105238444"/></geometry><material name="leg"/></visual>
    <visual><origin xyz="-0.0528838767913 0.0163501639872 0.0957987807518" rpy="-0.721069858907 -0.222780626972 0.0842905205198"/><geometry><cylinder radius="0.006" length="0.026105238444"/></geometry><material name="leg"/></visual>
    <visual><origin xyz="-0.0567513902507 0.0352660540883 0.113035498026" rpy="-0.940114917571 -0.0754308430878 0.0383352337403"/><geometry><cylinder radius="0.006" length="0.026105238444"/></geometry><material name="leg"/></visual>
  </link>
  <joint name="leg1_R2" type="revolute">
    <parent link="leg1_proximal"/>
    <child link="leg1_distal"/>
    <origin xyz="-0.057735026919 0.0457777113321 0.120710678119" rpy="0 0 0"/>
    <axis xyz="-0.57735026919 -0.408248290464 0.707106781187"/>
    <limit lower="-1.57079632679" upper="1.57079632679" effort="1000" velocity="1"/>
  </joint>
  <link name="leg1_distal">
    <visual><origin xyz="0 0 0" rpy="0 0 0"/><geometry><sphere radius="0.012"/></geometry><material name="joint"/></visual>
    <visual><origin xyz="0.0115498799385 -0.00304019497571 0.00526577216285" rpy="0.523598775598 1.08621631202 0.320723934269"/><geometry><cylinder radius="0.006" length="0.026105238444"/></geometry><material name="rod"/></visual>
    <visual><origin xyz="0.0358298079212 -0.00752232834705 0.0130290548883" rpy="0.523598775598 1.34801569982 0.421711807482"/><geometry><cylinder radius="0.006" length="0.026105238444"/></geometry><material name="rod"/></visual>
    <visual><origin xyz="0.0616025403784 -0.00870968283948 0.0150856131958" rpy="-2.61799387799 1.53177756597 -2.59814729969"/><geometry><cylinder radius="0.006" length="0.026105238444"/></geometry><material name="rod"/></visual>
    <visual><origin xyz="0.0871117081848 -0.00652134220655 0.0112952960353" rpy="-2.61799387799 1.26997817817 -2.44398416459"/><geometry><cylinder radius="0.006" length="0.026105238444"/></geometry><material name="rod"/></visual>
    <visual><origin xyz="0.11061890371 -0.00110643824597 0.00191640725746" rpy="-2.61799387799 1.00817879037 -2.23723387206"/><geometry><cylinder radius="0.006" length="0.026105238444"/></geometry><material name="rod"/></visual>
    <visual><origin xyz="0.130522150427 0.00716601228589 -0.0124118973668" rpy="-2.61799387799 0.74637940257 -1.94129994346"/><geometry><cylinder radius="0.006" length="0.026105238444"/></geometry><material name="rod"/></visual>
  </link>
  <joint name="leg1_tip" type="fixed">
    <parent link="leg1_distal"/>
    <child link="leg1_tip"/>
    <origin xyz="0.139384685012 0.0119573155868 -0.020710678119" rpy="0 0 0"/>
  </joint>
  <link name="leg1_tip">
    <visual><origin xyz="0 0 0" rpy="0 0 0"/><geometry><sphere radius="0.012"/></geometry><material name="joint"/></visual>
  </link>
  <joint name="leg2_R1" type="revolute">
    <parent link="base"/>
    <child link="leg2_proximal"/>
    <origin xyz="0.075 0.0433012701892 0.25" rpy="0 0 0"/>
    <axis xyz="0.75 0.433012701892 -0.5"/>
    <limit lower="-1.57079632679" upper="1.57079632679" effort="1000" velocity="1"/>
  </joint>
  <link name="leg2_proximal">
    <visual><origin xyz="0 0 0" rpy="0 0 0"/><geometry><sphere radius="0.012"/></geometry><material name="joint"/></visual>
    <visual><origin xyz="0.00703326716718 -0.00456664281116 0.0100024894374" rpy="0.428288057182 0.569058935713 0.127038514035"/><geometry><cylinder radius="0.006" length="0.026105238444"/></geometry><material name="leg"/></visual>
    <visual><origin xyz="0.0180649329388 -0.014864174275 0.0310295238724" rpy="0.479385425607 0.311334459834 0.0766703780483"/><geometry><cylinder radius="0.006" length="0.026105238444"/></geometry><material name="leg"/></visual>
    <visual><origin xyz="0.0227543773277 -0.0270996468308 0.0533493649054" rpy="0.522485320747 0.052967838147 0.0141641633012"/><geometry><cylinder radius="0.006" length="0.026105238444"/></geometry><material name="leg"/></visual>
    <visual><origin xyz="0.0207820224485 -0.0404392332441 0.0754409522551" rpy="0.564394277396 -0.205494264875 -0.0597726551519"/><geometry><cylinder radius="0.006" length="0.026105238444"/></geometry><material name="leg"/></visual>
    <visual><origin xyz="0.0122822810267 -0.0539738627454 0.0957987807518" rpy="0.611185639943 -0.463564694526 -0.148645136382"/><geometry><cylinder radius="0.006" length="0.026105238444"/></geometry><material name="leg"/></visual>
    <visual><origin xyz="-0.00216560360632 -0.0667811727014 0.113035498026" rpy="0.672156737682 -0.720494024715 -0.261671737022"/><geometry><cylinder radius="0.006" length="0.026105238444"/></geometry><material name="leg"/></visual>
  </link>
  <joint name="leg2_R2" type="revolute">
    <parent link="leg2_proximal"/>
    <child link="leg2_distal"/>
    <origin xyz="-0.0107771474812 -0.072888855666 0.120710678119" rpy="0 0 0"/>
    <axis xyz="0.642228525188 -0.295875854768 0.707106781187"/>
    <limit lower="-1.57079632679" upper="1.57079632679" effort="1000" velocity="1"/>
  </joint>
  <link name="leg2_distal">
    <visual><origin xyz="0 0 0" rpy="0 0 0"/><geometry><sphere radius="0.012"/></geometry><material name="joint"/></visual>
    <visual><origin xyz="-0.00314205388782 0.0115225869252 0.00526577216285" rpy="-1.14214006321 -0.243109758098 0.156645725004"/><geometry><cylinder radius="0.006" length="0.026105238444"/></geometry><material name="rod"/></visual>
    <visual><origin xyz="-0.0114003765164 0.034790688046 0.0130290548883" rpy="-1.36128151338 -0.402774770745 0.327654051677"/><geometry><cylinder radius="0.006" length="0.026105238444"/></geometry><material name="rod"/></visual>
    <visual><origin xyz="-0.0232584635913 0.0577042063251 0.0150856131958" rpy="-1.61025936112 -0.542771045652 0.563506427566"/><geometry><cylinder radius="0.006" length="0.026105238444"/></geometry><material name="rod"/></visual>
    <visual><origin xyz="-0.0379082060748 0.0787016233584 0.0112952960353" rpy="-1.89920627496 -0.650833336399 0.881071599203"/><geometry><cylinder radius="0.006" length="0.026105238444"/></geometry><material name="rod"/></visual>
    <visual><origin xyz="-0.0543512482264 0.0963519998748 0.00191640725746" rpy="-2.2275673189 -0.712728838497 1.29597219008"/><geometry><cylinder radius="0.006" length="0.026105238444"/></geometry><material name="rod"/></visual>
    <visual><origin xyz="-0.0714670238969 0.109452491883 -0.0124118973668" rpy="-2.57499328616 -0.717349527632 1.82100742691"/><geometry><cylinder radius="0.006" length="0.026105238444"/></geometry><material name="rod"/></visual>
  </link>
  <joint name="leg2_tip" type="fixed">
    <parent link="leg2_distal"/>
    <child link="leg2_tip"/>
    <origin xyz="-0.0800476815652 0.114732020325 -0.020710678119" rpy="0 0 0"/>
  </joint>
  <link name="leg2_tip">
    <visual><origin xyz="0 0 0" rpy="0 0 0"/><geometry><sphere radius="0.012"/></geometry><material name="joint"/></visual>
  </link>
  <joint name="leg3_R1" type="revolute">
    <parent link="base"/>
    <child link="leg3_proximal"/>
    <origin xyz="-0.075 0.0433012701892 0.25" rpy="0 0 0"/>
    <axis xyz="-0.75 0.433012701892 -0.5"/>
    <limit lower="-1.57079632679" upper="1.57079632679" effort="1000" velocity="1"/>
  </joint>
  <link name="leg3_proximal">
    <visual><origin xyz="0 0 0" rpy="0 0 0"/><geometry><sphere radius="0.012"/></geometry><material name="joint"/></visual>
    <visual><origin xyz="0.000438195100888 0.00837430944396 0.0100024894374" rpy="-0.697029149919 0.0335777399037 -0.0122013343458"/><geometry><cylinder radius="0.006" length="0.026105238444"/></geometry><material name="leg"/></visual>
    <visual><origin xyz="0.00384028605901 0.0230767779801 0.0310295238724" rpy="-0.521087222409 0.229070992036 -0.0613204141562"/><geometry><cylinder radius="0.006" length="0.026105238444"/></geometry><material name="leg"/></visual>
    <visual><origin xyz="0.0120917939252 0.0332556922285 0.0533493649054" rpy="-0.328559995807 0.417087866206 -0.0701336524793"/><geometry><cylinder radius="0.006" length="0.026105238444"/></geometry><material name="leg"/></visual>
    <visual><origin xyz="0.0246303920747 0.0382173760045 0.0754409522551" rpy="-0.102538213328 0.588987758501 -0.0311259849374"/><geometry><cylinder radius="0.006" length="0.026105238444"/></geometry><material name="leg"/></visual>
    <visual><origin xyz="0.0406015957646 0.0376236987582 0.0957987807518" rpy="0.176423886731 0.731627893867 0.067730009359"/><geometry><cylinder radius="0.006" length="0.026105238444"/></geometry><material name="leg"/></visual>
    <visual><origin xyz="0.0589169938571 0.0315151186131 0.113035498026" rpy="0.52092766185 0.825836789447 0.232473459214"/><geometry><cylinder radius="0.006" length="0.026105238444"/></geometry><material name="leg"/></visual>
  </link>
  <joint name="leg3_R2" type="revolute">
    <parent link="leg3_proximal"/>
    <child link="leg3_distal"/>
    <origin xyz="0.0685121744002 0.027111144334 0.120710678119" rpy="0 0 0"/>
    <axis xyz="-0.0648782559985 0.704124145232 0.707106781187"/>
    <limit lower="-1.57079632679" upper="1.57079632679" effort="1000" velocity="1"/>
  </joint>
  <link name="leg3_distal">
    <visual><origin xyz="0 0 0" rpy="0 0 0"/><geometry><sphere radius="0.012"/></geometry><material name="joint"/></visual>
    <visual><origin xyz="-0.00840782605066 -0.00848239194953 0.00526577216285" rpy="1.01523117269 -0.699909639879 -0.400580454267"/><geometry><cylinder radius="0.006" length="0.026105238444"/></geometry><material name="rod"/></visual>
    <visual><origin xyz="-0.0244294314047 -0.0272683596989 0.0130290548883" rpy="1.33299028236 -0.622803138941 -0.49592849491"/><geometry><cylinder radius="0.006" length="0.026105238444"/></geometry><material name="rod"/></visual>
    <visual><origin xyz="-0.0383440767871 -0.0489945234856 0.0150856131958" rpy="1.60938070109 -0.5037671341 -0.522714820403"/><geometry><cylinder radius="0.006" length="0.026105238444"/></geometry><material name="rod"/></visual>
    <visual><origin xyz="-0.0492035021101 -0.0721802811519 0.0112952960353" rpy="1.8481887063 -0.35676502115 -0.468824489123"/><geometry><cylinder radius="0.006" length="0.026105238444"/></geometry><material name="rod"/></visual>
    <visual><origin xyz="-0.0562676554838 -0.0952455616289 0.00191640725746" rpy="2.06087291631 -0.193159940962 -0.320217025141"/><geometry><cylinder radius="0.006" length="0.026105238444"/></geometry><material name="rod"/></visual>
    <visual><origin xyz="-0.0590551265301 -0.116618504169 -0.0124118973668" rpy="2.26002562914 -0.0215971082674 -0.0457757783672"/><geometry><cylinder radius="0.006" length="0.026105238444"/></geometry><material name="rod"/></visual>
  </link>
  <joint name="leg3_tip" type="fixed">
    <parent link="leg3_distal"/>
    <child link="leg3_tip"/>
    <origin xyz="-0.0593370034466 -0.126689335912 -0.020710678119" rpy="0 0 0"/>
  </joint>
  <link name="leg3_tip">
    <visual><origin xyz="0 0 0" rpy="0 0 0"/><geometry><sphere radius="0.012"/></geometry><material name="joint"/></visual>
  </link>
  <joint name="platform_joint" type="floating">
    <parent link="base"/>
    <child link="platform"/>
    <origin xyz="0 0 0.3" rpy="0 0 0"/>
  </joint>
  <link name="platform">
    <visual><origin xyz="0 0 0" rpy="0 0 0"/><geometry><sphere radius="0.01"/></geometry><material name="platform"/></visual>
    <visual><origin xyz="0.0329124145232 0.0281384606944 0.05" rpy="-1.57079632679 -0.707360641743 0.707360641743"/><geometry><cylinder radius="0.008" length="0.15"/></geometry><material name="platform"/></visual>
    <visual><origin xyz="-0.0408248290464 0.0144337567297 0.05" rpy="1.57079632679 -0.339836909454 -0.339836909454"/><geometry><cylinder radius="0.008" length="0.15"/></geometry><material name="platform"/></visual>
    <visual><origin xyz="0.0079124145232 -0.0425722174242 0.05" rpy="-1.57079632679 1.38703446065 -1.38703446065"/><geometry><cylinder radius="0.008" length="0.15"/></geometry><material name="platform"/></visual>
  </link>
  <joint name="platform_C1" type="fixed">
    <parent link="platform"/>
    <child link="platform_C1"/>
    <origin xyz="0.0816496580928 -0.0288675134595 0.05" rpy="0 0 0"/>
  </joint>
  <link name="platform_C1"/>
  <joint name="platform_C2" type="fixed">
    <parent link="platform"/>
    <child link="platform_C2"/>
    <origin xyz="-0.0158248290464 0.0851444348484 0.05" rpy="0 0 0"/>
  </joint>
  <link name="platform_C2"/>
  <joint name="platform_C3" type="fixed">
    <parent link="platform"/>
    <child link="platform_C3"/>
    <origin xyz="-0.0658248290464 -0.0562769213889 0.05" rpy="0 0 0"/>
  </joint>
  <link name="platform_C3"/>
  <pkm:closure name="leg1_R3" type="revolute" frame1="leg1_tip" frame2="platform_C1" axis="0.816496580928 -0.288675134595 0.5"/>
  <pkm:closure name="leg2_R3" type="revolute" frame1="leg2_tip" frame2="platform_C2" axis="-0.158248290464 0.851444348484 0.5"/>
  <pkm:closure name="leg3_R3" type="revolute" frame1="leg3_tip" frame2="platform_C3" axis="-0.658248290464 -0.562769213889 0.5"/>
  <pkm:actuated joint="leg1_R1"/>
  <pkm:actuated joint="leg2_R1"/>
  <pkm:actuated joint="leg3_R1"/>
  <pkm:platform link="platform"/>
  <pkm:task coordinates="roll pitch yaw" orientation="rpy"/>
  <pkm:jacobian method="eq12" motion="3R" radius="0.1"/>
</robot>
