# The 2-link arm seen through Gaussian sensor noise and a 3-tick delay.
extends: [arm2.yaml]
name: arm2_noise_delay
sensors: {noise: gaussian, position: 0.002, velocity: 0.01, delay: 3}
