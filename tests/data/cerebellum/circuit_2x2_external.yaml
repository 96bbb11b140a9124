# The circuit of reference_mcc.py: 2 joints, 2 channels, external granular signal, Appendix-B plasticity.
joints: 2
channels: 2
inputs: 2
granular: external
dcn: nested_tanh
preset: appendix_b
output_gain: [2.0, 0.5]
range_signal: [[-1.0, 1.0], [-0.5, 2.0]]
range_io:
  - [[-0.4, 0.4], [-0.4, 0.4]]
  - [[-0.3, 0.1], [-0.2, 0.2]]
