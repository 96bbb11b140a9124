# An inverse-model circuit (docs/model.md §5) for the 3 wrist joints of the iCub task, architecture II:
# mossy fibres q̇_r (3) and q̇ (3), teaching signal τ_tot(k−1), channels [position error, velocity error].
# Replay it from a recorded stream with:
#   mcnn replay --config examples/circuits/inverse_wrist.yaml --input STREAM.csv --output OUT.csv
joints: 3
channels: 2
inputs: 6
granular: lwpr
lwpr:               # the authors' granular layer (docs/model.md §2)
  init_D: 0.5
  init_alpha: 100
  w_gen: 0.4
  w_prune: 0.95
  diag_only: true
  update_D: false
  meta: false
dcn: nested_tanh
pc_on: true
mf_on: true
io_on: true
preset: table_c1_inverse                 # Table C.1, inverse-model column
output_gain: [0.45, 0.65, 0.65]          # N·m: the wrist effort limits
range_signal: [[-0.045, 0.045], [-0.065, 0.065], [-0.065, 0.065]]
range_io:                                # thesis error ranges: position [rad], velocity [rad/s]
  - [[-0.4, 0.4], [-0.4, 0.4]]
  - [[-0.3, 0.3], [-0.4, 0.4]]
  - [[-0.1, 0.1], [-0.1, 0.1]]
