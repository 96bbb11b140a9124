# The 2-link arm whose reference leaves the range learned first: at 400 s (a zero crossing) the
# amplitudes grow by 1.4 and the frequency by 1.25.
extends: [arm2.yaml]
name: arm2_reference_change
reference:
  type: sinusoid
  amplitude: [0.4, 0.5]
  frequency: 0.25
  offset: [-1.0, 0.5]
  change: {time: 400, amplitude_scale: 1.4, frequency_scale: 1.25}
