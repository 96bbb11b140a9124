# The 2-link-arm experiment of docs/model.md §7, architecture IV (the four files differ only in that line).
# Run: build/apps/mcnn run examples/arm2_IV.yaml --out out/arm2_IV
name: arm2_IV
duration: 100            # s
dt: 0.02                 # control period: 50 Hz
period: 4                # MAE period [s] (the reference's period)
repetitions: 10
seed: 1
plant:                   # planar 2-link arm under gravity (docs/model.md §7)
  type: two_link_arm
  m1: 1.0
  m2: 0.8
  l1: 0.3
  l2: 0.25
  lc1: 0.15              # uniform rods
  lc2: 0.125
  I1: 0.0075             # m l² / 12
  I2: 0.0041666666666666666
  friction: [0.05, 0.05]
  armature: [0.05, 0.05]
  gravity: 9.81
  q0: [-1.0, 0.5]
  substep: 0.001         # RK4
  initial_spread: {q: 0.02, qdot: 0.0}   # repetitions differ by their initial state and sensor noise
reference:
  type: sinusoid
  amplitude: [0.4, 0.5]
  frequency: 0.25
  offset: [-1.0, 0.5]
controller:
  architecture: IV
  pid: {kp: [2.9, 2.3], ki: [1.94, 1.9], kd: [0.005, 0.0001], window: 10}   # docs/model.md §4, joints 1–2
  learn_start: 20
  correct_start: 28
  inverse:               # one shared setting for both joints
    range_io: [[[-0.2, 0.2], [-0.8, 0.8]], [[-0.2, 0.2], [-0.8, 0.8]]]
    range_signal: [-10, 10]
    output_gain: 5       # N·m
  forward:
    range_io: [[[-0.2, 0.2], [-0.8, 0.8]], [[-0.2, 0.2], [-0.8, 0.8]]]
    range_signal: [-1, 1]
    output_gain: 3       # rad/s
sensors: {noise: uniform, position: 0.001, velocity: 0.005, delay: 0}
