"""The short 2-link-arm experiment as a dict, written out (PyYAML is not a dependency of mcnn)."""


def arm2_short(source, duration=8.0, repetitions=2, architecture="IV"):
    rng_io = [[[-0.2, 0.2], [-0.8, 0.8]], [[-0.2, 0.2], [-0.8, 0.8]]]
    return {
        "name": "arm2_short", "duration": duration, "dt": 0.02, "period": 4, "repetitions": repetitions, "seed": 1,
        "plant": {"type": "two_link_arm", "m1": 1.0, "m2": 0.8, "l1": 0.3, "l2": 0.25, "lc1": 0.15, "lc2": 0.125,
                  "I1": 0.0075, "I2": 0.0041666666666666666, "friction": [0.05, 0.05], "armature": [0.05, 0.05],
                  "gravity": 9.81, "q0": [-1.0, 0.5], "substep": 0.001, "initial_spread": {"q": 0.02, "qdot": 0.0}},
        "reference": {"type": "sinusoid", "amplitude": [0.4, 0.5], "frequency": 0.25, "offset": [-1.0, 0.5]},
        "controller": {
            "architecture": architecture,
            "pid": {"kp": [2.9, 2.3], "ki": [1.94, 1.9], "kd": [0.005, 0.0001], "window": 10},
            "learn_start": 2, "correct_start": 3,
            "inverse": {"range_io": rng_io, "range_signal": [-10, 10], "output_gain": 5},
            "forward": {"range_io": rng_io, "range_signal": [-1, 1], "output_gain": 3}},
        "sensors": {"noise": "uniform", "position": 0.001, "velocity": 0.005, "delay": 0},
    }
