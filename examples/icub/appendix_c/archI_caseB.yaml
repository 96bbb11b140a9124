# Appendix C of the thesis (docs/model.md §6.1): architecture I, case B (ball + U(−0.1, 0.1) noise on the sensed positions and velocities),
# 20 repetitions of 80 s, learning from trial 5 (20 s), corrections from trial 8 (28 s).
# Run: build/apps/mcnn run examples/icub/appendix_c/archI_caseB.yaml --out out/archI_caseB
extends: [../task.yaml, ../presets/quarter_ranges.yaml]
name: archI_caseB
controller: {architecture: I}
sensors: {noise: uniform, position: 0.1, velocity: 0.1}
