# A 3-joint chain pushed by a random external torque (a new uniform draw every 0.5 s).
extends: [shared/common.yaml]
name: chain3_random_torque
plant:
  type: joint_chain
  joints: 3
  inertia: [0.1, 0.08, 0.05]
  viscous: 0.05
  coulomb: 0.02
  load: [1.5, 1.0, 0.5]
  coupling: 0.2
  effort_limit: [4, 3, 2]              # N·m
  initial_spread: {q: 0.02}
reference: {type: sinusoid, amplitude: 0.3, frequency: 0.25, phase: [0, 1, 2], offset: 0.2}
disturbance:
  random: {amplitude: [0.2, 0.15, 0.1], hold: 0.5}
