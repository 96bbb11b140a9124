# Sensitivity of the iCub Appendix-C task (architecture IV, case A, preset quarter_ranges) to the
# main rates of the four plasticity rules: each rule's rates (LTP and LTD, or MTP and MTD for IO–DCN)
# scaled together in both circuits by 0.1 … 10, on the full 5^4 grid, 1 seed per setting (625 runs of
# 80 s). Heat maps: every pair of rules, averaged over the other two.
# Run: python3 -m mcnn.sweep examples/studies/sensitivity_icub.yaml --out out/sensitivity_icub
name: sensitivity_icub
experiments: [../icub/appendix_c/archIV_caseA.yaml]
repetitions: 1
parameters:
  - product:
      pf_pc: {values: [0.1, 0.3, 1, 3, 10], scale: true,
              keys: [controller.inverse.plasticity.pf_pc.ltp, controller.inverse.plasticity.pf_pc.ltd,
                     controller.forward.plasticity.pf_pc.ltp, controller.forward.plasticity.pf_pc.ltd]}
      pc_dcn: {values: [0.1, 0.3, 1, 3, 10], scale: true,
               keys: [controller.inverse.plasticity.pc_dcn.ltp, controller.inverse.plasticity.pc_dcn.ltd,
                      controller.forward.plasticity.pc_dcn.ltp, controller.forward.plasticity.pc_dcn.ltd]}
      mf_dcn: {values: [0.1, 0.3, 1, 3, 10], scale: true,
               keys: [controller.inverse.plasticity.mf_dcn.ltp, controller.inverse.plasticity.mf_dcn.ltd,
                      controller.forward.plasticity.mf_dcn.ltp, controller.forward.plasticity.mf_dcn.ltd]}
      io_dcn: {values: [0.1, 0.3, 1, 3, 10], scale: true,
               keys: [controller.inverse.plasticity.io_dcn.mtp, controller.inverse.plasticity.io_dcn.mtd,
                      controller.forward.plasticity.io_dcn.mtp, controller.forward.plasticity.io_dcn.mtd]}
