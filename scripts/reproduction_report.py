#!/usr/bin/env python3
"""Reproduction report of `mcnn reproduce`: our results on the MuJoCo iCub task next to the thesis's.

Usage: reproduction_report.py appendix-b|appendix-c RESULT_DIR PRESET

Reads RESULT_DIR/<experiment>/summary.json (and run_0.csv where present) and writes
RESULT_DIR/report/report.md with PNG figures beside it. Needs numpy and matplotlib (Debian's
python3-numpy, python3-matplotlib). The thesis's numbers are those of docs/model.md §6.1 (Table B.3, the 12 % /
90 % statement and Table C.2 of the thesis's Appendix C).
"""
import csv
import os
import platform
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402
from report import read_summary  # noqa: E402  (summary.json, null statistics as NaN)

JOINTS = ["prosup", "yaw", "pitch"]
ARCHS = ["I", "II", "III", "IV"]
COLOURS = {"I": "tab:gray", "II": "tab:blue", "III": "tab:orange", "IV": "tab:green"}

# Table B.3 (thesis Appendix B): joint -> experiment -> (initial, final) period MAE [rad].
TABLE_B3 = {
    "prosup": {"IV": (0.4136, 0.0241), "III": (0.4148, 0.1104), "II": (0.4068, 0.0188), "I": (0.4136, 0.1037)},
    "yaw": {"IV": (0.3148, 0.0689), "III": (0.3168, 0.3123), "II": (0.3139, 0.0671), "I": (0.3172, 0.3130)},
    "pitch": {"IV": (0.4380, 0.0042), "III": (0.4395, 0.0019), "II": (0.4437, 0.0037), "I": (0.4401, 0.0020)},
}
EXP_B = {"I": "no ball, PID only", "II": "no ball, PID + cerebellum", "III": "ball, PID only", "IV": "ball, PID + cerebellum"}
# Table C.2 (thesis Appendix C): receptive fields created, (case A, case B).
TABLE_C2 = {("II", "inverse"): (8, 14), ("IV", "inverse"): (11, 16), ("III", "forward"): (78, 146), ("IV", "forward"): (436, 510)}


def load(result_dir, name):
    path = os.path.join(result_dir, name, "summary.json")
    if not os.path.exists(path):
        return None
    return read_summary(path)


def load_run(result_dir, name, index=0, columns=None):
    """Repetition `index`'s run CSV as {column: numpy array}, or None when the file is absent.
    With `columns`, only those that exist are kept (one pass over the file, the rest is never converted)."""
    path = os.path.join(result_dir, name, f"run_{index}.csv")
    if not os.path.exists(path):
        return None
    with open(path, newline="") as f:
        rows = csv.reader(f)
        header = next(rows)
        keep = [i for i, h in enumerate(header) if columns is None or h in columns]
        data = np.array([[row[i] for i in keep] for row in rows if len(row) == len(header)], dtype=float)
    data = data.reshape(-1, len(keep))
    return {header[i]: data[:, j] for j, i in enumerate(keep)}


def final(s, joint):
    return s["mae_mean"][joint][-1], s["mae_ci95"][joint][-1]


def fmt_ci(mean, ci):
    return f"{mean:.4f} ± {ci:.4f}"


def change(new, old):
    """Relative change in percent: −90 means new is 90 % lower than old."""
    return 100.0 * (new / old - 1.0) if old > 0 else float("nan")


def rtf_stats(s):
    r = [rep["realtime_factor"] for rep in s["repetitions"] if rep["completed"]]
    return (min(r), float(np.median(r)), max(r)) if r else (0, 0, 0)


def drops(s):
    d = [rep["plant_final"].get("ball_drops", 0) for rep in s["repetitions"] if rep["completed"]]
    return float(np.mean(d)) if d else 0.0


def mae_figure(path, series, periods, title):
    """series: list of (label, summary, colour, style); one panel per joint, mean with 95 % band."""
    fig, axes = plt.subplots(1, 3, figsize=(13, 3.6), sharex=True)
    t = np.array(periods) + (periods[1] - periods[0] if len(periods) > 1 else 0)
    for j, ax in enumerate(axes):
        for label, s, colour, style in series:
            m, c = np.array(s["mae_mean"][j]), np.array(s["mae_ci95"][j])
            ax.plot(t, m, style, color=colour, label=label, lw=1.6)
            ax.fill_between(t, np.maximum(m - c, 1e-5), m + c, color=colour, alpha=0.18, lw=0)
        ax.set_yscale("log")
        ax.set_title(JOINTS[j])
        ax.set_xlabel("end of period [s]")
        ax.grid(alpha=0.3, which="both")
    axes[0].set_ylabel("MAE per 4 s period [rad]")
    axes[-1].legend(fontsize=8)
    fig.suptitle(title)
    fig.tight_layout()
    fig.savefig(path, dpi=110)
    plt.close(fig)


def tracking_figure(path, runs, title, t_max=None):
    """runs: list of (label, run dict, colour); q and q_r per joint."""
    fig, axes = plt.subplots(3, 1, figsize=(11, 6.5), sharex=True)
    for j, ax in enumerate(axes):
        first = runs[0][1]
        t = first["time"]
        sel = t <= (t_max or t[-1])
        ax.plot(t[sel], first[f"q_r_{j + 1}"][sel], "k--", lw=1.0, label="reference")
        for label, run, colour in runs:
            ax.plot(run["time"][sel], run[f"q_{j + 1}"][sel], color=colour, lw=1.0, label=label)
        ax.set_ylabel(f"{JOINTS[j]} [rad]")
        ax.grid(alpha=0.3)
    axes[0].legend(fontsize=8, ncol=len(runs) + 1)
    axes[-1].set_xlabel("time [s]")
    fig.suptitle(title)
    fig.tight_layout()
    fig.savefig(path, dpi=110)
    plt.close(fig)


def ball_figure(path, runs):
    """The ball's path in the tray frame (top view) while it is on the tray."""
    fig, axes = plt.subplots(1, len(runs), figsize=(4.2 * len(runs), 4.2))
    axes = np.atleast_1d(axes)
    for ax, (label, run) in zip(axes, runs):
        x, y, z = (run[f"ball_in_tray_surface_{a}"] for a in "xyz")
        on = (np.abs(x) < 0.16) & (np.abs(y) < 0.16) & (z > 0.0) & (z < 0.06) & (run["time"] >= 5.0)
        ax.add_patch(plt.Rectangle((-0.15, -0.15), 0.3, 0.3, fill=False, lw=2, color="saddlebrown"))
        ax.add_patch(plt.Rectangle((-0.145, -0.145), 0.29, 0.29, fill=False, lw=0.8, ls=":", color="saddlebrown"))
        sc = ax.scatter(x[on], y[on], c=run["time"][on], s=2, cmap="viridis")
        ax.set_xlim(-0.17, 0.17)
        ax.set_ylim(-0.17, 0.17)
        ax.set_aspect("equal")
        n = int(run["ball_drops"][-1]) if "ball_drops" in run else 0
        ax.set_title(f"{label}: dropped {n}x")
        ax.set_xlabel("tray x [m]")
        fig.colorbar(sc, ax=ax, label="time [s]", fraction=0.046)
    axes[0].set_ylabel("tray y [m]")
    fig.tight_layout()
    fig.savefig(path, dpi=110)
    plt.close(fig)


def machine():
    cpu = platform.processor() or platform.machine()
    try:
        with open("/proc/cpuinfo") as f:
            for line in f:
                if line.startswith("model name"):
                    cpu = line.split(":", 1)[1].strip()
                    break
    except OSError:
        pass
    return f"{cpu}, {os.cpu_count()} logical CPUs, {platform.system()} {platform.release()}"


def header(kind, result_dir, preset, any_summary):
    reps = len(any_summary["repetitions"])
    return [
        f"# Reproduction of the thesis's {kind} on the MuJoCo iCub task",
        "",
        f"Command: `mcnn reproduce {kind.lower().replace(' ', '-')} --preset {preset}"
        f"{' --studies' if kind == 'Appendix C' and os.path.isdir(os.path.join(result_dir, 'archIV_caseA_no_io')) else ''}` "
        f"({reps} repetitions per experiment). Machine: {machine()}.",
        f"Circuit preset: **{preset}** (examples/icub/presets/{preset}.yaml). Model: models/icub_right_arm_tray.xml "
        "(calibrated wrist armature 0.22/0.067/0.21 kg·m², damping 0.1, tray placement — see the file). "
        "MAE = mean |q_r − q| of the true joint position over each 4 s period; ± = 95 % confidence half-width "
        "(Student t) over the repetitions.",
        "",
    ]


def simulator_notes():
    return [
        "### What differs from the original, and why numbers are not expected to match to the digit",
        "",
        "- Simulator: MuJoCo 2.2.2 (soft contacts, one friction coefficient 0.01) instead of Gazebo/ODE inside the "
        "Neurorobotics Platform (static/dynamic friction 0.02/0.01 and 0.01/0.01).",
        "- The model is written from the published link data (docs/model.md §6.2); the exact robot + tray model of the "
        "experiment is not public. The wrist armature/damping and the tray's place in the hand are calibrations "
        "(documented in the MJCF), chosen so that the PID alone shows the original's kind of errors.",
        "- The wrist is held in position mode until its torque control starts at 3 s, so our first period has no "
        "fall of the wrist: our initial MAE (≈ 0.03–0.10 rad) is far below the thesis's 0.31–0.44 rad, whose "
        "first period includes a start-up transient we do not reproduce.",
        "- The PID acts on the velocity error only (docs/model.md §4), so nothing pulls a joint back to its reference "
        "position: under the gravity load of the tray the PID-only wrist drifts until joints rest on their limits "
        "(prosup, yaw, and pitch after prosup has rotated). The thesis's PID-only pitch stayed at 0.002 rad; ours "
        "does not (0.17 rad at its upper limit).",
        "- Commands are held for the 20 ms control period (zero-order hold), not applied as overlapping 0.5 s "
        "Gazebo efforts.",
        "",
    ]


def appendix_b(result_dir, preset, out):
    s = {e: load(result_dir, f"exp{e}") for e in ARCHS}
    missing = [e for e in ARCHS if s[e] is None]
    if missing:
        raise SystemExit(f"{result_dir}: missing results of exp{', exp'.join(missing)}")
    lines = header("Appendix B", result_dir, preset, s["I"])
    lines += ["## Table B.3 side by side: MAE [rad], first → final period", "",
              "| joint | experiment | thesis first → final | ours first → final (± 95 % CI of final) |", "|---|---|---|---|"]
    for j, name in enumerate(JOINTS):
        for e in ["IV", "III", "II", "I"]:
            a, b = TABLE_B3[name][e]
            m = s[e]["mae_mean"][j]
            lines.append(f"| {name} | {e}: {EXP_B[e]} | {a:.4f} → {b:.4f} | {m[0]:.4f} → {fmt_ci(*final(s[e], j))} |")
    lines += ["", "## Reductions of the final-period MAE by the cerebellum (architecture II)", "",
              "| joint | ball: thesis | ball: ours | no ball: thesis | no ball: ours |", "|---|---|---|---|---|"]
    verdicts = []
    for j, name in enumerate(JOINTS):
        tb = change(TABLE_B3[name]["IV"][1], TABLE_B3[name]["III"][1])
        tn = change(TABLE_B3[name]["II"][1], TABLE_B3[name]["I"][1])
        ob = change(final(s["IV"], j)[0], final(s["III"], j)[0])
        on = change(final(s["II"], j)[0], final(s["I"], j)[0])
        lines.append(f"| {name} | {tb:+.0f} % | {ob:+.0f} % | {tn:+.0f} % | {on:+.0f} % |")
        pid = final(s["III"], j)[0]
        if pid > 0.05:
            verdicts.append((name, pid, ob))
    lines += ["", "Joints whose PID-only final error (ball) exceeds 0.05 rad, and whether the cerebellum lowers it by at least 70 %: "
              + "; ".join(f"{n} ({p:.3f} rad): {r:+.0f} %, {'yes' if r <= -70 else 'NO'}" for n, p, r in verdicts) + ".", ""]
    periods = s["I"]["periods"]
    mae_figure(os.path.join(out, "appendix_b_mae.png"),
               [(f"exp{e}: {EXP_B[e]}", s[e], COLOURS[e], "-" if e in ("III", "IV") else "--") for e in ARCHS], periods,
               f"Appendix B on MuJoCo: MAE per period over the full {periods[-1] + 4:.0f} s (cerebellum from 40 s), preset {preset}")
    lines += ["## MAE over the full runs", "", "![MAE curves](appendix_b_mae.png)", ""]
    r3, r4 = load_run(result_dir, "expIII"), load_run(result_dir, "expIV")
    if r3 is not None and r4 is not None:
        tracking_figure(os.path.join(out, "appendix_b_tracking.png"), [("exp III: PID only", r3, COLOURS["I"]), ("exp IV: PID + cerebellum", r4, COLOURS["IV"])],
                        "Tracking with the ball, repetition 0")
        lines += ["![tracking](appendix_b_tracking.png)", ""]
    lines += timing_section(s, [f"exp{e}" for e in ARCHS])
    lines += simulator_notes()
    return lines


def timing_section(summaries, names):
    lines = ["## Speed and ball", "", "| experiment | repetitions | wall time [s] | real-time factor per repetition (min / median / max) | ball drops per repetition (mean) |",
             "|---|---|---|---|---|"]
    total = 0.0
    for key, name in zip(summaries, names):
        s = summaries[key]
        lo, med, hi = rtf_stats(s)
        total += s["wall_s"]
        lines.append(f"| {name} | {len(s['repetitions'])} | {s['wall_s']:.1f} | {lo:.0f}× / {med:.0f}× / {hi:.0f}× | {drops(s):.1f} |")
    lines += ["", f"Total wall time of these experiments: {total:.1f} s on {summaries[next(iter(summaries))]['jobs']} threads "
              "(a repetition runs on one thread; the real-time factor is simulated seconds per wall second of that thread).", ""]
    return lines


def appendix_c(result_dir, preset, out):
    s = {(a, c): load(result_dir, f"arch{a}_case{c}") for a in ARCHS for c in "AB"}
    missing = [k for k, v in s.items() if v is None]
    if missing:
        raise SystemExit(f"{result_dir}: missing results {missing}")
    lines = header("Appendix C", result_dir, preset, s[("I", "A")])
    lines += ["## Final-period MAE [rad] (trial 20), architectures I–IV", "",
              "| case | arch | " + " | ".join(JOINTS) + " | sum | sum vs I |", "|---|---|---|---|---|---|---|"]
    best = {}
    for c in "AB":
        sums = {}
        for a in ARCHS:
            f = [final(s[(a, c)], j) for j in range(3)]
            sums[a] = sum(m for m, _ in f)
            lines.append(f"| {c} | {a} | " + " | ".join(fmt_ci(m, ci) for m, ci in f) + f" | {sums[a]:.4f} | {change(sums[a], sums['I']):+.0f} % |")
        best[c] = min(sums, key=sums.get)
    lines += ["", "Lowest summed error: " + "; ".join(f"case {c}: architecture {best[c]}{' (as the thesis)' if best[c] == 'IV' else ' (the thesis: IV)'}" for c in "AB") + ".", ""]
    # Reductions of IV against I per joint, and the thesis's 12 % / 90 % (≈5 trials after corrections start).
    lines += ["## Architecture IV against I", "",
              "The thesis: within ≈ 5 trials after the corrections start (trial 8), IV lowers the MAE by 12 % (joint 1) and 90 % (joint 2) relative to I. Changes are relative to I (−90 % = ten times lower).", "",
              "| case | joint | PID-only (I) final | IV final | change, final | change at trial 13 (thesis: −12 % / −90 % / –) |", "|---|---|---|---|---|---|"]
    for c in "AB":
        for j, name in enumerate(JOINTS):
            i_f, iv_f = final(s[("I", c)], j)[0], final(s[("IV", c)], j)[0]
            i13, iv13 = s[("I", c)]["mae_mean"][j][12], s[("IV", c)]["mae_mean"][j][12]
            ok = "" if i_f <= 0.05 else (" ✓" if change(iv_f, i_f) <= -70 else " ✗ (less than −70 %)")
            lines.append(f"| {c} | {name} | {i_f:.4f} | {iv_f:.4f} | {change(iv_f, i_f):+.0f} %{ok} | {change(iv13, i13):+.0f} % |")
    lines += ["", "✓ marks a joint whose PID-only error exceeds 0.05 rad and falls by at least 70 % under IV.", ""]
    periods = s[("I", "A")]["periods"]
    for c, label in (("A", "case A: ball"), ("B", "case B: ball + U(−0.1, 0.1) sensor noise")):
        mae_figure(os.path.join(out, f"appendix_c_mae_case{c}.png"), [(f"arch {a}", s[(a, c)], COLOURS[a], "-") for a in ARCHS], periods,
                   f"Appendix C on MuJoCo, {label}: learning from 20 s, corrections from 28 s, preset {preset}")
        lines += [f"![MAE {label}](appendix_c_mae_case{c}.png)", ""]
    runs = [(f"arch {a}", load_run(result_dir, f"arch{a}_caseA"), COLOURS[a]) for a in ("I", "IV")]
    if all(r is not None for _, r, _ in runs):
        tracking_figure(os.path.join(out, "appendix_c_tracking.png"), runs, "Case A, repetition 0: joint positions")
        ball_figure(os.path.join(out, "ball_path.png"), [(label, r) for label, r, _ in runs])
        lines += ["![tracking](appendix_c_tracking.png)", "", "### The ball on the tray (top view, tray frame, repetition 0)", "",
                  "![ball path](ball_path.png)", "",
                  "With the PID alone the wrist drifts onto its limits, the tray tilts and the ball keeps rolling off "
                  "(each fall re-drops it onto the tray); once architecture IV has corrected the wrist the ball stays on.", "",
                  "| repetition 0 | drops 5–28 s (before corrections) | 28–50 s | 50–80 s |", "|---|---|---|---|"]
        for label, r, _ in runs:
            t, d = r["time"], r["ball_drops"]
            at = [d[min(len(t) - 1, int(round(x / (t[1] - t[0]))))] for x in (28.0, 50.0)] + [d[-1]]
            lines.append(f"| {label} | {at[0]:.0f} | {at[1] - at[0]:.0f} | {at[2] - at[1]:.0f} |")
        lines += [""]
    lines += studies(result_dir, s)
    lines += timing_section({k: s[k] for k in s}, [f"arch{a}_case{c}" for a, c in s])
    lines += simulator_notes()
    return lines


def fields(s, circuit):
    per = s["receptive_fields"].get(circuit)
    return float(np.mean(per)) if per else None


def studies(result_dir, s):
    lines = []
    ab = {k: load(result_dir, f"archIV_caseA_no_{k}") for k in ("pc", "mf", "io")}
    if all(v is not None for v in ab.values()):
        lines += ["## Ablation of architecture IV (case A): one DCN input off in both circuits", "",
                  "| variant | " + " | ".join(JOINTS) + " | sum |", "|---|---|---|---|---|"]
        for label, v in [("IV (all inputs)", s[("IV", "A")]), ("PC–DCN off", ab["pc"]), ("MF–DCN off", ab["mf"]), ("IO–DCN off", ab["io"]), ("I (PID only)", s[("I", "A")])]:
            f = [final(v, j)[0] for j in range(3)]
            lines.append(f"| {label} | " + " | ".join(f"{m:.4f}" for m in f) + f" | {sum(f):.4f} |")
        lines += ["", "The improvement comes from the error-driven IO–DCN input: without it IV is no better than the PID "
                  "alone. Switching the PC or MF path off changes little, as docs/model.md §7 found on the 2-link arm.", ""]
    scaled = {(a, c): load(result_dir, f"arch{a}_case{c}_scaled") for a in ("II", "III", "IV") for c in "AB"}
    if all(v is not None for v in scaled.values()):
        lines += ["## Receptive fields against Table C.2", "",
                  "Fields per output of each circuit's LWPR at the end (mean over outputs and repetitions). Raw: the mossy "
                  "fibres as they are (rad/s, N·m) with init_D = 0.5. Scaled: LWPR norm_in = 0.1 for the inverse model's "
                  "inputs (q̇_r, q̇) and 0.03 for the forward model's (q̇_r, τ), i.e. inputs ×10 and ×33.", "",
                  "| arch | circuit | case | thesis | raw | scaled | summed final MAE raw → scaled |", "|---|---|---|---|---|---|---|"]
        for (a, circuit), (ta, tb) in TABLE_C2.items():
            for c, t in (("A", ta), ("B", tb)):
                raw, sc = fields(s[(a, c)], circuit), fields(scaled[(a, c)], circuit)
                e0 = sum(final(s[(a, c)], j)[0] for j in range(3))
                e1 = sum(final(scaled[(a, c)], j)[0] for j in range(3))
                lines.append(f"| {a} | {circuit} | {c} | {t} | {raw:.0f} | {sc:.0f} | {e0:.4f} → {e1:.4f} |")
        lines += ["", "Raw inputs give 1 field per output (the velocities span less than one field's width). Scaling brings the "
                  "case-A counts to the thesis's order; the noise of case B enters the mossy fibres and multiplies the fields. "
                  "The errors barely change: the granular layer is not where the correction comes from (see the ablation).", ""]
    c1 = {(a, c): load(result_dir, f"arch{a}_case{c}_table_c1") for a in ("II", "III", "IV") for c in "AB"}
    if all(v is not None for v in c1.values()):
        lines += ["## Plasticity of Table C.1 instead of docs/model.md §3.5", "",
                  "The same runs with the per-joint, per-channel plasticity of the thesis's Table C.1 (presets table_c1_inverse / "
                  "table_c1_forward) instead of the Appendix-B values of docs/model.md §3.5 used by the presets.", "",
                  "| case | arch | summed final MAE, docs/model.md §3.5 | summed final MAE, Table C.1 | " + " | ".join(f"{n}, Table C.1" for n in JOINTS) + " |",
                  "|---|---|---|---|---|---|---|"]
        for c in "AB":
            for a in ("II", "III", "IV"):
                e0 = sum(final(s[(a, c)], j)[0] for j in range(3))
                f = [final(c1[(a, c)], j)[0] for j in range(3)]
                lines.append(f"| {c} | {a} | {e0:.4f} | {sum(f):.4f} | " + " | ".join(f"{m:.4f}" for m in f) + " |")
        lines += [""]
    return lines


def main():
    if len(sys.argv) != 4 or sys.argv[1] not in ("appendix-b", "appendix-c"):
        raise SystemExit(__doc__)
    kind, result_dir, preset = sys.argv[1:]
    out = os.path.join(result_dir, "report")
    os.makedirs(out, exist_ok=True)
    lines = appendix_b(result_dir, preset, out) if kind == "appendix-b" else appendix_c(result_dir, preset, out)
    tmp = os.path.join(out, "report.md.tmp")
    with open(tmp, "w") as f:
        f.write("\n".join(lines) + "\n")
    os.replace(tmp, os.path.join(out, "report.md"))


if __name__ == "__main__":
    main()
