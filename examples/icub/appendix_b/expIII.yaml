# Appendix B of the thesis (docs/model.md §6.1), experiment III: ball, PID only.
# 180 s, 20 repetitions; the cerebellum learns and acts from t = 40 s (trial 10).
# Run: build/apps/mcnn run examples/icub/appendix_b/expIII.yaml --out out/expIII
extends: [../task.yaml, ../presets/quarter_ranges.yaml]
name: expIII
duration: 180
controller: {architecture: I, learn_start: 40, correct_start: 40}
