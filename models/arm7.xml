<!-- A 7-DOF anthropomorphic arm written for mcnn (shoulder yaw-pitch-roll, elbow, wrist roll-pitch-roll),
     sized like a human or SARCOS-class arm: upper arm 0.30 m, forearm 0.28 m, 8.6 kg in all.
     Used by `mcnn dataset inverse-dynamics` (torques from mj_inverse). Joint damping and rotor armature
     are part of the dynamics; contacts are off. Released with mcnn under its licence. -->
<mujoco model="mcnn_arm7">
  <compiler angle="radian" autolimits="true"/>
  <option timestep="0.002" gravity="0 0 -9.81">
    <flag contact="disable"/>
  </option>
  <default>
    <joint damping="0.4" armature="0.02" limited="true"/>
    <geom type="capsule" density="0" rgba="0.7 0.7 0.75 1"/>
  </default>
  <worldbody>
    <body name="base" pos="0 0 0.8">
      <geom type="cylinder" size="0.08 0.05" rgba="0.3 0.3 0.3 1"/>
      <body name="shoulder_yaw_link" pos="0 0 0.1">
        <joint name="shoulder_yaw" axis="0 0 1" range="-2.6 2.6"/>
        <inertial pos="0 0 0.03" mass="1.8" diaginertia="0.008 0.008 0.006"/>
        <geom fromto="0 0 0 0 0 0.08" size="0.06"/>
        <body name="shoulder_pitch_link" pos="0 0 0.08">
          <joint name="shoulder_pitch" axis="0 1 0" range="-2.0 2.0"/>
          <inertial pos="0.01 0 0.06" mass="1.2" diaginertia="0.004 0.004 0.003"/>
          <geom fromto="0 0 0 0 0 0.1" size="0.05"/>
          <body name="upper_arm" pos="0 0 0.1">
            <joint name="upper_arm_roll" axis="0 0 1" range="-2.8 2.8"/>
            <inertial pos="0 0.01 0.12" mass="2.1" diaginertia="0.02 0.02 0.004"/>
            <geom fromto="0 0 0 0 0 0.2" size="0.045"/>
            <body name="forearm" pos="0 0 0.2">
              <joint name="elbow" axis="0 1 0" range="-0.2 2.4"/>
              <inertial pos="0 0 0.1" mass="1.5" diaginertia="0.012 0.012 0.002"/>
              <geom fromto="0 0 0 0 0 0.2" size="0.04"/>
              <body name="forearm_roll_link" pos="0 0 0.2">
                <joint name="forearm_roll" axis="0 0 1" range="-2.8 2.8"/>
                <inertial pos="0 0.005 0.03" mass="0.8" diaginertia="0.002 0.002 0.0008"/>
                <geom fromto="0 0 0 0 0 0.08" size="0.035"/>
                <body name="wrist" pos="0 0 0.08">
                  <joint name="wrist_pitch" axis="0 1 0" range="-1.6 1.6"/>
                  <inertial pos="0 0 0.03" mass="0.6" diaginertia="0.0008 0.0008 0.0005"/>
                  <geom fromto="0 0 0 0 0 0.05" size="0.03"/>
                  <body name="hand" pos="0 0 0.05">
                    <joint name="wrist_roll" axis="0 0 1" range="-2.8 2.8"/>
                    <inertial pos="0.02 0.01 0.06" mass="0.6" diaginertia="0.0012 0.001 0.0006"/>
                    <geom type="box" pos="0.02 0 0.06" size="0.04 0.015 0.06" rgba="0.8 0.6 0.5 1"/>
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
