# Tuning on the iCub Appendix-C task (architecture IV, case A) from the thesis's error ranges: does
# Optuna find a setting as good as the hand-made quarter_ranges preset? The error ranges of each
# circuit are scaled as a whole (quarter_ranges is the thesis's ranges × 0.25), and the IO–DCN
# potentiation of each circuit is free. Case B is held out; the check runs 20 fresh seeds and the
# hand-made quarter_ranges files as references.
# Run: python3 -m mcnn.tune examples/studies/tune_icub.yaml --out out/tune_icub --trials 40 --workers 2
name: tune_icub
experiments: [icub_thesis_ranges.yaml]
held_out: [icub_thesis_ranges_caseB.yaml]
repetitions: 2
space:
  controller.inverse.range_io: {low: 0.05, high: 1.5, log: true, scale: true}
  controller.forward.range_io: {low: 0.05, high: 1.5, log: true, scale: true}
  controller.inverse.plasticity.io_dcn.mtp: {low: 1.0e-5, high: 1.0e-3, log: true}
  controller.forward.plasticity.io_dcn.mtp: {low: 1.0e-5, high: 1.0e-3, log: true}
sampler: {type: tpe, seed: 1, startup_trials: 10}
pruner: {type: median, startup_trials: 5}
trials: 40
references: [../icub/appendix_c/archIV_caseA.yaml, ../icub/appendix_c/archIV_caseB.yaml]   # quarter_ranges
check_repetitions: 20
