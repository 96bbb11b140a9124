#!/usr/bin/env python3
"""Draws the LWPR cross demo: truth, learned surface with the receptive fields, and the error.

Reads DIR/cross_surface.csv and DIR/receptive_fields.csv written by `mcnn demo-cross --out DIR`,
writes DIR/cross.png. Usage: plot_cross.py DIR
"""
import csv
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402
from matplotlib.patches import Ellipse  # noqa: E402


def read(path):
    with open(path, newline="") as f:
        rows = list(csv.DictReader(f))
    return {k: np.array([float(r[k]) for r in rows]) for k in rows[0]}


def main(folder):
    s = read(f"{folder}/cross_surface.csv")
    rf = read(f"{folder}/receptive_fields.csv")
    n = int(round(np.sqrt(len(s["x1"]))))
    x1 = s["x1"].reshape(n, n)
    x2 = s["x2"].reshape(n, n)
    truth = s["truth"].reshape(n, n)
    pred = s["prediction"].reshape(n, n)
    mse = float(np.mean((pred - truth) ** 2))

    fig, axes = plt.subplots(1, 3, figsize=(15, 4.6), constrained_layout=True)
    levels = np.linspace(-0.1, 1.3, 29)
    for ax, z, title in ((axes[0], truth, "truth"), (axes[1], pred, f"LWPR after 20 000 samples ({len(rf['c1'])} fields)")):
        cs = ax.contourf(x1, x2, z, levels=levels, cmap="viridis")
        ax.set_title(title)
        ax.set_aspect("equal")
        ax.set_xlabel("$x_1$")
        ax.set_ylabel("$x_2$")
    fig.colorbar(cs, ax=axes[:2], shrink=0.85, label="y")
    # Receptive fields: the ellipse where the activation is exp(-1/2) (q = 1).
    for c1, c2, d11, d12, d22 in zip(rf["c1"], rf["c2"], rf["D11"], rf["D12"], rf["D22"]):
        evals, evecs = np.linalg.eigh(np.array([[d11, d12], [d12, d22]]))
        width, height = 2.0 / np.sqrt(evals)
        angle = np.degrees(np.arctan2(evecs[1, 0], evecs[0, 0]))
        axes[1].add_patch(Ellipse((c1, c2), width, height, angle=angle, fill=False, color="white", lw=0.6, alpha=0.8))
        axes[1].plot(c1, c2, ".", color="white", ms=2)
    axes[1].set_xlim(-1, 1)
    axes[1].set_ylim(-1, 1)
    err = axes[2].contourf(x1, x2, pred - truth, levels=np.linspace(-0.15, 0.15, 31), cmap="RdBu_r", extend="both")
    axes[2].set_title(f"error (MSE {mse:.4f} on this 81x81 grid)")
    axes[2].set_aspect("equal")
    axes[2].set_xlabel("$x_1$")
    fig.colorbar(err, ax=axes[2], shrink=0.85)
    fig.suptitle("LWPR, the granular layer of mcnn: y = max(exp(-10 x1^2), exp(-50 x2^2), 1.25 exp(-5 (x1^2+x2^2)))")
    fig.savefig(f"{folder}/cross.png", dpi=110)
    print(f"wrote {folder}/cross.png")


if __name__ == "__main__":
    main(sys.argv[1] if len(sys.argv) > 1 else "out/cross")
