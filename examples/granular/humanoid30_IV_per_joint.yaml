# A 30-joint MuJoCo humanoid held upright on a fixed pelvis (models/humanoid30.xml: waist, neck, two
# 7-joint arms, two 6-joint legs, 52 kg), every joint tracking a phase-shifted sinusoid at 50 Hz,
# architecture IV with automatic settings and the per-joint granular layout (docs/model.md §2.4,
# §9.2): each joint's LWPR sees its own two mossy fibres, so a tick costs O(N). The weak PID is the
# thesis's, the same on every joint; effort limits are those of a human-sized robot. `mcnn run`
# reports the real-time factor (docs/benchmarks.md § Layouts and regressors against N).
#   build/apps/mcnn run examples/granular/humanoid30_IV_per_joint.yaml --out out/humanoid30
name: humanoid30_IV_per_joint
duration: 60
dt: 0.02
period: 4
repetitions: 1
seed: 1
plant:
  type: mujoco
  model: ../../models/humanoid30.xml
  joints: [waist_yaw, waist_pitch, neck_yaw, neck_pitch,
           left_shoulder_pitch, left_shoulder_roll, left_shoulder_yaw, left_elbow, left_wrist_yaw, left_wrist_pitch, left_wrist_roll,
           right_shoulder_pitch, right_shoulder_roll, right_shoulder_yaw, right_elbow, right_wrist_yaw, right_wrist_pitch, right_wrist_roll,
           left_hip_yaw, left_hip_roll, left_hip_pitch, left_knee, left_ankle_pitch, left_ankle_roll,
           right_hip_yaw, right_hip_roll, right_hip_pitch, right_knee, right_ankle_pitch, right_ankle_roll]
  # N·m: waist, neck, shoulder ×3, elbow, wrist ×3, hip ×3, knee, ankle ×2 (about twice the gravity loads)
  effort_limit: [80, 150, 10, 15,
                 40, 40, 20, 25, 5, 5, 5,
                 40, 40, 20, 25, 5, 5, 5,
                 30, 60, 80, 50, 15, 15,
                 30, 60, 80, 50, 15, 15]
  initial_spread: 0.02
reference:
  type: sinusoid
  frequency: 0.25
  amplitude: [0.2, 0.15, 0.3, 0.2,
              0.3, 0.2, 0.3, 0.3, 0.3, 0.3, 0.2,
              0.3, 0.2, 0.3, 0.3, 0.3, 0.3, 0.2,
              0.15, 0.15, 0.3, 0.3, 0.2, 0.15,
              0.15, 0.15, 0.3, 0.3, 0.2, 0.15]
  offset: [0.0, 0.1, 0.0, 0.1,
           0.2, 0.3, 0.0, -0.6, 0.0, 0.0, 0.0,
           0.2, -0.3, 0.0, -0.6, 0.0, 0.0, 0.0,
           0.0, 0.1, -0.4, 0.6, -0.2, 0.0,
           0.0, -0.1, -0.4, 0.6, -0.2, 0.0]
  phase: [0.0, 0.2, 0.4, 0.6, 0.8, 1.0, 1.2, 1.4, 1.6, 1.8, 2.0, 2.2, 2.4, 2.6, 2.8,
          3.0, 3.2, 3.4, 3.6, 3.8, 4.0, 4.2, 4.4, 4.6, 4.8, 5.0, 5.2, 5.4, 5.6, 5.8]
controller:
  architecture: IV
  mode: auto
  pid: {kp: 2.9, ki: 1.94, kd: 0.005, window: 10}   # the thesis's weak PID (joint 1), on every joint
  learn_start: 12
  correct_start: 20
  inverse: {granular_layout: per_joint}
  forward: {granular_layout: per_joint}
sensors: {noise: uniform, position: 0.001, velocity: 0.005, delay: 0}
