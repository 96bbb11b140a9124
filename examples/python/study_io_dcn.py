"""A small study: the final-period MAE of the 2-link arm (architecture IV) against the IO–DCN
potentiation MTP of the inverse circuit, several seeded repetitions per setting, plotted with 95 % CIs.

Run: PYTHONPATH=build/python /usr/bin/python3 examples/python/study_io_dcn.py [--reps 4] [--duration 100]
"""
import argparse
import copy
import json
import pathlib

import numpy as np

import mcnn

ROOT = pathlib.Path(__file__).resolve().parents[2]

BASE = {  # examples/arm2_IV.yaml as a dict (PyYAML is not needed)
    "name": "arm2_IV_study", "duration": 100, "dt": 0.02, "period": 4, "repetitions": 4, "seed": 1,
    "plant": {"type": "two_link_arm", "m1": 1.0, "m2": 0.8, "l1": 0.3, "l2": 0.25, "lc1": 0.15, "lc2": 0.125,
              "I1": 0.0075, "I2": 0.8 * 0.25 ** 2 / 12, "friction": [0.05, 0.05], "armature": [0.05, 0.05],
              "gravity": 9.81, "q0": [-1.0, 0.5], "substep": 0.001, "initial_spread": {"q": 0.02}},
    "reference": {"type": "sinusoid", "amplitude": [0.4, 0.5], "frequency": 0.25, "offset": [-1.0, 0.5]},
    "controller": {"architecture": "IV", "pid": {"kp": [2.9, 2.3], "ki": [1.94, 1.9], "kd": [0.005, 0.0001]},
                   "learn_start": 20, "correct_start": 28,
                   "inverse": {"range_io": [-0.2, 0.2], "range_signal": [-10, 10], "output_gain": 5},
                   "forward": {"range_io": [-0.2, 0.2], "range_signal": [-1, 1], "output_gain": 3}},
    "sensors": {"noise": "uniform", "position": 0.001, "velocity": 0.005},
}


def main():
    ap = argparse.ArgumentParser(description=__doc__)
    ap.add_argument("--reps", type=int, default=4)
    ap.add_argument("--duration", type=float, default=100.0)
    ap.add_argument("--out", default="study_io_dcn.png")
    args = ap.parse_args()
    values = [2.5e-5, 5e-5, 1e-4, 2e-4, 4e-4]
    means, cis = [], []
    for mtp in values:
        x = copy.deepcopy(BASE)
        x["duration"] = args.duration
        x["controller"]["inverse"]["plasticity"] = {"io_dcn": {"mtp": mtp}}
        s = mcnn.experiments.run_experiment(x, reps=args.reps)
        final = s["mae_per_repetition"][:, :, -1].sum(axis=1)  # summed over joints, per repetition
        means.append(final.mean())
        cis.append(1.96 * final.std(ddof=1) / np.sqrt(len(final)) if len(final) > 1 else 0.0)
        print(f"mtp = {mtp:.1e}: final-period MAE (sum of joints) {means[-1]:.4f} ± {cis[-1]:.4f} rad")
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    fig, ax = plt.subplots(figsize=(5, 3.5))
    ax.errorbar(values, means, yerr=cis, marker="o", capsize=3)
    ax.set_xscale("log")
    ax.set_xlabel("inverse circuit IO–DCN MTP")
    ax.set_ylabel("final-period MAE, summed [rad]")
    fig.tight_layout()
    fig.savefig(args.out, dpi=120)
    print(f"wrote {args.out}")
    print(json.dumps({"mtp": values, "mae": means}))


if __name__ == "__main__":
    main()
