<!--
  The iCub right arm holding a tray with a rolling ball: the task of the thesis's Appendix B and C
  (docs/model.md §6), written for mcnn from the published data of the legacy iCub Gazebo model.

  Sources and choices (docs/model.md §6.2):
  - Bodies, poses in the parent, joint axes, limits, masses, centres of mass and inertias are the
    published values of the legacy iCub Gazebo model (right arm, torso locked at 0, root frame 0.63 m
    above the ground, gravity −z). Link inertias are the model's own 0.01·I simplification.
    Published joint efforts (N·m): shoulder 84/84/34, elbow 20, wrist prosup/pitch/yaw 0.45/0.65/0.65;
    MuJoCo 2.2.2 has no per-joint force range, so the wrist efforts are applied by the plant
    (`effort_limit` in the experiment files) and the held joints are driven by the plant's PD.
  - CALIBRATION, not published: the wrist joints carry a MuJoCo armature (effective motor/transmission
    inertia) of 0.22 / 0.067 / 0.21 kg·m² (prosup / yaw / pitch) and a damping of 0.1 N·m·s/rad
    instead of the published 1. With the literal 0.01·I inertias the sampled 50 Hz PID loop chatters
    and the joints drift onto their limits, unlike the original runs; these values give torque and
    error magnitudes of the order logged in them (docs/model.md §6.2). Change the class "wrist" below to try others.
  - The tray (0.3 × 0.3 × 0.01 m, 0.1 kg, as the thesis's 9e−4 m³ table top) has a 2.5 cm rim and
    sits on a post gripped 6 cm along the hand's x axis. Its orientation in the hand makes it level
    (normal = world +z) at the hold pose of docs/model.md §6.1 (shoulder pitch/roll/yaw, elbow = −0.9, 0.1, −0.1,
    1.14 rad; wrist at 0). CALIBRATION: where the original tray sat in the hand is not published; its
    centre is placed 5.4 cm forward, 8.1 cm inboard and 10.6 cm above the wrist centre (world frame,
    hold pose) so that the wrist pitch carries almost no gravity load, as in the original (its
    PID-only pitch error is 0.002 rad, Table B.3), while yaw carries ≈ 0.17 N·m. Holding torques at
    the hold pose, tray and hand included: prosup ≈ −0.03, yaw ≈ −0.17, pitch ≈ 0.00 N·m.
    tests/plants/icub_model_test.cpp checks the level tray and these loads.
  - The ball: 0.01 kg, radius 0.025 m (thesis: 6.54e−5 m³). MuJoCo has one friction coefficient per
    geom, no static/dynamic split: 0.01 for ball and tray (thesis: ball 0.02/0.01, table 0.01/0.01).
    The ball waits on the floor, away from the robot, until the plant drops it onto the tray
    (`dropped_body` in the experiment files: at t = 5 s and again whenever it falls off).
  Licence: this file is part of mcnn (same licence as the project). The iCub model data it transcribes
  are published by the iCub project (robotology) under a free licence; see docs/model.md §6.2 for the table.
-->
<mujoco model="icub_right_arm_tray">
  <compiler angle="radian" autolimits="true"/>
  <option timestep="0.001" gravity="0 0 -9.81" integrator="Euler"/>
  <default>
    <joint type="hinge" damping="1"/>
    <geom contype="0" conaffinity="0" rgba="0.75 0.75 0.8 1"/>
    <default class="wrist">
      <joint damping="0.1"/>
    </default>
    <default class="collide">
      <geom contype="1" conaffinity="1" condim="3" friction="0.01 0.005 0.0001"/>
    </default>
  </default>
  <visual>
    <global offwidth="640" offheight="480"/>
  </visual>
  <worldbody>
    <light pos="0 0 2" dir="0 0 -1"/>
    <!-- The view mcnn render uses by default: the tray from 0.95 m, azimuth 135°, elevation −35°. -->
    <camera name="tray_view" pos="0.2303 -0.5203 1.3849" xyaxes="0.7071 0.7071 0 -0.4056 0.4056 0.8192"/>
    <geom name="floor" class="collide" type="plane" size="2 2 0.1" rgba="0.85 0.85 0.85 1"/>
    <body name="root" pos="0 0 0.63">
      <geom type="box" size="0.04 0.08 0.03" rgba="0.3 0.3 0.35 1"/>
      <body name="chest" pos="-0.00549988 1.45945e-08 0.032" quat="-3.53554e-06 1.65916e-06 0.707108 0.707105">
        <inertial pos="0.00222898 0.075 0" mass="4.81" fullinertia="0.07472 0.08145 0.01306 -3.6e-06 -4.705e-05 0.004567"/>
        <geom type="box" pos="0 0.08 0" size="0.06 0.08 0.05" rgba="0.3 0.3 0.35 1"/>
        <body name="r_shoulder_1" pos="0.00524978 0.1433 0.110259" quat="0.560985 -0.430461 -0.430458 0.560986">
          <joint name="r_shoulder_pitch" axis="-1.21459e-06 1 -3.85699e-06" range="-1.65806 0.0872665"/>
          <inertial pos="5e-06 0.0187 0.00119" mass="0.189" fullinertia="0.01 0.01 0.01 2.1e-08 -1e-09 4.22e-06"/>
          <geom type="sphere" size="0.03"/>
          <body name="r_shoulder_2" quat="-0.499998 0.500001 -0.499999 0.500003">
            <joint name="r_shoulder_roll" axis="3.69422e-06 -1 5.13352e-13" range="0 2.80649"/>
            <inertial pos="-9.4e-05 -0.00627 -0.0166" mass="0.179" fullinertia="0.01 0.01 0.01 -4.53e-07 2.03e-07 2.07e-05"/>
            <body name="r_shoulder_3" quat="2.0829e-06 0.793351 0.608765 1.59827e-06">
              <joint name="r_shoulder_yaw" axis="1.49375e-13 2.59732e-06 -1" range="-0.645772 1.74533"/>
              <inertial pos="0.00553932 -2.47652e-05 0.0493895" mass="0.155" fullinertia="0.01 0.01 0.01 3.56977e-07 -3.95372e-06 -6.5128e-06"/>
              <body name="r_upper_arm" pos="0.0150001 -1.40639e-07 0.0680001">
                <!-- r_arm_ft_sensor: a fixed joint in the published model, so no joint here -->
                <inertial pos="-0.00015906 8.28733e-05 0.0298828" mass="0.729" fullinertia="0.01 0.01 0.01 -1.08e-06 -2.29e-06 3.57e-06"/>
                <geom type="capsule" fromto="-0.015 0 -0.068 0 0 0.084" size="0.03"/>
                <body name="r_elbow_1" pos="-4.95801e-08 -2.23643e-07 0.0842798" quat="-1.43433e-14 5.09805e-07 1 2.62546e-06">
                  <joint name="r_elbow" axis="-3.06312e-12 1 -5.18329e-17" range="0.0959931 1.85005"/>
                  <inertial pos="0.0013 -0.00371 0.00105" mass="0.1" fullinertia="0.01 0.01 0.01 -5.02e-07 -3.99e-07 -3.71e-07"/>
                  <geom type="sphere" size="0.028"/>
                  <body name="r_forearm" pos="0.015 -5.5098e-08 -2.18664e-09" quat="-0.499998 -0.499998 0.500002 0.500002">
                    <joint name="r_wrist_prosup" class="wrist" axis="-1.04601e-11 1 3.47912e-06" range="-0.872665 0.872665" armature="0.22"/>
                    <inertial pos="-0.000347 -0.066 -0.00476" mass="0.525" fullinertia="0.01 0.01 0.01 5.66e-06 1.4e-06 1.82e-05"/>
                    <geom type="capsule" fromto="0 0 0 0 -0.1373 0" size="0.025"/>
                    <body name="r_wrist_1" pos="-3.56614e-07 -0.1373 -4.6867e-07" quat="0.499996 0.500002 0.500002 0.499999">
                      <joint name="r_wrist_pitch" class="wrist" axis="2.31608e-07 1 -1.99999e-06" range="-1.13446 0.174533" armature="0.21"/>
                      <inertial pos="0 0 0" mass="0.1" diaginertia="0.01 0.01 0.01"/>
                      <body name="r_hand" quat="7.78195e-07 -5.0234e-07 2.1732e-06 1">
                        <joint name="r_wrist_yaw" class="wrist" axis="-1.51463e-06 2.34642e-06 1" range="-0.436332 0.436332" armature="0.067"/>
                        <inertial pos="0.07023 -0.00805 0.007" mass="0.213" fullinertia="0.01 0.01 0.01 1.26e-05 -6.08e-06 1.76e-05"/>
                        <geom type="box" pos="0.045 0 0" size="0.045 0.012 0.03" rgba="0.9 0.75 0.6 1"/>
                        <!-- the post (visual only), from the grip point 0.06 m along x to the underside of the tray -->
                        <geom name="post" type="capsule" fromto="0.06 0 0 0.078201 -0.045349 0.102198" size="0.008" rgba="0.4 0.4 0.4 1"/>
                        <body name="tray" pos="0.082475 -0.054120 0.104390" quat="0.191944 -0.127194 0.611727 -0.756815">
                          <inertial pos="0 0 -0.005" mass="0.1" diaginertia="0.00075083 0.00075083 0.0015"/>
                          <site name="tray_surface" pos="0 0 0" size="0.005"/>
                          <geom name="tray_top" class="collide" type="box" pos="0 0 -0.005" size="0.15 0.15 0.005" rgba="0.55 0.35 0.2 1"/>
                          <geom name="rim_px" class="collide" type="box" pos="0.1475 0 0.0125" size="0.0025 0.15 0.0125" rgba="0.45 0.28 0.15 1"/>
                          <geom name="rim_nx" class="collide" type="box" pos="-0.1475 0 0.0125" size="0.0025 0.15 0.0125" rgba="0.45 0.28 0.15 1"/>
                          <geom name="rim_py" class="collide" type="box" pos="0 0.1475 0.0125" size="0.15 0.0025 0.0125" rgba="0.45 0.28 0.15 1"/>
                          <geom name="rim_ny" class="collide" type="box" pos="0 -0.1475 0.0125" size="0.15 0.0025 0.0125" rgba="0.45 0.28 0.15 1"/>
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
    </body>
    <body name="ball" pos="1 0 0.025">
      <freejoint name="ball"/>
      <geom name="ball" class="collide" type="sphere" size="0.025" mass="0.01" rgba="0.9 0.1 0.1 1"/>
    </body>
  </worldbody>
</mujoco>
