# Three coupled joints with viscous and Coulomb friction and a gravity load, tracking phase-shifted
# sinusoids, tandem cerebellum (architecture IV), with a random external torque. Run:
#   build/apps/mcnn run examples/chain3_IV.yaml --out out/chain3_IV
name: chain3_IV
duration: 100
dt: 0.02
period: 4
repetitions: 5
seed: 1
plant:
  type: joint_chain
  joints: 3
  inertia: [0.1, 0.08, 0.05]
  viscous: 0.05
  coulomb: 0.02
  load: [1.5, 1.0, 0.5]
  coupling: 0.2
  substep: 0.001
reference: {type: sinusoid, amplitude: [0.3, 0.3, 0.3], frequency: 0.25, phase: [0, 1, 2], offset: [0.2, 0.2, 0.2]}
controller:
  architecture: IV
  pid: {kp: [2.9, 2.3, 2.35], ki: [1.94, 1.9, 1.9], kd: [0.005, 0.0001, 0.0004], window: 10}   # docs/model.md §4
  learn_start: 12
  correct_start: 20
  inverse: {range_io: [-0.2, 0.2], range_signal: [-10, 10], output_gain: 3}
  forward: {range_io: [-0.5, 0.5], range_signal: [-1, 1], output_gain: 2}
disturbance:
  random: {amplitude: [0.05, 0.05, 0.05], hold: 0.5}
