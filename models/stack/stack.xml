<!-- hpn's stack world (docs/method.md §6): a Franka-like 7-DoF arm with a parallel gripper
     on a table, and two 4 cm cubes. Kinematics follow the Panda's (link offsets 0.333,
     0.316, 0.0825, 0.384, 0.088, 0.107 m; its joint and velocity limits); links are
     capsules, not meshes, so the file stands alone. Joints are driven by velocity
     servos (the action is a joint velocity), the fingers by one position servo each
     (the gripper command is the opening as a fraction of 8 cm). hpn cancels gravity on
     the arm's joints, as the real arm's controller does, so a = 0 holds the arm still.
     Only the hand, the fingers, the cubes and the table collide. The materials robot,
     floor and backdrop, the light "key" and the cameras cam0 / cam1 are where the
     renderer applies the nuisance c (docs/method.md §7); none of them touches the physics. -->
<mujoco model="hpn_stack">
  <compiler angle="radian" autolimits="true"/>
  <option timestep="0.002" integrator="Euler" cone="elliptic" impratio="10"/>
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
    <joint damping="0.5" armature="0.1"/>
    <geom contype="0" conaffinity="0" material="robot"/>
    <default class="collide">
      <geom contype="1" conaffinity="1" condim="4" friction="1.0 0.02 0.001" solref="0.01 1" solimp="0.95 0.99 0.001"/>
    </default>
    <default class="pad">
      <geom contype="1" conaffinity="1" condim="4" friction="1.5 0.02 0.001" solref="0.01 1" solimp="0.95 0.99 0.001" rgba="0.2 0.2 0.2 1"/>
    </default>
  </default>
  <worldbody>
    <light name="key" directional="true" pos="0.5 -0.5 1.5" dir="-0.3 0.3 -1" diffuse="0.8 0.8 0.8"/>
    <geom name="table" class="collide" type="plane" size="1.2 1.2 0.05" material="floor"/>
    <geom name="backdrop_back" type="box" size="0.01 1.5 0.8" pos="-0.9 0 0.8" material="backdrop"/>
    <geom name="backdrop_left" type="box" size="1.5 0.01 0.8" pos="0.3 1.4 0.8" material="backdrop"/>
    <geom name="backdrop_right" type="box" size="1.5 0.01 0.8" pos="0.3 -1.4 0.8" material="backdrop"/>
    <camera name="cam0" pos="1.55 -0.75 0.95" xyaxes="0.514 0.857 0 -0.371 0.223 0.901"/>
    <camera name="cam1" pos="1.3 1.0 0.8" xyaxes="-0.707 0.707 0 -0.256 -0.256 0.932"/>
    <body name="link0">
      <geom type="cylinder" size="0.07 0.07" pos="0 0 0.07"/>
      <body name="link1" pos="0 0 0.333">
        <inertial pos="0 0 -0.1" mass="2.7" diaginertia="0.02 0.02 0.006"/>
        <joint name="joint1" axis="0 0 1" range="-2.8973 2.8973"/>
        <geom type="capsule" size="0.06" fromto="0 0 -0.2 0 0 0"/>
        <body name="link2" quat="1 -1 0 0">
          <inertial pos="0 -0.1 0" mass="2.7" diaginertia="0.02 0.006 0.02"/>
          <joint name="joint2" axis="0 0 1" range="-1.7628 1.7628"/>
          <geom type="capsule" size="0.06" fromto="0 0 0 0 -0.316 0"/>
          <body name="link3" pos="0 -0.316 0" quat="1 1 0 0">
            <inertial pos="0.04 0 -0.05" mass="2.4" diaginertia="0.015 0.015 0.005"/>
            <joint name="joint3" axis="0 0 1" range="-2.8973 2.8973"/>
            <geom type="capsule" size="0.055" fromto="0 0 -0.1 0.0825 0 0"/>
            <body name="link4" pos="0.0825 0 0" quat="1 1 0 0">
              <inertial pos="-0.04 0.05 0" mass="2.4" diaginertia="0.015 0.005 0.015"/>
              <joint name="joint4" axis="0 0 1" range="-3.0718 -0.0698"/>
              <geom type="capsule" size="0.055" fromto="0 0 0 -0.0825 0.1 0"/>
              <body name="link5" pos="-0.0825 0.384 0" quat="1 -1 0 0">
                <inertial pos="0 0.04 -0.1" mass="3.0" diaginertia="0.03 0.03 0.005"/>
                <joint name="joint5" axis="0 0 1" range="-2.8973 2.8973"/>
                <geom type="capsule" size="0.05" fromto="0 0.08 -0.25 0 0 0"/>
                <body name="link6" quat="1 1 0 0">
                  <inertial pos="0.06 0 0" mass="1.5" diaginertia="0.004 0.004 0.004"/>
                  <joint name="joint6" axis="0 0 1" range="-0.0175 3.7525"/>
                  <geom type="capsule" size="0.045" fromto="0 0 0 0.088 0 0"/>
                  <body name="link7" pos="0.088 0 0" quat="1 1 0 0">
                    <inertial pos="0 0 0.08" mass="0.5" diaginertia="0.002 0.002 0.002"/>
                    <joint name="joint7" axis="0 0 1" range="-2.8973 2.8973"/>
                    <geom type="cylinder" size="0.04 0.03" pos="0 0 0.06"/>
                    <body name="hand" pos="0 0 0.107" quat="0.9238795 0 0 -0.3826834">
                      <inertial pos="0 0 0.03" mass="0.7" diaginertia="0.002 0.0005 0.002"/>
                      <geom name="hand" class="collide" type="box" size="0.02 0.09 0.025" pos="0 0 0.03"/>
                      <site name="grip" pos="0 0 0.0934" size="0.005"/>
                      <body name="left_finger" pos="0 0 0.0584">
                        <inertial pos="0 0.01 0.02" mass="0.05" diaginertia="1e-5 1e-5 1e-5"/>
                        <joint name="finger_left" type="slide" axis="0 1 0" range="0 0.04" damping="2" armature="0.01"/>
                        <geom name="left_pad" class="pad" type="box" size="0.009 0.005 0.022" pos="0 0.005 0.023"/>
                      </body>
                      <body name="right_finger" pos="0 0 0.0584" quat="0 0 0 1">
                        <inertial pos="0 0.01 0.02" mass="0.05" diaginertia="1e-5 1e-5 1e-5"/>
                        <joint name="finger_right" type="slide" axis="0 1 0" range="0 0.04" damping="2" armature="0.01"/>
                        <geom name="right_pad" class="pad" type="box" size="0.009 0.005 0.022" pos="0 0.005 0.023"/>
                      </body>
                    </body>
                  </body>
                </body>
              </body>
            </body>
          </body>
        </body>
      </body>
    </body>
    <body name="cube_a" pos="0.5 0.1 0.02">
      <freejoint name="cube_a"/>
      <geom name="cube_a" class="collide" type="box" size="0.02 0.02 0.02" mass="0.05" rgba="0.85 0.2 0.2 1"/>
    </body>
    <body name="cube_b" pos="0.5 -0.1 0.02">
      <freejoint name="cube_b"/>
      <geom name="cube_b" class="collide" type="box" size="0.02 0.02 0.02" mass="0.05" rgba="0.2 0.6 0.25 1"/>
    </body>
  </worldbody>
  <contact>
    <exclude body1="hand" body2="left_finger"/>
    <exclude body1="hand" body2="right_finger"/>
    <exclude body1="left_finger" body2="right_finger"/>
  </contact>
  <actuator>
    <velocity name="joint1" joint="joint1" kv="60" ctrlrange="-2.175 2.175" forcerange="-87 87"/>
    <velocity name="joint2" joint="joint2" kv="60" ctrlrange="-2.175 2.175" forcerange="-87 87"/>
    <velocity name="joint3" joint="joint3" kv="50" ctrlrange="-2.175 2.175" forcerange="-87 87"/>
    <velocity name="joint4" joint="joint4" kv="50" ctrlrange="-2.175 2.175" forcerange="-87 87"/>
    <velocity name="joint5" joint="joint5" kv="20" ctrlrange="-2.61 2.61" forcerange="-12 12"/>
    <velocity name="joint6" joint="joint6" kv="20" ctrlrange="-2.61 2.61" forcerange="-12 12"/>
    <velocity name="joint7" joint="joint7" kv="10" ctrlrange="-2.61 2.61" forcerange="-12 12"/>
    <position name="finger_left" joint="finger_left" kp="400" ctrlrange="0 0.04" forcerange="-15 15"/>
    <position name="finger_right" joint="finger_right" kp="400" ctrlrange="0 0.04" forcerange="-15 15"/>
  </actuator>
</mujoco>
