# Appendix B of the thesis (docs/model.md §6.1), experiment I: no ball, PID only.
# 180 s, 20 repetitions; the cerebellum learns and acts from t = 40 s (trial 10).
# Run: build/apps/mcnn run examples/icub/appendix_b/expI.yaml --out out/expI
extends: [../task.yaml, ../presets/quarter_ranges.yaml]
name: expI
duration: 180
controller: {architecture: I, learn_start: 40, correct_start: 40}
plant: {dropped_body: {first_drop: -1}}   # the ball stays on the floor
