"""The suite's plants run far past the creep target's 1 200 s (docs/benchmarks.md § Plant suite, "Past
1 200 s"; issue 11's "keeps the corrected error down indefinitely").

For every plant given, runs IV in automatic mode (the suite's settings, nothing else changed) for
--duration seconds, --reps repetitions, with repetition 0's CSV, and prints a markdown table per joint:
the MAE [rad] at each mark (mean over the repetitions; the 100 s mark is the MAE period containing
100 s, as the suite's creep ratio uses, every later mark the mean of the periods of the 200 s before
it), the ratio of the last mark to 1 200 s, and from repetition 0 the inverse circuit's position-channel
IO–DCN weight and velocity-channel PF–PC weight at the marks (the weights that keep drifting,
docs/model.md §9.3) and the correction's chatter over the last 20 s before each mark (mean
|Δτ_c(k) − Δτ_c(k − 1)| [N·m per tick], as scripts/suite_report.py measures it). With --figure PNG it
draws every plant's MAE per period against time, one panel per plant.

Run: /usr/bin/python3 bench/long_run.py --mcnn build/apps/mcnn --duration 7200 --reps 2 \\
         --out /tmp/long_run --figure docs/figures/suite_long_run.png
(about 10 minutes on 2 cores for the ten plants; the CSVs take about 3 GB in --out).
"""
import argparse
import math
import pathlib
import sys

import numpy as np

ROOT = pathlib.Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT / "scripts"))
from reproduction_report import load_run  # noqa: E402  (a run CSV as {column: array})
from suite_report import chatter, period_at  # noqa: E402  (the correction's chatter; the MAE period containing a time)
from suite_variant import run_variant, suite_plants  # noqa: E402  (a suite plant with extra keys)


def mae_at(summary, n, t, window=200.0):
    """Joint n's MAE at mark t: the period containing t for t ≤ 100 s, else the mean of the periods
    that start in (t − window, t]."""
    periods, mae = summary["periods"], summary["mae_mean"][n]
    if t <= 100.0:
        return mae[period_at(summary, t)]
    chosen = [m for start, m in zip(periods, mae) if t - window < start <= t]
    return float(np.mean(chosen)) if chosen else float("nan")


def at_marks(run, column, marks, dt):
    """Repetition 0's column at each mark (its value at the mark)."""
    if run is None or column not in run:
        return [float("nan")] * len(marks)
    x = run[column]
    return [float(x[k - 1]) if (k := min(len(x), int(round(t / dt)))) > 0 else float("nan") for t in marks]


def main():
    a = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    a.add_argument("--mcnn", default=str(ROOT / "build" / "apps" / "mcnn"))
    a.add_argument("--duration", type=float, default=7200.0)
    a.add_argument("--reps", type=int, default=2)
    a.add_argument("--jobs", type=int, default=2)
    a.add_argument("--plants", nargs="+", default=suite_plants())
    a.add_argument("--marks", type=float, nargs="+", default=[100, 1200, 3600, 7200])
    a.add_argument("--out", default="/tmp/long_run")
    a.add_argument("--figure", help="PNG of the MAE per period against time")
    args = a.parse_args()
    out = pathlib.Path(args.out)
    out.mkdir(parents=True, exist_ok=True)
    marks = [t for t in args.marks if t <= args.duration]
    last = marks[-1]
    head = " / ".join(f"{t:g}" for t in marks)
    print(f"| plant | joint | MAE at {head} s [rad] | {last:g} s / 1 200 s | w_iodcn (position) | "
          f"w_pfpc (velocity) | chatter [N·m per tick] |\n|---|---|---|---|---|---|---|")
    curves = {}
    for plant in args.plants:
        name = f"{plant}_IV_{args.duration:g}"
        s = run_variant(args.mcnn, out, plant, name, f"duration: {args.duration:g}\ncontroller: {{architecture: IV}}\n",
                        args.reps, args.jobs, csv=True)
        joints = len(s["mae_mean"])
        dt = s["config"]["dt"]
        wanted = {f"inv_w_iodcn_{n}_1" for n in range(1, joints + 1)} | \
                 {f"inv_w_pfpc_{n}_2" for n in range(1, joints + 1)} | {f"dtau_c_{n}" for n in range(1, joints + 1)} | {"time"}
        run = load_run(str(out), name, columns=wanted)
        curves[plant] = (s["periods"], s["mae_mean"])
        # The suite report's chatter over the 20 s before each mark (its first window, started there).
        jitter = [chatter(run, joints, 20.0, t - 20.0) if run else None for t in marks]
        for n in range(joints):
            m = [mae_at(s, n, t) for t in marks]
            ratio = m[-1] / mae_at(s, n, 1200.0) if 1200.0 in marks and mae_at(s, n, 1200.0) > 0 else math.nan
            w_io = at_marks(run, f"inv_w_iodcn_{n + 1}_1", marks, dt)
            w_pf = at_marks(run, f"inv_w_pfpc_{n + 1}_2", marks, dt)
            jit = [j[0][n] if j else float("nan") for j in jitter]
            cell = "**{:.2f}**" if ratio > 1.2 else "{:.2f}"
            print(f"| {plant} | {n + 1} | " + " / ".join(f"{v:.4f}" for v in m) + " | " + cell.format(ratio) + " | " +
                  " / ".join(f"{v:.2f}" for v in w_io) + " | " + " / ".join(f"{v:.0f}" for v in w_pf) + " | " +
                  " / ".join(f"{v:.2f}" for v in jit) + " |", flush=True)
        (out / name / "run_0.csv").unlink(missing_ok=True)  # hundreds of MB each: only the table needs it
    if args.figure:
        import matplotlib
        matplotlib.use("Agg")
        import matplotlib.pyplot as plt
        cols = 5
        rows = math.ceil(len(curves) / cols)
        fig, axes = plt.subplots(rows, cols, figsize=(3.2 * cols, 2.6 * rows), squeeze=False)
        for ax, (plant, (periods, mae)) in zip(axes.flat, curves.items()):
            for n, m in enumerate(mae):
                ax.plot(periods, m, lw=0.6, label=f"joint {n + 1}")
            ax.set_yscale("log")
            ax.axvline(1200, color="gray", lw=0.5, ls="--")
            ax.set_title(plant, fontsize=8)
            ax.set_xlabel("t [s]", fontsize=7)
            ax.tick_params(labelsize=6)
        for ax in list(axes.flat)[len(curves):]:
            ax.axis("off")
        axes[0][0].set_ylabel("MAE per period [rad]", fontsize=7)
        fig.suptitle(f"IV, automatic settings, {args.duration:g} s, mean of {args.reps} repetitions "
                     "(dashed: the creep target's 1 200 s)", fontsize=9)
        fig.tight_layout()
        fig.savefig(args.figure, dpi=90)


if __name__ == "__main__":
    main()
