<!-- A 4-DOF arm with a parallel gripper, written for mcnn's plant suite (examples/suite/): base yaw
     about z, then shoulder, elbow and wrist pitch about the rotated y axis. Links 0.30 / 0.25 / 0.10 m,
     1.2 / 0.8 / 0.4 kg, a 0.3 kg gripper with two fixed fingers, and a `payload` body between the
     fingers that weighs 1 g until an experiment's `changes` gives it a mass (an object picked up).
     Joint damping 0.1 N·m·s/rad, armature 0.02 kg·m². Contacts are off. Released with mcnn under its
     licence. -->
<mujoco model="mcnn_arm4_gripper">
  <compiler angle="radian" autolimits="true"/>
  <option timestep="0.001" gravity="0 0 -9.81" integrator="RK4">
    <flag contact="disable"/>
  </option>
  <default>
    <joint type="hinge" axis="0 1 0" damping="0.1" armature="0.02" limited="true"/>
    <geom type="capsule" rgba="0.7 0.7 0.75 1" mass="0"/>
  </default>
  <worldbody>
    <geom type="cylinder" pos="0 0 0.35" size="0.06 0.35" rgba="0.3 0.3 0.3 1"/>
    <body name="turret" pos="0 0 0.72">
      <joint name="base_yaw" axis="0 0 1" range="-3.0 3.0"/>
      <inertial pos="0 0 0.03" mass="0.8" diaginertia="0.002 0.002 0.002"/>
      <geom type="cylinder" size="0.055 0.03"/>
      <body name="upper_arm" pos="0 0 0.05">
        <joint name="shoulder" range="-2.6 2.6"/>
        <inertial pos="0.15 0 0" mass="1.2" diaginertia="0.0006 0.0093 0.0093"/>
        <geom fromto="0 0 0 0.30 0 0" size="0.035"/>
        <body name="forearm" pos="0.30 0 0">
          <joint name="elbow" range="-2.6 2.6"/>
          <inertial pos="0.125 0 0" mass="0.8" diaginertia="0.0003 0.0043 0.0043"/>
          <geom fromto="0 0 0 0.25 0 0" size="0.03"/>
          <body name="wrist_link" pos="0.25 0 0">
            <joint name="wrist" range="-2.0 2.0"/>
            <inertial pos="0.05 0 0" mass="0.4" diaginertia="0.0001 0.0004 0.0004"/>
            <geom fromto="0 0 0 0.10 0 0" size="0.025"/>
            <body name="gripper" pos="0.10 0 0">
              <inertial pos="0.03 0 0" mass="0.3" diaginertia="0.0002 0.0002 0.0002"/>
              <geom type="box" pos="0.01 0 0" size="0.01 0.04 0.02" rgba="0.4 0.4 0.45 1"/>
              <geom type="box" pos="0.05 0.035 0" size="0.03 0.005 0.015" rgba="0.4 0.4 0.45 1"/>
              <geom type="box" pos="0.05 -0.035 0" size="0.03 0.005 0.015" rgba="0.4 0.4 0.45 1"/>
              <body name="payload" pos="0.05 0 0">
                <inertial pos="0 0 0" mass="0.001" diaginertia="1e-7 1e-7 1e-7"/>
                <geom type="box" size="0.025 0.025 0.025" rgba="0.8 0.3 0.2 1"/>
              </body>
            </body>
          </body>
        </body>
      </body>
    </body>
  </worldbody>
</mujoco>
