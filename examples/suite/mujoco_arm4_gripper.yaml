# A 4-DOF arm with a gripper in MuJoCo (models/arm4_gripper.xml) that picks up a 0.5 kg object at 400 s.
extends: [shared/common.yaml]
name: mujoco_arm4_gripper
plant:
  type: mujoco
  model: ../../models/arm4_gripper.xml
  joints: [base_yaw, shoulder, elbow, wrist]
  effort_limit: [5, 25, 10, 3]         # N·m: about twice the largest gravity torques with the object
  initial_spread: 0.02
  changes: [{time: 400, body: payload, mass: 0.5}]
reference: {type: sinusoid, amplitude: [0.5, 0.3, 0.4, 0.3], frequency: 0.25, phase: [0, 1, 2, 3], offset: [0.0, -0.2, 0.6, 0.3]}
