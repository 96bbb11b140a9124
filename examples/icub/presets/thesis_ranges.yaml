# Preset "thesis_ranges": the error ranges of the thesis (docs/model.md §3.1: position ±[0.4, 0.3, 0.1] rad,
# velocity ±[0.4, 0.4, 0.1] rad/s); signal ranges and output gains as in quarter_ranges.yaml. With these
# a prototype reached only −46 % on yaw (docs/model.md §7). Extend after a variant file to use it, e.g.
#   extends: [appendix_c/archIV_caseA.yaml, presets/thesis_ranges.yaml]
controller:
  inverse:
    range_io:
      - [[-0.4, 0.4], [-0.4, 0.4]]
      - [[-0.3, 0.3], [-0.4, 0.4]]
      - [[-0.1, 0.1], [-0.1, 0.1]]
  forward:
    range_io:
      - [[-0.4, 0.4], [-0.4, 0.4]]
      - [[-0.3, 0.3], [-0.4, 0.4]]
      - [[-0.1, 0.1], [-0.1, 0.1]]
