# Appendix B of the thesis (docs/model.md §6.1), experiment II: no ball, PID + cerebellum (architecture II).
# 180 s, 20 repetitions; the cerebellum learns and acts from t = 40 s (trial 10).
# Run: build/apps/mcnn run examples/icub/appendix_b/expII.yaml --out out/expII
extends: [../task.yaml, ../presets/quarter_ranges.yaml]
name: expII
duration: 180
controller: {architecture: II, learn_start: 40, correct_start: 40}
plant: {dropped_body: {first_drop: -1}}   # the ball stays on the floor
