# Appendix B of the thesis (docs/model.md §6.1), experiment IV: ball, PID + cerebellum (architecture II).
# 180 s, 20 repetitions; the cerebellum learns and acts from t = 40 s (trial 10).
# Run: build/apps/mcnn run examples/icub/appendix_b/expIV.yaml --out out/expIV
extends: [../task.yaml, ../presets/quarter_ranges.yaml]
name: expIV
duration: 180
controller: {architecture: II, learn_start: 40, correct_start: 40}
