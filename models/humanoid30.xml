<!-- A 30-joint humanoid written for mcnn, held upright: the pelvis is fixed to the world 1.05 m above
     the floor and the legs swing free (no contacts), so every joint tracks its own reference against
     gravity and the coupled dynamics of the whole body. Human-like sizes and masses, 52 kg in the
     moving links: waist (yaw, pitch), neck (yaw, pitch), two 7-joint arms (shoulder pitch, roll, yaw,
     elbow, wrist yaw, pitch, roll) and two 6-joint legs (hip yaw, roll, pitch, knee, ankle pitch,
     roll). Joint damping and rotor armature are part of the dynamics. Used by
     examples/granular/humanoid30_IV_per_joint.yaml. Released with mcnn under its licence. -->
<mujoco model="mcnn_humanoid30">
  <compiler angle="radian" autolimits="true"/>
  <option timestep="0.002" gravity="0 0 -9.81">
    <flag contact="disable"/>
  </option>
  <default>
    <joint damping="0.5" armature="0.02" limited="true"/>
    <geom type="capsule" density="0" rgba="0.7 0.7 0.75 1"/>
  </default>
  <worldbody>
  <body name="pelvis" pos="0 0 1.05">
    <geom type="box" size="0.10 0.15 0.06" rgba="0.3 0.3 0.3 1"/>
    <body name="torso" pos="0 0 0.08">
      <joint name="waist_yaw" axis="0 0 1" range="-1.0 1.0" armature="0.1"/>
      <joint name="waist_pitch" axis="0 1 0" range="-0.6 1.2" armature="0.1"/>
      <inertial pos="0 0 0.25" mass="18.0" diaginertia="0.45 0.38 0.15"/>
      <geom type="box" pos="0 0 0.25" size="0.10 0.16 0.22"/>
      <body name="head" pos="0 0 0.52">
        <joint name="neck_yaw" axis="0 0 1" range="-1.2 1.2"/>
        <joint name="neck_pitch" axis="0 1 0" range="-0.6 0.8"/>
        <inertial pos="0.02 0 0.12" mass="4.0" diaginertia="0.02 0.022 0.015"/>
        <geom type="sphere" pos="0.02 0 0.12" size="0.1"/>
      </body>
      <body name="left_upper_arm" pos="0 0.20 0.45">
        <joint name="left_shoulder_pitch" axis="0 1 0" range="-2.5 2.5" armature="0.05"/>
        <joint name="left_shoulder_roll" axis="1 0 0" range="-1.5 1.5" armature="0.05"/>
        <joint name="left_shoulder_yaw" axis="0 0 1" range="-1.5 1.5" armature="0.03"/>
        <inertial pos="0 0 -0.14" mass="2.0" diaginertia="0.015 0.015 0.002"/>
        <geom fromto="0 0 0 0 0 -0.28" size="0.045"/>
        <body name="left_forearm" pos="0 0 -0.28">
          <joint name="left_elbow" axis="0 1 0" range="-2.4 0.1" armature="0.03"/>
          <inertial pos="0 0 -0.12" mass="1.3" diaginertia="0.007 0.007 0.001"/>
          <geom fromto="0 0 0 0 0 -0.25" size="0.04"/>
          <body name="left_wrist" pos="0 0 -0.25">
            <joint name="left_wrist_yaw" axis="0 0 1" range="-1.5 1.5"/>
            <joint name="left_wrist_pitch" axis="0 1 0" range="-1.2 1.2"/>
            <joint name="left_wrist_roll" axis="1 0 0" range="-0.8 0.8"/>
            <inertial pos="0 0 -0.07" mass="0.5" diaginertia="0.0012 0.0010 0.0004"/>
            <geom type="box" pos="0 0 -0.07" size="0.015 0.04 0.07" rgba="0.8 0.6 0.5 1"/>
          </body>
        </body>
      </body>
      <body name="right_upper_arm" pos="0 -0.20 0.45">
        <joint name="right_shoulder_pitch" axis="0 1 0" range="-2.5 2.5" armature="0.05"/>
        <joint name="right_shoulder_roll" axis="1 0 0" range="-1.5 1.5" armature="0.05"/>
        <joint name="right_shoulder_yaw" axis="0 0 1" range="-1.5 1.5" armature="0.03"/>
        <inertial pos="0 0 -0.14" mass="2.0" diaginertia="0.015 0.015 0.002"/>
        <geom fromto="0 0 0 0 0 -0.28" size="0.045"/>
        <body name="right_forearm" pos="0 0 -0.28">
          <joint name="right_elbow" axis="0 1 0" range="-2.4 0.1" armature="0.03"/>
          <inertial pos="0 0 -0.12" mass="1.3" diaginertia="0.007 0.007 0.001"/>
          <geom fromto="0 0 0 0 0 -0.25" size="0.04"/>
          <body name="right_wrist" pos="0 0 -0.25">
            <joint name="right_wrist_yaw" axis="0 0 1" range="-1.5 1.5"/>
            <joint name="right_wrist_pitch" axis="0 1 0" range="-1.2 1.2"/>
            <joint name="right_wrist_roll" axis="1 0 0" range="-0.8 0.8"/>
            <inertial pos="0 0 -0.07" mass="0.5" diaginertia="0.0012 0.0010 0.0004"/>
            <geom type="box" pos="0 0 -0.07" size="0.015 0.04 0.07" rgba="0.8 0.6 0.5 1"/>
          </body>
        </body>
      </body>
    </body>
    <body name="left_thigh" pos="0 0.10 -0.05">
      <joint name="left_hip_yaw" axis="0 0 1" range="-0.8 0.8" armature="0.05"/>
      <joint name="left_hip_roll" axis="1 0 0" range="-0.8 0.8" armature="0.08"/>
      <joint name="left_hip_pitch" axis="0 1 0" range="-2.0 0.8" armature="0.08"/>
      <inertial pos="0 0 -0.2" mass="7.0" diaginertia="0.11 0.11 0.02"/>
      <geom fromto="0 0 0 0 0 -0.42" size="0.07"/>
      <body name="left_shank" pos="0 0 -0.42">
        <joint name="left_knee" axis="0 1 0" range="-0.05 2.4" armature="0.08"/>
        <inertial pos="0 0 -0.19" mass="3.5" diaginertia="0.045 0.045 0.006"/>
        <geom fromto="0 0 0 0 0 -0.40" size="0.05"/>
        <body name="left_foot" pos="0 0 -0.40">
          <joint name="left_ankle_pitch" axis="0 1 0" range="-0.9 0.7" armature="0.03"/>
          <joint name="left_ankle_roll" axis="1 0 0" range="-0.5 0.5" armature="0.03"/>
          <inertial pos="0.04 0 -0.04" mass="1.0" diaginertia="0.001 0.004 0.004"/>
          <geom type="box" pos="0.05 0 -0.04" size="0.11 0.045 0.025" rgba="0.3 0.3 0.35 1"/>
        </body>
      </body>
    </body>
    <body name="right_thigh" pos="0 -0.10 -0.05">
      <joint name="right_hip_yaw" axis="0 0 1" range="-0.8 0.8" armature="0.05"/>
      <joint name="right_hip_roll" axis="1 0 0" range="-0.8 0.8" armature="0.08"/>
      <joint name="right_hip_pitch" axis="0 1 0" range="-2.0 0.8" armature="0.08"/>
      <inertial pos="0 0 -0.2" mass="7.0" diaginertia="0.11 0.11 0.02"/>
      <geom fromto="0 0 0 0 0 -0.42" size="0.07"/>
      <body name="right_shank" pos="0 0 -0.42">
        <joint name="right_knee" axis="0 1 0" range="-0.05 2.4" armature="0.08"/>
        <inertial pos="0 0 -0.19" mass="3.5" diaginertia="0.045 0.045 0.006"/>
        <geom fromto="0 0 0 0 0 -0.40" size="0.05"/>
        <body name="right_foot" pos="0 0 -0.40">
          <joint name="right_ankle_pitch" axis="0 1 0" range="-0.9 0.7" armature="0.03"/>
          <joint name="right_ankle_roll" axis="1 0 0" range="-0.5 0.5" armature="0.03"/>
          <inertial pos="0.04 0 -0.04" mass="1.0" diaginertia="0.001 0.004 0.004"/>
          <geom type="box" pos="0.05 0 -0.04" size="0.11 0.045 0.025" rgba="0.3 0.3 0.35 1"/>
        </body>
      </body>
    </body>
  </body>
  </worldbody>
</mujoco>
