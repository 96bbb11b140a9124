# A pendulum seen through a 2-tick sensor delay, its mass 1 → 1.5 kg at 400 s.
extends: [shared/common.yaml]
name: pendulum_delay
plant:
  type: pendulum
  mass: 1.0
  length: 0.5
  damping: 0.05
  armature: 0.05
  q0: 0.3
  effort_limit: 10                     # N·m: twice the largest gravity torque m g l
  initial_spread: {q: 0.02}
  changes: [{time: 400, parameter: mass, value: 1.5}]
reference: {type: sinusoid, amplitude: [0.5], frequency: 0.25, offset: [0.3]}
sensors: {noise: uniform, position: 0.001, velocity: 0.005, delay: 2}
