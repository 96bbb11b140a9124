# The 2-link arm of docs/model.md §7 with realistic effort limits.
extends: [shared/common.yaml]
name: arm2
plant:
  type: two_link_arm
  m1: 1.0
  m2: 0.8
  l1: 0.3
  l2: 0.25
  lc1: 0.15
  lc2: 0.125
  I1: 0.0075
  I2: 0.0041666666666666666
  friction: [0.05, 0.05]
  armature: [0.05, 0.05]
  q0: [-1.0, 0.5]
  effort_limit: [8, 3]                 # N·m: about twice the largest gravity torques
  initial_spread: {q: 0.02}
reference: {type: sinusoid, amplitude: [0.4, 0.5], frequency: 0.25, offset: [-1.0, 0.5]}
