# A small sweep on the 2-link arm (architecture IV): the IO–DCN potentiation MTP and the PF–PC LTP of
# the inverse circuit on a 3 × 3 grid, 2 seeds each, 60 s per run (under 2 minutes on 2 cores).
# Run: python3 -m mcnn.sweep examples/studies/sweep_arm2.yaml --out out/sweep_arm2 --workers 2
name: sweep_arm2
experiments: [../arm2_IV.yaml]
repetitions: 2
set: {duration: 60}
parameters:
  - product:
      controller.inverse.plasticity.io_dcn.mtp: [3.0e-5, 1.0e-4, 3.0e-4]
      controller.inverse.plasticity.pf_pc.ltp: [3.0e-4, 1.0e-3, 3.0e-3]
