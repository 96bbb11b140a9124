# A heavier, longer 2-link arm that picks up a 1 kg payload at its tip at 400 s.
extends: [shared/common.yaml]
name: arm2_heavy_payload
plant:
  type: two_link_arm
  m1: 2.0
  m2: 1.5
  l1: 0.45
  l2: 0.4
  lc1: 0.225
  lc2: 0.2
  I1: 0.03375            # m l² / 12
  I2: 0.02
  friction: [0.1, 0.1]
  armature: [0.1, 0.1]
  q0: [-1.0, 0.5]
  effort_limit: [40, 15]               # N·m: above the gravity torques with the payload
  initial_spread: {q: 0.02}
  changes: [{time: 400, parameter: payload, value: 1.0}]
reference: {type: sinusoid, amplitude: [0.4, 0.5], frequency: 0.25, offset: [-1.0, 0.5]}
