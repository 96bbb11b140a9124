# The 7-DOF arm of `mcnn dataset` (models/arm7.xml) in MuJoCo, all seven joints tracking sinusoids
# around a pose with the upper arm tilted and the elbow bent, so that gravity loads the shoulder
# and the elbow.
extends: [shared/common.yaml]
name: mujoco_arm7
plant:
  type: mujoco
  model: ../../models/arm7.xml
  joints: [shoulder_yaw, shoulder_pitch, upper_arm_roll, elbow, forearm_roll, wrist_pitch, wrist_roll]
  effort_limit: [20, 40, 15, 20, 5, 5, 3]   # N·m
  initial_spread: 0.02
reference:
  type: sinusoid
  amplitude: [0.3, 0.3, 0.3, 0.3, 0.3, 0.3, 0.3]
  frequency: 0.25
  phase: [0, 0.9, 1.8, 2.7, 3.6, 4.5, 5.4]
  offset: [0.0, 0.6, 0.0, 1.0, 0.0, 0.3, 0.0]
