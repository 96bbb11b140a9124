"""The correction average swept on the plant suite (docs/benchmarks.md § Plant suite, "The correction
average"; docs/model.md §9.6).

For every plant given, runs IV in automatic mode with `controller.auto.correction_average` = M for
each M given (1: no average), --reps repetitions of the suite's 1 200 s with `mcnn run --csv 1`, and
prints a markdown table: final-period MAE per joint [rad] (mean over the repetitions) and the chatter
of repetition 0 as the suite report measures it (scripts/suite_report.py: the mean |Δτ_c(k) − Δτ_c(k − 1)|
[N·m per tick] over the last 20 s of the correction the robot receives). With --figure PNG it also draws the last 2 s of Δτ_c of repetition 0 for the
smallest and the largest M, one panel per plant (first joint).

Run: /usr/bin/python3 bench/correction_average.py --mcnn build/apps/mcnn --reps 2 --averages 1 2 3 4 \\
         --plants pendulum_delay arm2 mujoco_arm3_vertical --out /tmp/correction_average --figure f.png
(about 2 minutes for these three plants and four values on 2 cores).
"""
import argparse
import pathlib
import sys

import numpy as np

ROOT = pathlib.Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT / "scripts"))
from reproduction_report import load_run  # noqa: E402  (a run CSV as {column: array})
from suite_report import chatter  # noqa: E402  (the suite report's chatter: early and late windows)
from suite_variant import run_variant  # noqa: E402  (a suite plant with extra keys)


def run(mcnn, out, plant, M, reps, jobs):
    """Runs one plant with one M; returns (final-period MAE per joint, repetition 0's run CSV columns)."""
    name = f"{plant}_M{M}"
    summary = run_variant(mcnn, out, plant, name, f"controller: {{architecture: IV, auto: {{correction_average: {M}}}}}\n",
                          reps, jobs)
    mae = np.array(summary["mae_mean"])[:, -1]
    joints = len(mae)
    return mae, load_run(str(out), name, columns={"time", *(f"dtau_c_{n}" for n in range(1, joints + 1))})


def main():
    a = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    a.add_argument("--mcnn", default=str(ROOT / "build" / "apps" / "mcnn"))
    a.add_argument("--reps", type=int, default=2)
    a.add_argument("--jobs", type=int, default=2)
    a.add_argument("--averages", type=int, nargs="+", default=[1, 2, 3, 4])
    a.add_argument("--plants", nargs="+", default=["pendulum_delay", "arm2", "mujoco_arm3_vertical"])
    a.add_argument("--out", default="/tmp/correction_average")
    a.add_argument("--figure", default="")
    args = a.parse_args()
    out = pathlib.Path(args.out)
    out.mkdir(parents=True, exist_ok=True)
    results = {}
    print("| plant | M | final MAE [rad] | chatter, last 20 s [N·m/tick] |\n|---|---|---|---|")
    for plant in args.plants:
        for M in args.averages:
            mae, columns = run(args.mcnn, out, plant, M, args.reps, args.jobs)
            results[(plant, M)] = columns
            late = chatter(columns, len(mae))[1]
            print(f"| {plant} | {M} | {' / '.join(f'{x:.3f}' for x in mae)} | "
                  f"{' / '.join(f'{x:.2f}' for x in late)} |", flush=True)
    if args.figure:
        import matplotlib
        matplotlib.use("Agg")
        import matplotlib.pyplot as plt
        fig, axes = plt.subplots(1, len(args.plants), figsize=(4.2 * len(args.plants), 3.0), squeeze=False)
        for ax, plant in zip(axes[0], args.plants):
            for M, colour in ((min(args.averages), "tab:red"), (max(args.averages), "tab:blue")):
                t, dtau = results[(plant, M)]["time"], results[(plant, M)]["dtau_c_1"]
                last = t >= t[-1] - 2.0
                ax.step(t[last], dtau[last], where="post", color=colour, lw=1, label=f"M = {M}")
            ax.set_title(f"{plant}, joint 1", fontsize=9)
            ax.set_xlabel("t [s]")
            ax.set_ylabel("Δτ_c [N·m]")
            ax.legend(fontsize=8)
        fig.tight_layout()
        fig.savefig(args.figure, dpi=110)


if __name__ == "__main__":
    main()
