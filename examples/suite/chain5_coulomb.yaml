# A 5-joint chain with Coulomb friction, gravity loads and springs between neighbours.
extends: [shared/common.yaml]
name: chain5_coulomb
plant:
  type: joint_chain
  joints: 5
  inertia: [0.12, 0.1, 0.08, 0.06, 0.04]
  viscous: 0.05
  coulomb: [0.08, 0.06, 0.05, 0.04, 0.03]
  load: [2.0, 1.5, 1.0, 0.6, 0.3]
  coupling: 0.4
  effort_limit: [5, 4, 3, 2, 1]        # N·m
  initial_spread: {q: 0.02}
reference: {type: sinusoid, amplitude: 0.3, frequency: 0.25, phase: [0, 0.6, 1.2, 1.8, 2.4], offset: 0.2}
