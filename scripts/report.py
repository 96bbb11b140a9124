#!/usr/bin/env python3
"""Report of one `mcnn run` result folder: DIR/report.html (self-contained) and the figures as SVG.

Figures: MAE per period with 95 % confidence bands per joint; position tracking, torque contributions
(τ_fb, Δτ_c, τ_tot) and synaptic weights of repetition 0. Usage: report.py DIR
"""
import csv
import html
import json
import os
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402


STATISTICS = ("mae_mean", "mae_std", "mae_ci95", "dtau_c_mean")  # joint → period, null without a completed run


def read_summary(path):
    """A summary.json, its null statistics (no completed repetition in that period) as NaN."""
    with open(path) as f:
        s = json.load(f)
    for k in STATISTICS:
        if isinstance(s.get(k), list):
            s[k] = [[float("nan") if v is None else v for v in row] for row in s[k]]
    return s


def columns_schema(folder):
    """columns.json of a result folder; for folders written before it existed, the four rules' weights."""
    path = os.path.join(folder, "columns.json")
    if os.path.exists(path):
        with open(path) as f:
            return json.load(f)
    legacy = {"weights": ["w_pfpc", "w_pcdcn", "w_mfdcn", "w_iodcn"], "channels": 2}
    circuits = {}
    run0 = os.path.join(folder, "run_0.csv")
    header = open(run0).readline().strip().split(",") if os.path.exists(run0) else []
    for p, role in (("inv", "inverse"), ("fwd", "forward")):
        if f"{p}_w_iodcn_1_1" in header:
            circuits[p] = dict(legacy, role=role)
    return {"circuits": circuits}

def read_run(path):
    with open(path, newline="") as f:
        rows = list(csv.reader(f))
    names = rows[0]
    data = np.array([[float(x) for x in r] for r in rows[1:]]) if len(rows) > 1 else np.zeros((0, len(names)))
    return {n: data[:, i] for i, n in enumerate(names)}


def mae_figure(summaries, labels, path):
    joints = len(summaries[0]["mae_mean"])
    fig, axes = plt.subplots(1, joints + 1, figsize=(4.2 * (joints + 1), 3.4), constrained_layout=True)
    for s, label in zip(summaries, labels):
        t = np.array(s["periods"]) + 0.5 * (s["periods"][1] - s["periods"][0] if len(s["periods"]) > 1 else 0)
        total = np.zeros(len(t))
        for n in range(joints):
            m, c = np.array(s["mae_mean"][n]), np.array(s["mae_ci95"][n])
            axes[n].plot(t, m, label=label)
            axes[n].fill_between(t, m - c, m + c, alpha=0.25)
            total += m
        axes[joints].plot(t, total, label=label)
    for n in range(joints):
        axes[n].set_title(f"joint {n + 1}")
        axes[n].set_ylabel("MAE of the position error [rad]")
    axes[joints].set_title("sum over joints")
    for ax in axes:
        ax.set_xlabel("time [s]")
        ax.set_yscale("log")
        ax.grid(alpha=0.3)
    axes[joints].legend(fontsize=8)
    fig.savefig(path)
    fig.savefig(path[:-4] + ".png", dpi=90)
    plt.close(fig)


def run_figures(run, joints, folder):
    t = run["time"]
    out = []
    fig, axes = plt.subplots(joints, 1, figsize=(9, 2.4 * joints), sharex=True, constrained_layout=True, squeeze=False)
    for n in range(1, joints + 1):
        ax = axes[n - 1][0]
        ax.plot(t, run[f"q_r_{n}"], "k--", lw=0.8, label="reference")
        ax.plot(t, run[f"q_{n}"], lw=0.8, label="joint")
        ax.set_ylabel(f"q{n} [rad]")
        ax.grid(alpha=0.3)
    axes[0][0].legend(fontsize=8)
    axes[-1][0].set_xlabel("time [s]")
    fig.suptitle("position tracking (repetition 0)")
    fig.savefig(f"{folder}/tracking.svg")
    plt.close(fig)
    out.append("tracking.svg")

    fig, axes = plt.subplots(joints, 1, figsize=(9, 2.4 * joints), sharex=True, constrained_layout=True, squeeze=False)
    for n in range(1, joints + 1):
        ax = axes[n - 1][0]
        for key, label in (("tau_fb", "τ_fb (PID)"), ("dtau_c", "Δτ_c (inverse)"), ("tau_tot", "τ_tot")):
            ax.plot(t, run[f"{key}_{n}"], lw=0.7, label=label)
        ax.set_ylabel(f"joint {n} [N·m]")
        ax.grid(alpha=0.3)
    axes[0][0].legend(fontsize=8, ncol=3)
    axes[-1][0].set_xlabel("time [s]")
    fig.suptitle("torque contributions (repetition 0)")
    fig.savefig(f"{folder}/torques.svg")
    plt.close(fig)
    out.append("torques.svg")

    # The circuits and their weights: from columns.json, written by `mcnn run` from its signal tables.
    schema = columns_schema(folder)
    circuits = list(schema["circuits"].items())
    if circuits:
        width = max(len(c["weights"]) for _, c in circuits)
        fig, axes = plt.subplots(len(circuits), width, figsize=(3.5 * width, 2.8 * len(circuits)), constrained_layout=True,
                                 squeeze=False)
        for i, (p, circuit) in enumerate(circuits):
            for j, w in enumerate(circuit["weights"]):
                ax = axes[i][j]
                for n in range(1, joints + 1):
                    for c in range(1, circuit["channels"] + 1):
                        ax.plot(t, run[f"{p}_{w}_{n}_{c}"], lw=0.7, label=f"joint {n}, ch {c}")
                ax.set_title(f"{circuit['role']} {w}")
                ax.grid(alpha=0.3)
                ax.set_xlabel("time [s]")
        axes[0][0].legend(fontsize=6)
        fig.savefig(f"{folder}/weights.svg")
        plt.close(fig)
        out.append("weights.svg")
    return out


def table(summary):
    joints = len(summary["mae_mean"])
    rows = ["<tr><th>joint</th><th>first period</th><th>final period</th><th>change</th></tr>"]
    for n in range(joints):
        m, c = summary["mae_mean"][n], summary["mae_ci95"][n]
        change = (m[-1] - m[0]) / m[0] * 100 if m[0] else float("nan")
        rows.append(f"<tr><td>{n + 1}</td><td>{m[0]:.4f} ± {c[0]:.4f}</td><td>{m[-1]:.4f} ± {c[-1]:.4f}</td><td>{change:+.0f} %</td></tr>")
    return "<table>" + "".join(rows) + "</table>"


def inline(folder, name):
    with open(f"{folder}/{name}") as f:
        svg = f.read()
    return svg[svg.find("<svg"):]


def main(folder):
    s = read_summary(f"{folder}/summary.json")
    mae_figure([s], [s["config"]["architecture"]], f"{folder}/mae.svg")
    figures = ["mae.svg"]
    try:
        figures += run_figures(read_run(f"{folder}/run_0.csv"), len(s["mae_mean"]), folder)
    except FileNotFoundError:
        pass
    done = sum(r["completed"] for r in s["repetitions"])
    notes = "".join(f"<li>repetition {r['index']} (seed {r['seed']}): {html.escape(r['message'])}</li>" for r in s["repetitions"] if r["message"])
    page = f"""<!DOCTYPE html><html><head><meta charset="utf-8"><title>{html.escape(s['name'])}</title>
<style>body{{font-family:sans-serif;max-width:1400px;margin:2em auto}} table{{border-collapse:collapse}}
td,th{{border:1px solid #ccc;padding:4px 10px;text-align:right}} pre{{background:#f5f5f5;padding:1em;overflow:auto}}</style></head><body>
<h1>{html.escape(s['name'])} — architecture {s['config']['architecture']}</h1>
<p>{done} of {len(s['repetitions'])} repetitions completed; {s['config']['duration']} s each at dt = {s['config']['dt']} s;
MAE per {s['config']['period']} s period, mean ± 95 % confidence interval over repetitions.
Wall time {s['wall_s']:.2f} s ({s['realtime_factor']:.0f}× real time per thread).</p>
{table(s)}{'<ul>' + notes + '</ul>' if notes else ''}
{''.join('<div>' + inline(folder, f) + '</div>' for f in figures)}
<h2>Experiment file</h2><pre>{html.escape(s['config']['yaml'])}</pre></body></html>"""
    with open(f"{folder}/report.html", "w") as f:
        f.write(page)
    print(f"wrote {folder}/report.html")


if __name__ == "__main__":
    main(sys.argv[1])
