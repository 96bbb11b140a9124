# Preset "quarter_ranges" (the headline setting): error ranges a quarter of the thesis's, the setting
# with which a prototype reached ≥ 97 % reductions on this task (docs/model.md §7). Per joint only through the
# ranges and output gains; plasticity of docs/model.md §3.5 (Appendix B) for both circuits.
controller:
  inverse:               # mossy fibres q̇_r, q̇ → τ_tot(k−1); output Δτ_c in N·m
    preset: appendix_b   # docs/model.md §3.5 (Appendix B footnotes); Table C.1 is a study of `mcnn reproduce --studies`
    range_io:            # per joint: [position-error range, velocity-error range]
      - [[-0.1, 0.1], [-0.1, 0.1]]
      - [[-0.075, 0.075], [-0.1, 0.1]]
      - [[-0.025, 0.025], [-0.025, 0.025]]
    range_signal: [[-0.045, 0.045], [-0.065, 0.065], [-0.065, 0.065]]
    output_gain: [0.45, 0.65, 0.65]   # = the effort limits
  forward:               # mossy fibres q̇_r, τ_tot(k−1) → q̇; output Δq̇_c in rad/s
    preset: appendix_b
    lwpr: {w_prune: 0.98}
    range_io:
      - [[-0.1, 0.1], [-0.1, 0.1]]
      - [[-0.075, 0.075], [-0.1, 0.1]]
      - [[-0.025, 0.025], [-0.025, 0.025]]
    range_signal: [[-1.2, 1.2], [-1.2, 1.2], [-0.3, 0.3]]
    output_gain: [0.4, 0.4, 0.1]
