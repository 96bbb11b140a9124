# A 3-DOF vertical arm under gravity in MuJoCo (models/arm3_vertical.xml), seen with a 1-tick delay.
extends: [shared/common.yaml]
name: mujoco_arm3_vertical
plant:
  type: mujoco
  model: ../../models/arm3_vertical.xml
  joints: [shoulder, elbow, wrist]
  effort_limit: [25, 10, 2]            # N·m: about twice the largest gravity torques
  initial_spread: 0.02
reference: {type: sinusoid, amplitude: [0.4, 0.4, 0.3], frequency: 0.25, phase: [0, 0.8, 1.6], offset: [-0.3, 0.5, 0.3]}
sensors: {noise: uniform, position: 0.001, velocity: 0.005, delay: 1}
