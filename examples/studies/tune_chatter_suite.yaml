# Error against chatter on two analytic suite plants (IV, automatic settings, 1 200 s): a
# two-objective study of the final-period MAE and of the applied torque's change per tick
# (`torque_change`, summary.json), over three settings of the automatic mode that act on the
# chatter. The MuJoCo 3-DOF and 7-DOF arms are held out: a setting found on analytic plants need not
# carry over (docs/benchmarks.md § Plant suite, "The applied torque's chatter").
# Run: python3 -m mcnn.tune examples/studies/tune_chatter_suite.yaml --out out/tune_chatter --workers 2
# (about 2 minutes for the 40 trials on 2 cores, then the check).
name: tune_chatter_suite
experiments: [../suite/arm2.yaml, ../suite/chain5_coulomb.yaml]
held_out: [../suite/mujoco_arm3_vertical.yaml, ../suite/mujoco_arm7.yaml]
repetitions: 2
set: {controller.architecture: IV}
space:
  controller.auto.correction_average: {low: 1, high: 8}
  controller.auto.io_crossing_penalty_velocity: {low: 0.0, high: 2.0}
  controller.auto.ring_amplitude: {low: 0.02, high: 0.5, log: true}
objective: [mae, torque_change]
sampler: {type: nsga2, seed: 1}
trials: 40
check_repetitions: 4
