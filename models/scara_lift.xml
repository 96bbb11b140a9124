<!-- A SCARA-like arm as a user would describe it, written for mcnn to exercise a model with its own
     actuators: a vertical lift (slide joint, 3.8 kg carried against gravity), a shoulder and an elbow
     about the vertical axis (no gravity load). The effort limits come from the actuators (docs/model.md
     §9.2, "Effort limits from a MuJoCo model"): 60 N, 8 N·m and 3 N·m; mcnn switches the actuators off
     and applies the force itself. Released with mcnn under its licence. -->
<mujoco model="mcnn_scara_lift">
  <compiler angle="radian" autolimits="true"/>
  <option timestep="0.002" gravity="0 0 -9.81"/>
  <worldbody>
    <light pos="0 0 3" dir="0 0 -1" diffuse="0.8 0.8 0.8"/>
    <geom type="plane" size="2 2 0.1" rgba="0.35 0.4 0.45 1"/>
    <body name="carriage" pos="0 0 0.5">
      <joint name="lift" type="slide" axis="0 0 1" range="-0.3 0.3" damping="5"/>
      <geom type="cylinder" size="0.05 0.05" mass="2" rgba="0.3 0.3 0.3 1"/>
      <body name="upper_arm" pos="0 0 0.06">
        <joint name="shoulder" type="hinge" axis="0 0 1" damping="0.2"/>
        <geom type="capsule" fromto="0 0 0 0.4 0 0" size="0.03" mass="1.2" rgba="0.85 0.45 0.15 1"/>
        <body name="forearm" pos="0.4 0 0">
          <joint name="elbow" type="hinge" axis="0 0 1" range="-2.5 2.5" damping="0.1"/>
          <geom type="capsule" fromto="0 0 0 0.3 0 0" size="0.025" mass="0.6" rgba="0.15 0.45 0.85 1"/>
        </body>
      </body>
    </body>
  </worldbody>
  <actuator>
    <motor name="lift_motor" joint="lift" ctrlrange="-60 60"/>
    <motor name="shoulder_motor" joint="shoulder" ctrlrange="-4 4" gear="2"/>
    <position name="elbow_servo" joint="elbow" kp="20" forcerange="-3 3"/>
  </actuator>
</mujoco>
