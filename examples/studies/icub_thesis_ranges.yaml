# The iCub Appendix-C task (architecture IV, case A: with the ball) with the thesis's error ranges
# (preset thesis_ranges) instead of the headline quarter_ranges: the starting point of tune_icub.yaml.
extends: [../icub/appendix_c/archIV_caseA.yaml, ../icub/presets/thesis_ranges.yaml]
name: icub_IV_caseA_thesis_ranges
