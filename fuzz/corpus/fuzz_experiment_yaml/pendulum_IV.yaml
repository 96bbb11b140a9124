# A single pendulum (point mass 1 kg at 0.5 m, q = 0 hanging) swinging ±0.5 rad around 0.3 rad at
# 0.25 Hz, with a weak PID and the tandem cerebellum (architecture IV). At t = 60 s the mass doubles
# (an unknown payload). Run: build/apps/mcnn run examples/pendulum_IV.yaml --out out/pendulum_IV
name: pendulum_IV
duration: 120
dt: 0.02
period: 4
repetitions: 5
seed: 1
plant:
  type: pendulum
  mass: 1.0
  length: 0.5
  damping: 0.05
  armature: 0.05
  gravity: 9.81
  q0: 0.3
  substep: 0.001
  initial_spread: {q: 0.02}
  changes: [{time: 60, parameter: mass, value: 2.0}]
reference: {type: sinusoid, amplitude: [0.5], frequency: 0.25, offset: [0.3]}
controller:
  architecture: IV
  pid: {kp: [2.9], ki: [1.94], kd: [0.005], window: 10}
  learn_start: 8
  correct_start: 12
  inverse: {range_io: [[[-0.2, 0.2], [-0.8, 0.8]]], range_signal: [-10, 10], output_gain: 5}
  forward: {range_io: [[[-0.2, 0.2], [-0.8, 0.8]]], range_signal: [-1, 1], output_gain: 3}
sensors: {noise: uniform, position: 0.001, velocity: 0.005}
