"""Figures of the study reports (matplotlib, headless). Each function returns the PNG path, or None
when there is nothing to draw. Means and 95 % CIs (1.96 s/√n) leave out diverged runs (inf)."""
from __future__ import annotations

import json
import math
import pathlib


def _plt():
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    return plt


def _save(plt, fig, path):
    fig.tight_layout()
    path = pathlib.Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    fig.savefig(path, dpi=110)
    plt.close(fig)
    return path


def mean_ci(values):
    """(mean, 95 % half-width, n) of the finite values; (inf, 0, 0) if there are none."""
    v = [x for x in values if math.isfinite(x)]
    if not v:
        return math.inf, 0.0, 0
    m = sum(v) / len(v)
    if len(v) < 2:
        return m, 0.0, len(v)
    sd = math.sqrt(sum((x - m) ** 2 for x in v) / (len(v) - 1))
    return m, 1.96 * sd / math.sqrt(len(v)), len(v)


def _key(v):
    return json.dumps(v, sort_keys=True) if isinstance(v, (list, dict)) else v


def _numeric(values):
    return all(isinstance(v, (int, float)) and not isinstance(v, bool) for v in values)


def mae_against(rows, name, path):
    """Mean Σ final MAE against the values of parameter `name`, one line per experiment."""
    values = sorted({_key(r[name]) for r in rows if r[name] != ""}, key=lambda v: (str(type(v)), v))
    if len(values) < 2:
        return None
    plt = _plt()
    fig, ax = plt.subplots(figsize=(5.5, 3.6))
    numeric = _numeric(values)
    for experiment in sorted({r["experiment"] for r in rows}):
        xs, ms, cis = [], [], []
        for i, v in enumerate(values):
            m, ci, n = mean_ci([r["final_mae_sum"] for r in rows if r["experiment"] == experiment and _key(r[name]) == v])
            if n:
                xs.append(v if numeric else i)
                ms.append(m)
                cis.append(ci)
        ax.errorbar(xs, ms, yerr=cis, marker="o", capsize=3, label=experiment)
    if numeric and min(values) > 0 and max(values) / min(values) >= 10:
        ax.set_xscale("log")
    if not numeric:
        ax.set_xticks(range(len(values)), [str(v) for v in values])
    ax.set_xlabel(name)
    ax.set_ylabel("Σ final-period MAE [rad]")
    ax.legend(fontsize=7)
    return _save(plt, fig, path)


def full_grid(rows, a, b):
    """Whether parameters a and b take every combination of their values (≥ 2 each) in `rows`."""
    va = {_key(r[a]) for r in rows if r[a] != ""}
    vb = {_key(r[b]) for r in rows if r[b] != ""}
    pairs = {(_key(r[a]), _key(r[b])) for r in rows if r[a] != "" and r[b] != ""}
    return len(va) >= 2 and len(vb) >= 2 and len(pairs) == len(va) * len(vb)


def heat_map(rows, a, b, path):
    """Mean Σ final MAE over the grid of parameters a × b (all experiments), one panel per experiment."""
    va = sorted({_key(r[a]) for r in rows if r[a] != ""}, key=lambda v: (str(type(v)), v))
    vb = sorted({_key(r[b]) for r in rows if r[b] != ""}, key=lambda v: (str(type(v)), v))
    if len(va) < 2 or len(vb) < 2:
        return None
    plt = _plt()
    experiments = sorted({r["experiment"] for r in rows})
    fig, axes = plt.subplots(1, len(experiments), figsize=(4.6 * len(experiments), 3.8), squeeze=False)
    for ax, experiment in zip(axes[0], experiments):
        grid = [[mean_ci([r["final_mae_sum"] for r in rows if r["experiment"] == experiment and _key(r[a]) == x
                          and _key(r[b]) == y])[0] for x in va] for y in vb]
        finite = [g for row in grid for g in row if math.isfinite(g)]
        from matplotlib.colors import LogNorm
        norm = LogNorm() if finite and min(finite) > 0 and max(finite) / min(finite) > 10 else None  # wide: log colours
        im = ax.imshow([[g if math.isfinite(g) else float("nan") for g in row] for row in grid], origin="lower",
                       cmap="viridis_r", aspect="auto", norm=norm)
        for j, row in enumerate(grid):
            for i, g in enumerate(row):
                ax.text(i, j, f"{g:.3g}" if math.isfinite(g) else "div", ha="center", va="center", fontsize=7,
                        color="w" if finite and math.isfinite(g) and g > _middle(finite, norm) else "k")
        ax.set_xticks(range(len(va)), [f"{v:.3g}" if isinstance(v, float) else str(v) for v in va], fontsize=7)
        ax.set_yticks(range(len(vb)), [f"{v:.3g}" if isinstance(v, float) else str(v) for v in vb], fontsize=7)
        ax.set_xlabel(a, fontsize=8)
        ax.set_ylabel(b, fontsize=8)
        ax.set_title(experiment, fontsize=8)
        fig.colorbar(im, ax=ax, label="Σ final MAE [rad]")
    return _save(plt, fig, path)


def _middle(values, norm):
    """The value at the middle of the colour scale: dark cells (above it) get white text."""
    lo, hi = min(values), max(values)
    return math.sqrt(lo * hi) if norm is not None else (lo + hi) / 2


def ranked_settings(rows, names):
    """[(setting, mean, ci, n, diverged)] over all experiments and seeds, best (lowest mean) first."""
    groups = {}
    for r in rows:
        setting = {n: r[n] for n in names if r[n] != ""}
        groups.setdefault(json.dumps(setting, sort_keys=True, default=str), (setting, []))[1].append(r)
    out = []
    for setting, rs in groups.values():
        m, ci, n = mean_ci([r["final_mae_sum"] for r in rs])
        out.append((setting, m, ci, n, sum(1 for r in rs if not math.isfinite(r["final_mae_sum"]))))
    return sorted(out, key=lambda t: t[1])


def history(values, states, path, title):
    """Optimisation history: each trial's objective (pruned ones marked) and the best so far."""
    plt = _plt()
    fig, ax = plt.subplots(figsize=(6, 3.6))
    xs = [i for i, v in enumerate(values) if v is not None and math.isfinite(v)]
    ys = [values[i] for i in xs]
    complete = [i for i in xs if states[i] == "COMPLETE"]
    pruned = [i for i in xs if states[i] != "COMPLETE"]
    ax.scatter(complete, [values[i] for i in complete], s=14, label="complete")
    if pruned:
        ax.scatter(pruned, [values[i] for i in pruned], s=14, marker="x", label="pruned (last reported)")
    best, run = [], math.inf
    for i in range(len(values)):
        if states[i] == "COMPLETE" and values[i] is not None:
            run = min(run, values[i])
        best.append(run)
    ax.plot(range(len(values)), [b if math.isfinite(b) else float("nan") for b in best], "k-", lw=1, label="best")
    if ys and min(ys) > 0:
        ax.set_yscale("log")
    ax.set_xlabel("trial")
    ax.set_ylabel("objective")
    ax.set_title(title, fontsize=9)
    ax.legend(fontsize=7)
    return _save(plt, fig, path)


def bars(names, values, path, xlabel):
    """Horizontal bars, e.g. parameter importances."""
    if not names:
        return None
    plt = _plt()
    fig, ax = plt.subplots(figsize=(6, 0.45 * len(names) + 1.2))
    ax.barh(range(len(names)), values)
    ax.set_yticks(range(len(names)), names, fontsize=7)
    ax.invert_yaxis()
    ax.set_xlabel(xlabel)
    return _save(plt, fig, path)


def slices(params, values, path, log_names=()):
    """One panel per parameter: objective against the parameter's value over the complete trials."""
    names = sorted({k for p in params for k in p})
    if not names:
        return None
    plt = _plt()
    cols = min(3, len(names))
    rows_ = (len(names) + cols - 1) // cols
    fig, axes = plt.subplots(rows_, cols, figsize=(4 * cols, 3 * rows_), squeeze=False)
    for ax, name in zip(axes.flat, names):
        pts = [(p[name], v) for p, v in zip(params, values) if name in p and v is not None and math.isfinite(v)]
        if pts and _numeric([x for x, _ in pts]):
            ax.scatter([x for x, _ in pts], [y for _, y in pts], s=12, c=range(len(pts)), cmap="viridis")
            if name in log_names:
                ax.set_xscale("log")
        elif pts:
            labels = sorted({str(x) for x, _ in pts})
            ax.scatter([labels.index(str(x)) for x, _ in pts], [y for _, y in pts], s=12)
            ax.set_xticks(range(len(labels)), labels)
        ax.set_xlabel(name, fontsize=7)
        ax.set_ylabel("objective", fontsize=7)
    for ax in list(axes.flat)[len(names):]:
        ax.axis("off")
    return _save(plt, fig, path)


def pareto(values, front, path, labels):
    """The complete trials' two objectives, with the Pareto front joined."""
    plt = _plt()
    fig, ax = plt.subplots(figsize=(5.5, 4))
    ax.scatter([v[0] for v in values], [v[1] for v in values], s=12, alpha=0.5, label="complete")
    f = sorted(front)
    ax.plot([v[0] for v in f], [v[1] for v in f], "ro-", ms=4, lw=1, label="Pareto front")
    ax.set_xlabel(labels[0], fontsize=8)
    ax.set_ylabel(labels[1], fontsize=8)
    ax.legend(fontsize=7)
    return _save(plt, fig, path)
