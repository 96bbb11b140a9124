# Case B of the iCub Appendix-C task (architecture IV) with the thesis's error ranges: held out of
# tune_icub.yaml's objective, to check that the tuned setting carries over.
extends: [../icub/appendix_c/archIV_caseB.yaml, ../icub/presets/thesis_ranges.yaml]
name: icub_IV_caseB_thesis_ranges
