# Appendix C of the thesis (docs/model.md §6.1): architecture III, case A (ball),
# 20 repetitions of 80 s, learning from trial 5 (20 s), corrections from trial 8 (28 s).
# Run: build/apps/mcnn run examples/icub/appendix_c/archIII_caseA.yaml --out out/archIII_caseA
extends: [../task.yaml, ../presets/quarter_ranges.yaml]
name: archIII_caseA
controller: {architecture: III}
