#!/usr/bin/env python3
"""Report of `mcnn reproduce suite`: architectures I-IV on every plant of examples/suite/.

Usage: suite_report.py RESULT_DIR MODE

Reads RESULT_DIR/<plant>_<I|II|III|IV|CT|ILC|PID>/summary.json and writes RESULT_DIR/report/report.md
with one long-run figure per plant (MAE per period of I, IV, ILC and the tuned PID, every joint), where
IV's run_0.csv exists a figure of its inverse circuit's internal signals over time per joint (the DCN
inputs, the DCN output x_dcn against the tanh's saturation at ±1, the Purkinje range's scale p_scale
and the four weights of each channel), the chatter of its torque correction (mean |Δτ_c| change per
tick at 100 s and at the end, and at the end as a fraction of the effort limit T, flagged above
CHATTER_LIMIT), the change per tick of the torque the motors apply (summary.json's torque_change, every
repetition: the weak PID's command plus the correction within the effort limit) in the period at 100 s
and in the final one, flagged the same way, and one JSON of the tabled numbers; it lists the joints where IV loses to ILC or to the tuned PID. Per joint: the final-period MAE of each architecture (mean and 95 % CI over the repetitions),
IV against I, whether IV meets the suite's target (at least 70 % lower than I wherever I's error
exceeds 0.05 rad, docs/model.md §9), and IV's creep ratio: the final period's MAE over the MAE of the
period that contains 100 s (target: at most 1.2). Needs numpy and matplotlib.
"""
import json
import math
import os
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402
from reproduction_report import load, load_run  # noqa: E402  (summary.json; run CSV columns)

ARCHS = ["I", "II", "III", "IV"]
BASELINES = ["CT", "ILC", "PID"]  # computed torque (the floor); iterative learning control; tuned position PID
TARGET_DROP = 0.70       # IV at least 70 % below I ...
TARGET_WHERE = 0.05      # ... on joints whose I error exceeds this [rad]
CREEP_TIME = 100.0       # s
CREEP_LIMIT = 1.2
CHATTER_LIMIT = 0.05    # late |Δτ_c| change per tick, as a fraction of the inverse output gain T


def completed(summary):
    """How many repetitions ran to the end (summary.json's MAE statistics cover only these)."""
    return sum(1 for r in summary["repetitions"] if r["completed"])


def cell(summary, n):
    """Final-period MAE of joint n, mean ± 95 % CI, or why there is none."""
    if completed(summary) == 0:
        return f"diverged (0 of {len(summary['repetitions'])})"
    return f"{summary['mae_mean'][n][-1]:.4f} ± {summary['mae_ci95'][n][-1]:.4f}"


def final(summary, n):
    return summary["mae_mean"][n][-1] if completed(summary) > 0 else float("nan")


def period_at(summary, t):
    """Index of the MAE period that contains time t (the last one if t is past the end)."""
    periods = summary["periods"]
    index = 0
    for i, start in enumerate(periods):
        if start <= t:
            index = i
    return index


def verdicts(s_i, s_iv, n):
    """Joint n's (change, target, creep) of IV against I: the relative change of the final-period MAE;
    "met", "missed" or "n/a" for the target (IV at least TARGET_DROP below I where I's final MAE exceeds
    TARGET_WHERE; a diverged run, NaN, misses); IV's final MAE over its MAE in the period containing
    CREEP_TIME (NaN when IV did not complete)."""
    i_final, iv_final = final(s_i, n), final(s_iv, n)
    change = (iv_final - i_final) / i_final if i_final > 0 else float("nan")
    if i_final > TARGET_WHERE or math.isnan(i_final):
        target = "met" if change <= -TARGET_DROP else "missed"  # False when either diverged (NaN)
    else:
        target = "n/a"
    at = s_iv["mae_mean"][n][period_at(s_iv, CREEP_TIME)] if completed(s_iv) else float("nan")
    creep = iv_final / at if at > 0 else float("nan")
    return change, target, creep


def applied_torque_change(summary, joints):
    """Mean |u(k) − u(k−1)| [N·m per tick] of the torque the motors apply (summary.json's torque_change,
    the mean over the completed repetitions) in the period containing CREEP_TIME and in the final period,
    as two lists; None for a summary without it or with no completed repetition."""
    if "torque_change_mean" not in summary or not completed(summary):
        return None
    at = period_at(summary, CREEP_TIME)
    rows = summary["torque_change_mean"]
    return [rows[n][at] for n in range(joints)], [rows[n][-1] for n in range(joints)]


def effort_limits(summary, joints):
    """The plant's effort limits per joint [N·m] (summary.json's config.effort_limit), NaN where it has none."""
    limit = summary["config"].get("effort_limit") or []
    return [float(v) for v in limit] if len(limit) == joints else [float("nan")] * joints


def flagged(late, scale):
    """(late / scale per joint, NaN without a scale; the 1-based joints above CHATTER_LIMIT)."""
    relative = [b / g if g else float("nan") for b, g in zip(late, scale)] if scale else [float("nan")] * len(late)
    return relative, [f"{n + 1}" for n, r in enumerate(relative) if r > CHATTER_LIMIT]


def chatter(run, joints, window=20.0, start=CREEP_TIME):
    """IV's torque-correction chatter per joint: the mean |Δτ_c(k) − Δτ_c(k−1)| [N·m per tick] over
    [start, start + window) and over the run's last `window` seconds, as two lists (None without the columns)."""
    names = ["time"] + [f"dtau_c_{n}" for n in range(1, joints + 1)]
    if any(name not in run for name in names) or len(run["time"]) < 3:
        return None
    t = run["time"]
    end = t[-1] + (t[1] - t[0])

    def mean_change(lo, hi, column):
        x = column[(t >= lo) & (t < hi)]
        return float(np.mean(np.abs(np.diff(x)))) if len(x) > 1 else float("nan")
    return ([mean_change(start, start + window, run[f"dtau_c_{n}"]) for n in range(1, joints + 1)],
            [mean_change(end - window, end, run[f"dtau_c_{n}"]) for n in range(1, joints + 1)])


def circuit_layout(result_dir, plant, circuit="inv"):
    """(channels per joint, per-channel signal names) of IV's circuit from its columns.json, or None."""
    try:
        with open(os.path.join(result_dir, f"{plant}_IV", "columns.json")) as f:
            layout = json.load(f)["circuits"][circuit]
        return layout["channels"], layout["per_channel"]
    except (OSError, KeyError, ValueError):
        return None


def signal_columns(joints, layout, circuit="inv"):
    """The run-CSV columns the IV section reads: time, Δτ_c, and the circuit's per-joint and per-channel signals."""
    channels, per_channel = layout
    names = ["time"] + [f"dtau_c_{n}" for n in range(1, joints + 1)]
    names += [f"{circuit}_{k}_{n}" for n in range(1, joints + 1) for k in ("dcn_pc", "dcn_mf", "dcn_io", "x_dcn", "p_scale")]
    names += [f"{circuit}_{w}_{n}_{c}" for n in range(1, joints + 1) for c in range(1, channels + 1) for w in per_channel]
    return set(names)


def internal_signals_figure(run, joints, layout, png_path, circuit="inv", points=600):
    """IV's circuit signals of repetition 0 over time, one column per joint; False if the run lacks them."""
    if f"{circuit}_x_dcn_1" not in run:
        return False
    channels, per_channel = layout
    every = max(1, len(run["time"]) // points)
    data = {k: v[::every] for k, v in run.items()}
    t = data["time"]
    colours = ("tab:orange", "tab:red", "tab:blue", "tab:green", "tab:purple", "tab:brown")
    fig, axes = plt.subplots(3, joints, figsize=(3.2 * joints, 6.6), squeeze=False, sharex=True)
    for n in range(1, joints + 1):
        top, middle, bottom = axes[0][n - 1], axes[1][n - 1], axes[2][n - 1]
        for k, colour in (("dcn_pc", "tab:red"), ("dcn_mf", "tab:blue"), ("dcn_io", "tab:green")):
            top.plot(t, data[f"{circuit}_{k}_{n}"], color=colour, lw=0.8, label=k)
        middle.plot(t, data[f"{circuit}_x_dcn_{n}"], color="black", lw=0.8, label="x_dcn")
        if f"{circuit}_p_scale_{n}" in data:
            middle.plot(t, data[f"{circuit}_p_scale_{n}"], color="tab:purple", lw=0.8, label="p_scale")
        for bound in (-1.0, 1.0):
            middle.axhline(bound, color="gray", lw=0.5, ls=":")
        for w, colour in zip(per_channel, colours):
            for c in range(1, channels + 1):
                name = f"{circuit}_{w}_{n}_{c}"
                if name in data:
                    bottom.plot(t, data[name], color=colour, lw=0.8, ls="-" if c == 1 else "--",
                                label=f"{w} c{c}")
        top.set_title(f"joint {n}", fontsize=9)
        bottom.set_xlabel("t [s]")
    axes[0][0].set_ylabel("DCN inputs")
    axes[1][0].set_ylabel("x_dcn, p_scale")
    axes[2][0].set_ylabel("weights")
    for row in axes:
        row[0].legend(fontsize=6)
    fig.tight_layout()
    fig.savefig(png_path, dpi=80)
    plt.close(fig)
    return True


def main():
    result_dir, mode = sys.argv[1], sys.argv[2]
    plants = sorted({d.rsplit("_", 1)[0] for d in os.listdir(result_dir)
                     if os.path.isdir(os.path.join(result_dir, d)) and d.rsplit("_", 1)[-1] in ARCHS + BASELINES})
    out = os.path.join(result_dir, "report")
    os.makedirs(out, exist_ok=True)
    lines = [f"# Plant suite, mode `{mode}`", "",
             "Final-period MAE [rad], mean ± 95 % CI over the repetitions. *IV vs I*: change of IV against I. "
             f"*target*: IV at least {TARGET_DROP:.0%} below I where I exceeds {TARGET_WHERE} rad (n/a elsewhere). "
             f"*creep*: IV's final-period MAE over its MAE at {CREEP_TIME:.0f} s (target ≤ {CREEP_LIMIT}). "
             "*CT*: computed torque with the plant's exact inverse dynamics, the floor (no weak PID). "
             "*ILC*: iterative learning control on the weak PID. "
             "*PID*: a position PID tuned per plant by the pole-placement rule of docs/model.md §9.4 "
             "(it replaces the weak PID).", ""]
    table = {}
    met = missed = 0
    rough_total = []  # joints whose correction chatters above CHATTER_LIMIT at the end
    applied_total = []  # joints whose applied torque (torque_change) chatters above CHATTER_LIMIT at the end
    losses = {b: [] for b in ("ILC", "PID")}  # joints where IV's final MAE is above the baseline's
    for plant in plants:
        s = {a: load(result_dir, f"{plant}_{a}") for a in ARCHS}
        baseline = {b: load(result_dir, f"{plant}_{b}") for b in BASELINES}
        if any(v is None for v in s.values()):
            lines += [f"## {plant}", "", "incomplete: some architectures have no summary.json", ""]
            continue
        joints = len(s["I"]["mae_mean"])
        reps = len(s["IV"]["mae"][0][-1])
        lines += [f"## {plant}", "", f"{joints} joints, {reps} repetitions, {s['IV']['config']['duration']:.0f} s.", "",
                  "| joint | I | II | III | IV | IV vs I | target | creep | CT | ILC | PID |",
                  "|---|---|---|---|---|---|---|---|---|---|---|"]
        table[plant] = []
        fig, axes = plt.subplots(1, joints, figsize=(3.2 * joints, 2.8), squeeze=False)
        for n in range(joints):
            cells = [cell(s[a], n) for a in ARCHS]
            iv_final = final(s["IV"], n)
            change, target, creep = verdicts(s["I"], s["IV"], n)
            met += target == "met"
            missed += target == "missed"
            verdict = "**missed**" if target == "missed" else target
            creep_cell = f"{creep:.2f}" if creep <= CREEP_LIMIT else f"**{creep:.2f}**"  # NaN (diverged) in bold
            extra = " | ".join(cell(baseline[b], n) if baseline[b] else "—" for b in BASELINES)
            lines.append(f"| {n + 1} | " + " | ".join(cells) + f" | {change:+.0%} | {verdict} | {creep_cell} | {extra} |")
            finals = {a: final(s[a], n) for a in ARCHS}
            for b in BASELINES:
                if baseline[b]:
                    finals[b] = final(baseline[b], n)
            for b in losses:
                if b in finals and not finals[b] >= iv_final:  # NaN (IV diverged) counts as a loss
                    losses[b].append(f"{plant} {n + 1}")
            table[plant].append({"final": finals, "iv_vs_i": change,
                                 "target": verdict.strip("*"), "creep": creep})
            ax = axes[0][n]
            runs = [("I", s["I"], "tab:gray"), ("IV", s["IV"], "tab:green"),
                    ("ILC", baseline["ILC"], "tab:orange"), ("PID", baseline["PID"], "tab:blue")]
            for name, summary, colour in runs:
                if summary and completed(summary):
                    ax.plot(summary["periods"], summary["mae_mean"][n], color=colour, label=name, lw=1)
            ax.set_yscale("log")
            ax.set_title(f"joint {n + 1}", fontsize=9)
            ax.set_xlabel("t [s]")
        axes[0][0].set_ylabel("MAE [rad]")
        axes[0][0].legend(fontsize=8)
        fig.tight_layout()
        fig.savefig(os.path.join(out, f"{plant}.png"), dpi=90)
        plt.close(fig)
        settings = s["IV"]["repetitions"][0].get("auto_settings")
        lines += ["", f"![{plant}]({plant}.png)", ""]
        layout = circuit_layout(result_dir, plant)
        run = load_run(result_dir, f"{plant}_IV", columns=signal_columns(joints, layout)) if layout else None
        if run and internal_signals_figure(run, joints, layout, os.path.join(out, f"{plant}_IV_signals.png")):
            lines += ["IV's inverse circuit over time (repetition 0): DCN inputs, x_dcn (the tanh saturates at ±1) "
                      "and p_scale, the weights per channel (c1 position, c2 velocity).", "",
                      f"![{plant} IV signals]({plant}_IV_signals.png)", ""]
        jitter = chatter(run, joints) if run else None
        if jitter:
            early, late = jitter
            gain = settings.get("inverse_output_gain") if settings else None
            relative, rough = flagged(late, gain)
            rough_total += [f"{plant} {j}" for j in rough]
            lines += [f"IV's torque-correction chatter (repetition 0), mean |Δτ_c(k) − Δτ_c(k−1)| per tick "
                      f"[N·m] at {CREEP_TIME:.0f}–{CREEP_TIME + 20:.0f} s → the last 20 s, per joint: " +
                      ", ".join((f"{a:.3g} → {b:.3g}" if a == a else f"— → {b:.3g}") +
                                (f" ({r:.1%} of T)" if r == r else "") for a, b, r in zip(early, late, relative)) +
                      " (— : the run is shorter; T the inverse output gain, the effort limit). "
                      f"Above {CHATTER_LIMIT:.0%} of T per tick at the end: " +
                      (", ".join(f"joint {j}" for j in rough) if rough else "none") + ".", ""]
            for n, row in enumerate(table[plant]):
                row["chatter"] = [early[n], late[n], relative[n]]
        # What the motors apply (the weak PID's command plus the correction, after any actuator lag, within
        # the effort limits): summary.json's torque_change, every repetition, no CSV needed.
        applied = applied_torque_change(s["IV"], joints)
        if applied:
            a_early, a_late = applied
            a_rel, a_rough = flagged(a_late, effort_limits(s["IV"], joints))
            applied_total += [f"{plant} {j}" for j in a_rough]
            lines += ["The applied torque's change per tick (all repetitions, summary.json's torque_change: mean "
                      "|u(k) − u(k−1)| of the torque the motors apply, the weak PID's command plus the correction "
                      f"within the effort limit) [N·m], in the period at {CREEP_TIME:.0f} s → the final period, per "
                      "joint: " + ", ".join(f"{a:.3g} → {b:.3g}" + (f" ({r:.1%} of the limit)" if r == r else "")
                                           for a, b, r in zip(a_early, a_late, a_rel)) +
                      f". Above {CHATTER_LIMIT:.0%} of the limit per tick at the end: " +
                      (", ".join(f"joint {j}" for j in a_rough) if a_rough else "none") + ".", ""]
            for n, row in enumerate(table[plant]):
                row["applied_torque_change"] = [a_early[n], a_late[n], a_rel[n]]
        if settings:
            lines += ["Derived settings (repetition 0): " + ", ".join(
                f"{k} {[round(v, 4) for v in settings[k]]}" for k in
                ("position_error_range", "velocity_error_range", "inverse_output_gain", "forward_output_gain")) +
                f" (torque from {settings['torque_source']}).", ""]
    lines.insert(4, f"IV meets the target on {met} of {met + missed} joints where it applies.")
    where = [f"IV is above the {b} baseline on {len(v)} joints: {', '.join(v) if v else 'none'}." for b, v in
             losses.items()]
    where.append(f"IV's torque correction changes by more than {CHATTER_LIMIT:.0%} of the effort limit per tick "
                 f"at the end (chatter, repetition 0) on {len(rough_total)} joints: "
                 f"{', '.join(rough_total) if rough_total else 'none'}.")
    where.append(f"IV's applied torque (the weak PID's command plus the correction) changes by more than "
                 f"{CHATTER_LIMIT:.0%} of the effort limit per tick in the final period (mean of the repetitions) on "
                 f"{len(applied_total)} joints: {', '.join(applied_total) if applied_total else 'none'}.")
    lines[5:5] = ["", *where]
    lines.insert(len(where) + 6, "")
    with open(os.path.join(out, "report.md"), "w") as f:
        f.write("\n".join(lines) + "\n")
    with open(os.path.join(out, "suite.json"), "w") as f:
        json.dump({"mode": mode, "plants": table}, f, indent=1)


if __name__ == "__main__":
    main()
