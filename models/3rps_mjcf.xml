<!-- 3-RPS parallel mechanism (Liu, Huang, Chetwynd 2011, sec. IV.A) as a MuJoCo model, the same mechanism as
     models/3rps.urdf: platform joint circle a = 250 mm, base joint circle b = 125 mm, reference pose z0 = 636.4 mm,
     theta = 0. Units: m, rad. Layout: the platform hangs on leg 1 (its S joint a ball joint); legs 2 and 3 close on
     it through <connect> constraints (spherical joints); the ball joint is unlimited (limited="false": MuJoCo reads a
     ball's range as a cone angle, and this reader does not carry it over). The geoms give the moving bodies the mass
     MuJoCo requires. Load with platform="platform", task "z theta psi". -->
<mujoco model="3rps_mjcf">
  <compiler angle="radian" autolimits="true"/>
  <default>
    <joint limited="true" range="-1.57079632679 1.57079632679"/>
    <default class="leg">
      <joint type="slide" range="-0.4 0.4"/>
    </default>
    <geom contype="0" conaffinity="0" rgba="0.75 0.75 0.78 1"/>
  </default>
  <worldbody>
    <body name="base">
      <geom type="cylinder" size="0.155 0.005"/>
      <body name="leg1_cylinder" pos="0.108253175473 -0.0625 0">
        <joint name="leg1_R" type="hinge" axis="0.5 0.866025403784 0"/>
        <geom type="sphere" size="0.02"/>
        <body name="leg1_rod">
          <joint name="leg1_P" class="leg" axis="0.166913146187 -0.0963673498824 0.981250903442"/>
          <geom type="capsule" fromto="0 0 0 0.108253175473 -0.0625 0.6364" size="0.01" rgba="0.9 0.6 0.2 1"/>
          <body name="leg1_tip" pos="0.108253175473 -0.0625 0.6364">
            <joint name="leg1_S" type="ball" limited="false"/>
            <geom type="sphere" size="0.025"/>
            <body name="platform" pos="-0.216506350946 0.125 0">
              <geom type="cylinder" size="0.27 0.006" rgba="0.25 0.45 0.8 0.9"/>
              <site name="platform_A2" pos="-0.216506350946 -0.125 0"/>
              <site name="platform_A3" pos="0 0.25 0"/>
            </body>
          </body>
        </body>
      </body>
      <body name="leg2_cylinder" pos="-0.108253175473 -0.0625 0">
        <joint name="leg2_R" type="hinge" axis="0.5 -0.866025403784 0"/>
        <geom type="sphere" size="0.02"/>
        <body name="leg2_rod">
          <joint name="leg2_P" class="leg" axis="-0.166913146187 -0.0963673498824 0.981250903442"/>
          <geom type="capsule" fromto="0 0 0 -0.108253175473 -0.0625 0.6364" size="0.01" rgba="0.9 0.6 0.2 1"/>
          <body name="leg2_tip" pos="-0.108253175473 -0.0625 0.6364">
            <geom type="sphere" size="0.025"/>
          </body>
        </body>
      </body>
      <body name="leg3_cylinder" pos="0 0.125 0">
        <joint name="leg3_R" type="hinge" axis="-1 0 0"/>
        <geom type="sphere" size="0.02"/>
        <body name="leg3_rod">
          <joint name="leg3_P" class="leg" axis="0 0.192734699765 0.981250903442"/>
          <geom type="capsule" fromto="0 0 0 0 0.125 0.6364" size="0.01" rgba="0.9 0.6 0.2 1"/>
          <body name="leg3_tip" pos="0 0.125 0.6364">
            <geom type="sphere" size="0.025"/>
          </body>
        </body>
      </body>
    </body>
  </worldbody>
  <equality>
    <connect name="leg2_S" body1="leg2_tip" body2="platform" anchor="0 0 0"/>
    <connect name="leg3_S" body1="leg3_tip" body2="platform" anchor="0 0 0"/>
  </equality>
  <actuator>
    <position name="m1" joint="leg1_P"/>
    <position name="m2" joint="leg2_P"/>
    <position name="m3" joint="leg3_P"/>
  </actuator>
</mujoco>
