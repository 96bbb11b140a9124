"""The iCub wrist task (Appendix C, architecture IV, case A) run from Python, with a plot of the MAE per
4-s trial for each wrist joint (mean over the repetitions).

Run: PYTHONPATH=build/python /usr/bin/python3 examples/python/icub_mae_per_trial.py [--reps 4] [--out icub_mae.png]
"""
import argparse
import pathlib

import numpy as np

import mcnn

ROOT = pathlib.Path(__file__).resolve().parents[2]


def main():
    ap = argparse.ArgumentParser(description=__doc__)
    ap.add_argument("--reps", type=int, default=4)
    ap.add_argument("--jobs", type=int, default=0, help="threads (0: all cores)")
    ap.add_argument("--out", default="icub_mae_per_trial.png")
    args = ap.parse_args()
    summary = mcnn.experiments.run_experiment(str(ROOT / "examples/icub/appendix_c/archIV_caseA.yaml"),
                                              reps=args.reps, jobs=args.jobs)
    mae = summary["mae_per_repetition"]  # [repetition, joint, trial]
    mean = np.nanmean(mae, axis=0)
    names = ["prosup", "yaw", "pitch"]
    for j, name in enumerate(names):
        print(f"{name:7s} trial 1: {mean[j, 0]:.4f} rad   trial {mean.shape[1]}: {mean[j, -1]:.4f} rad")
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    fig, ax = plt.subplots(figsize=(6, 3.5))
    trials = np.arange(1, mean.shape[1] + 1)
    for j, name in enumerate(names):
        ax.plot(trials, mean[j], marker="o", ms=3, label=name)
    ax.set_xticks(trials[::2])
    ax.set_xlabel("trial (4 s)")
    ax.set_ylabel("MAE [rad]")
    ax.set_yscale("log")
    ax.set_title(f"iCub wrist, architecture IV, {args.reps} repetitions")
    ax.legend()
    fig.tight_layout()
    fig.savefig(args.out, dpi=120)
    print(f"wrote {args.out}")


if __name__ == "__main__":
    main()
