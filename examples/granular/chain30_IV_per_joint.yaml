# A 30-joint coupled chain at 50 Hz (the size of a humanoid without hands), architecture IV, with the
# per-joint granular layout (docs/model.md §2.4): each joint's LWPR sees its own two mossy fibres, so
# a tick costs O(N) (docs/benchmarks.md § Cerebellar network). The joints carry gravity loads that fall
# off along the chain, Coulomb friction and spring coupling to their neighbours, and track
# phase-shifted sinusoids. `mcnn run` reports the real-time factor.
#   build/apps/mcnn run examples/granular/chain30_IV_per_joint.yaml --out out/chain30
name: chain30_IV_per_joint
duration: 60
dt: 0.02
period: 4
repetitions: 1
seed: 1
plant:
  type: joint_chain
  joints: 30
  inertia: 0.08
  viscous: 0.05
  coulomb: 0.02
  load: [1.70, 1.65, 1.60, 1.55, 1.50, 1.45, 1.40, 1.35, 1.30, 1.25, 1.20, 1.15, 1.10, 1.05, 1.00, 0.95, 0.90, 0.85, 0.80, 0.75, 0.70, 0.65, 0.60, 0.55, 0.50, 0.45, 0.40, 0.35, 0.30, 0.25]
  coupling: 0.2
  substep: 0.001
reference: {type: sinusoid, amplitude: 0.3, frequency: 0.25, phase: [0.00, 0.20, 0.40, 0.60, 0.80, 1.00, 1.20, 1.40, 1.60, 1.80, 2.00, 2.20, 2.40, 2.60, 2.80, 3.00, 3.20, 3.40, 3.60, 3.80, 4.00, 4.20, 4.40, 4.60, 4.80, 5.00, 5.20, 5.40, 5.60, 5.80], offset: 0.2}
controller:
  architecture: IV
  pid: {kp: 2.5, ki: 1.9, kd: 0.001, window: 10}   # the weak PID of chain3_IV.yaml, the same on every joint
  learn_start: 12
  correct_start: 20
  inverse: {range_io: [-0.2, 0.2], range_signal: [-10, 10], output_gain: 3, granular_layout: per_joint}
  forward: {range_io: [-0.5, 0.5], range_signal: [-1, 1], output_gain: 2, granular_layout: per_joint}
