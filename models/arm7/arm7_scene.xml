<!-- hpn's arm7 world as seen by a camera (docs/method.md §7): the Franka-like arm whose
     joints arm7's state z holds (the Panda's link offsets 0.333, 0.316, 0.0825, 0.384,
     0.088, 0.107 m and joint ranges, as the stack scene's arm), with a hand, on a floor
     before backdrop walls. Only for rendering: arm7's physics is its own f, not MuJoCo's,
     so this file has no actuators and its masses do not matter. The materials robot,
     floor and backdrop, the light "key" and the cameras cam0 / cam1 are where the
     renderer applies the nuisance c. -->
<mujoco model="hpn_arm7_scene">
  <compiler angle="radian" autolimits="true"/>
  <visual>
    <global offwidth="640" offheight="480"/>
    <quality shadowsize="1024" offsamples="0"/>
    <headlight ambient="0.25 0.25 0.25" diffuse="0.2 0.2 0.2" specular="0 0 0"/>
  </visual>
  <asset>
    <material name="robot" rgba="0.92 0.92 0.95 1" specular="0.3"/>
    <material name="floor" rgba="0.55 0.45 0.35 1" specular="0"/>
    <material name="backdrop" rgba="0.35 0.4 0.5 1" specular="0"/>
  </asset>
  <default>
    <geom contype="0" conaffinity="0" material="robot"/>
  </default>
  <worldbody>
    <light name="key" directional="true" pos="0.5 -0.5 2" dir="-0.3 0.3 -1" diffuse="0.8 0.8 0.8"/>
    <geom name="floor" type="plane" size="2 2 0.05" material="floor"/>
    <geom name="backdrop_back" type="box" size="0.01 2 1.2" pos="-1.2 0 1.2" material="backdrop"/>
    <geom name="backdrop_left" type="box" size="2 0.01 1.2" pos="0.4 1.8 1.2" material="backdrop"/>
    <geom name="backdrop_right" type="box" size="2 0.01 1.2" pos="0.4 -1.8 1.2" material="backdrop"/>
    <camera name="cam0" pos="1.45 -0.85 1.0" xyaxes="0.547 0.837 0 -0.279 0.183 0.943"/>
    <camera name="cam1" pos="1.2 1.2 0.8" xyaxes="-0.753 0.659 0 -0.141 -0.161 0.977"/>
    <body name="link0">
      <geom type="cylinder" size="0.08 0.07" pos="0 0 0.07"/>
      <body name="link1" pos="0 0 0.333">
        <joint name="joint1" axis="0 0 1" range="-2.8973 2.8973"/>
        <geom type="capsule" size="0.06" fromto="0 0 -0.2 0 0 0"/>
        <body name="link2" quat="1 -1 0 0">
          <joint name="joint2" axis="0 0 1" range="-1.7628 1.7628"/>
          <geom type="capsule" size="0.06" fromto="0 0 0 0 -0.316 0"/>
          <body name="link3" pos="0 -0.316 0" quat="1 1 0 0">
            <joint name="joint3" axis="0 0 1" range="-2.8973 2.8973"/>
            <geom type="capsule" size="0.055" fromto="0 0 -0.1 0.0825 0 0"/>
            <body name="link4" pos="0.0825 0 0" quat="1 1 0 0">
              <joint name="joint4" axis="0 0 1" range="-3.0718 -0.0698"/>
              <geom type="capsule" size="0.055" fromto="0 0 0 -0.0825 0.1 0"/>
              <body name="link5" pos="-0.0825 0.384 0" quat="1 -1 0 0">
                <joint name="joint5" axis="0 0 1" range="-2.8973 2.8973"/>
                <geom type="capsule" size="0.05" fromto="0 0.08 -0.25 0 0 0"/>
                <body name="link6" quat="1 1 0 0">
                  <joint name="joint6" axis="0 0 1" range="-0.0175 3.7525"/>
                  <geom type="capsule" size="0.045" fromto="0 0 0 0.088 0 0"/>
                  <body name="link7" pos="0.088 0 0" quat="1 1 0 0">
                    <joint name="joint7" axis="0 0 1" range="-2.8973 2.8973"/>
                    <geom type="cylinder" size="0.04 0.03" pos="0 0 0.06"/>
                    <body name="hand" pos="0 0 0.107" quat="0.9238795 0 0 -0.3826834">
                      <!-- An asymmetric hand with coloured fingertips, so the wrist's roll shows. -->
                      <geom type="box" size="0.02 0.09 0.025" pos="0 0 0.03"/>
                      <geom type="box" size="0.01 0.01 0.03" pos="0 0.07 0.08" rgba="0.9 0.5 0.1 1"/>
                      <geom type="box" size="0.01 0.01 0.03" pos="0 -0.07 0.08" rgba="0.2 0.3 0.8 1"/>
                    </body>
                  </body>
                </body>
              </body>
            </body>
          </body>
        </body>
      </body>
    </body>
  </worldbody>
</mujoco>
