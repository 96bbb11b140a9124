<!-- A 3-DOF vertical planar arm written for mcnn's plant suite (examples/suite/): shoulder, elbow and
     wrist pitch about the world y axis, so that gravity loads every joint. Links 0.35 / 0.30 / 0.15 m,
     1.5 / 1.0 / 0.5 kg (uniform capsules); joint damping 0.1 N·m·s/rad, rotor armature 0.02 kg·m².
     The largest static gravity torques (arm horizontal) are ≈ 11 / 4.5 / 0.4 N·m; the suite's effort
     limits are about twice that. Contacts are off. Released with mcnn under its licence. -->
<mujoco model="mcnn_arm3_vertical">
  <compiler angle="radian" autolimits="true"/>
  <option timestep="0.001" gravity="0 0 -9.81" integrator="RK4">
    <flag contact="disable"/>
  </option>
  <default>
    <joint type="hinge" axis="0 1 0" damping="0.1" armature="0.02" limited="true"/>
    <geom type="capsule" rgba="0.7 0.7 0.75 1"/>
  </default>
  <worldbody>
    <geom type="box" pos="0 0 0.4" size="0.05 0.05 0.4" rgba="0.3 0.3 0.3 1" mass="0"/>
    <body name="upper_arm" pos="0 0 0.85">
      <joint name="shoulder" range="-3.0 3.0"/>
      <inertial pos="0.175 0 0" mass="1.5" diaginertia="0.0008 0.0161 0.0161"/>
      <geom fromto="0 0 0 0.35 0 0" size="0.035" mass="0"/>
      <body name="forearm" pos="0.35 0 0">
        <joint name="elbow" range="-2.6 2.6"/>
        <inertial pos="0.15 0 0" mass="1.0" diaginertia="0.0004 0.0078 0.0078"/>
        <geom fromto="0 0 0 0.30 0 0" size="0.03" mass="0"/>
        <body name="hand" pos="0.30 0 0">
          <joint name="wrist" range="-2.0 2.0"/>
          <inertial pos="0.075 0 0" mass="0.5" diaginertia="0.0001 0.0010 0.0010"/>
          <geom fromto="0 0 0 0.15 0 0" size="0.025" mass="0"/>
        </body>
      </body>
    </body>
  </worldbody>
</mujoco>
