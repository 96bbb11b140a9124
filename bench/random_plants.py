"""Architecture IV in automatic mode on analytic plants drawn at random (docs/benchmarks.md § Plant suite,
"Random plants"): a generalisation check that no setting or rule was made for. A seeded generator draws
pendulums, 2-link arms and joint chains with random masses, lengths, friction, gravity loads and coupling,
effort limits of 1.5-3x the largest static load, random sinusoidal references (amplitude, frequency,
phase, offset), sensor delays of 0-3 ticks, uniform or Gaussian noise and sometimes a payload change.
Each plant runs with I and with IV (`controller: {architecture: IV, mode: auto}`) on the suite's shared
settings (examples/suite/shared/common.yaml: 50 Hz, the weak velocity PID, learning from 20 s). Prints
one row per joint (final-period MAE of I and IV, IV / I, IV's MAE of the period at 100 s) and a summary
against the suite's targets: >= 70 % lower than I where I's error exceeds 0.05 rad, and creep (final /
100 s) <= 1.2.

Run: /usr/bin/python3 bench/random_plants.py --mcnn build/apps/mcnn --plants 60 --reps 4 --seed 1
(about 3.5 minutes on 2 cores; docs/benchmarks.md has its figures). The drawn experiment files and
the runs stay under --out. --noise-scale 0 runs the same plants without sensor noise.
"""
import argparse
import json
import pathlib
import subprocess
from concurrent.futures import ThreadPoolExecutor

import numpy as np
import yaml

ROOT = pathlib.Path(__file__).resolve().parents[1]
G = 9.81


def fmt(v):
    """A YAML flow list of floats (4 significant digits)."""
    return "[" + ", ".join(f"{x:.4g}" for x in np.atleast_1d(v)) + "]"


def draw_plant(rng):
    """(kind, joints, the plant section as YAML text, each joint's inertia at the start [kg·m²]: the
    report's loop-gain column only; the controller is not told)."""
    kind = rng.choice(["pendulum", "two_link_arm", "joint_chain"])
    if kind == "pendulum":
        m, l = rng.uniform(0.3, 3.0), rng.uniform(0.2, 1.0)
        armature = rng.uniform(0.01, 0.1)
        limit = rng.uniform(1.5, 3.0) * m * G * l
        text = (f"type: pendulum, mass: {m:.4g}, length: {l:.4g}, damping: {rng.uniform(0, 0.2):.4g}, "
                f"armature: {armature:.4g}, q0: {rng.uniform(-0.5, 0.5):.4g}, "
                f"effort_limit: {limit:.4g}")
        if rng.random() < 0.3:
            text += f", changes: [{{time: {rng.uniform(300, 800):.0f}, parameter: mass, value: {m * rng.uniform(1.2, 1.6):.4g}}}]"
        return kind, 1, text, [m * l * l + armature]
    if kind == "two_link_arm":
        m1, m2 = rng.uniform(0.5, 3.0), rng.uniform(0.3, 2.0)
        l1, l2 = rng.uniform(0.2, 0.6), rng.uniform(0.15, 0.5)
        lc1, lc2 = l1 / 2, l2 / 2
        load = np.array([G * (m1 * lc1 + m2 * (l1 + lc2)), G * m2 * lc2])
        limit = rng.uniform(1.5, 3.0, 2) * load
        q0 = [rng.uniform(-1.2, 0.2), rng.uniform(0.2, 1.2)]
        i1, i2, armature = m1 * l1 ** 2 / 12, m2 * l2 ** 2 / 12, rng.uniform(0.02, 0.1, 2)
        text = (f"type: two_link_arm, m1: {m1:.4g}, m2: {m2:.4g}, l1: {l1:.4g}, l2: {l2:.4g}, lc1: {lc1:.4g}, "
                f"lc2: {lc2:.4g}, I1: {i1:.4g}, I2: {i2:.4g}, "
                f"friction: {fmt(rng.uniform(0, 0.1, 2))}, armature: {fmt(armature)}, "
                f"q0: {fmt(q0)}, effort_limit: {fmt(limit)}")
        inertia = [i1 + i2 + m1 * lc1 ** 2 + m2 * (l1 ** 2 + lc2 ** 2 + 2 * l1 * lc2 * np.cos(q0[1])) + armature[0],
                   i2 + m2 * lc2 ** 2 + armature[1]]  # the mass matrix's diagonal at q0
        if rng.random() < 0.3:
            text += f", changes: [{{time: {rng.uniform(300, 800):.0f}, parameter: m2, value: {m2 * rng.uniform(1.2, 1.6):.4g}}}]"
        return kind, 2, text, inertia
    n = int(rng.integers(2, 7))
    inertia = rng.uniform(0.02, 0.2, n)
    coulomb = rng.uniform(0, 0.1, n)
    load = rng.uniform(0, 3.0, n)
    limit = rng.uniform(1.5, 3.0, n) * np.maximum(load + coulomb, 0.5)
    text = (f"type: joint_chain, joints: {n}, inertia: {fmt(inertia)}, viscous: {fmt(rng.uniform(0, 0.15, n))}, "
            f"coulomb: {fmt(coulomb)}, load: {fmt(load)}, coupling: {rng.uniform(0, 1.0):.4g}, "
            f"effort_limit: {fmt(limit)}")
    return kind, n, text, list(inertia)


def draw_experiment(rng, name, noise_scale=1.0):
    """One random plant: a dict with its kind, joints n, experiment YAML text, sensor delay d and the
    joints' inertias. The MAE period is the reference's period; the drawn noise amplitudes are
    multiplied by noise_scale (the draws themselves do not depend on it)."""
    kind, n, plant, inertia = draw_plant(rng)
    offset = {"pendulum": rng.uniform(-0.5, 0.5, 1), "two_link_arm": [rng.uniform(-1.2, 0.2), rng.uniform(0.2, 1.2)],
              "joint_chain": rng.uniform(-0.3, 0.3, n)}[kind]
    frequency = rng.uniform(0.1, 0.5)
    reference = (f"{{type: sinusoid, amplitude: {fmt(rng.uniform(0.15, 0.6, n))}, frequency: {frequency:.6g}, "
                 f"phase: {fmt(rng.uniform(0, 2 * np.pi, n))}, offset: {fmt(offset)}}}")
    delay = int(rng.integers(0, 4))
    if rng.random() < 0.5:
        kind_of_noise, position, velocity = "uniform", rng.uniform(0, 0.003), rng.uniform(0, 0.02)
    else:
        kind_of_noise, position, velocity = "gaussian", rng.uniform(0, 0.002), rng.uniform(0, 0.01)
    noise = (f"noise: {kind_of_noise}, position: {noise_scale * position:.3g}, "
             f"velocity: {noise_scale * velocity:.3g}")
    text = (f"extends: ['{ROOT / 'examples' / 'suite' / 'shared' / 'common.yaml'}']\nname: {name}\n"
            f"plant: {{{plant}, initial_spread: {{q: 0.02}}}}\nreference: {reference}\nperiod: {1.0 / frequency:.6g}\n"
            f"sensors: {{{noise}, delay: {delay}}}\n")
    return {"name": name, "kind": kind, "n": n, "text": text, "delay": delay, "inertia": inertia}


def critical_gain(delay):
    """g*(d): the largest g = K h / I for which z^(d+1) - z^d + g = 0 has every root inside the unit
    circle, the linear stability bound of a velocity P loop on a pure inertia behind d ticks of delay
    (2, 1, 0.618, 0.445 for d = 0..3); found by bisection."""
    lo, hi = 0.0, 2.5
    for _ in range(60):
        g = 0.5 * (lo + hi)
        c = np.zeros(delay + 2)
        c[0], c[1] = 1.0, -1.0
        c[-1] += g
        lo, hi = (g, hi) if np.max(np.abs(np.roots(c))) < 1.0 else (lo, g)
    return lo


def run(mcnn, out, name, text, controller, reps, duration):
    """Runs the experiment `text` with `controller` (YAML flow text); returns summary.json as a dict."""
    exp = out / f"{name}.yaml"
    exp.write_text(text + f"duration: {duration}\ncontroller: {controller}\n")
    subprocess.run([mcnn, "run", str(exp), "--reps", str(reps), "--jobs", "1", "--csv", "none", "--no-report",
                    "--out", str(out / name)], check=True, capture_output=True, text=True)
    return json.loads((out / name / "summary.json").read_text())


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--mcnn", default="build/apps/mcnn")
    ap.add_argument("--plants", type=int, default=40)
    ap.add_argument("--reps", type=int, default=2)
    ap.add_argument("--seed", type=int, default=1, help="the generator's seed (plants and references)")
    ap.add_argument("--duration", type=float, default=1200.0)
    ap.add_argument("--jobs", type=int, default=2)
    ap.add_argument("--out", default="/tmp/random_plants")
    ap.add_argument("--noise-scale", type=float, default=1.0, help="multiplies every drawn sensor noise (0: none)")
    ap.add_argument("--iv", default="{architecture: IV, mode: auto}",
                    help="the controller section (YAML flow) compared with I; the report calls it IV")
    a = ap.parse_args()
    out = pathlib.Path(a.out)
    out.mkdir(parents=True, exist_ok=True)
    rng = np.random.default_rng(a.seed)
    plants = [draw_experiment(rng, f"p{i:02d}", a.noise_scale) for i in range(a.plants)]
    jobs = [(p["name"], label, p["text"], controller) for p in plants
            for label, controller in (("I", "{architecture: I}"), ("IV", a.iv))]
    with ThreadPoolExecutor(a.jobs) as pool:
        results = list(pool.map(lambda j: run(a.mcnn, out, f"{j[0]}_{j[1]}", j[2], j[3], a.reps, a.duration), jobs))
    summary = {(j[0], j[1]): r for j, r in zip(jobs, results)}
    print("| plant | kind | delay | joint | g / g* | I | IV | IV / I | IV at 100 s | creep | applied torque change per tick, IV / I [N·m] |")
    print("|---|---|---|---|---|---|---|---|---|---|---|")
    # (PID loop within its linear bound?) -> [target hits, target misses, creep <= 1.2, joints]
    tally = {True: [0, 0, 0, 0], False: [0, 0, 0, 0]}
    worst, chatter = [], {"I": [], "IV": []}  # final-period torque change per tick / effort limit
    for p in plants:
        d_i, d_iv = summary[(p["name"], "I")], summary[(p["name"], "IV")]
        # joint x period; a last period that the run's end cuts short is null: keep the complete ones
        mae_i, mae_iv, change_i, change_iv = (np.array(d[k], dtype=float) for d, k in (
            (d_i, "mae_mean"), (d_iv, "mae_mean"), (d_i, "torque_change_mean"), (d_iv, "torque_change_mean")))
        last = int(np.isfinite(mae_iv).all(axis=0).sum())
        mae_i, mae_iv, change_i, change_iv = (m[:, :last] for m in (mae_i, mae_iv, change_i, change_iv))
        start = min(int(round(100.0 / d_iv["config"]["period"])), last - 1)  # runs shorter than 100 s: the last
        resolved = yaml.safe_load(d_iv["config"]["yaml"])  # the experiment after `extends`
        kp, h = np.broadcast_to(resolved["controller"]["pid"]["kp"], (p["n"],)), resolved["dt"]
        limit = np.array(d_iv["config"]["effort_limit"], dtype=float)
        chatter["I"] += list(change_i[:, -1] / limit)
        chatter["IV"] += list(change_iv[:, -1] / limit)
        for j in range(p["n"]):
            ratio = kp[j] * h / p["inertia"][j] / critical_gain(p["delay"])
            pid, iv, iv100 = mae_i[j, -1], mae_iv[j, -1], mae_iv[j, start]
            creep = iv / iv100 if iv100 > 0 else float("nan")
            t = tally[ratio < 1.0]
            t[3] += 1
            t[2] += creep <= 1.2
            if pid > 0.05:
                hit = iv <= 0.3 * pid
                t[0 if hit else 1] += 1
                if not hit:
                    worst.append((iv / pid, p["name"], j + 1, ratio))
            print(f"| {p['name']} | {p['kind']} | {p['delay']} | {j + 1} | {ratio:.2f} | {pid:.3f} | {iv:.3f} | "
                  f"{iv / pid:.2f} | {iv100:.3f} | {creep:.2f} | {change_iv[j, -1]:.2f} / {change_i[j, -1]:.2f} |",
                  flush=True)
    for stable, (hits, misses, creep_ok, joints) in tally.items():
        print(f"\nPID loop {'within' if stable else 'beyond'} its linear bound (g / g* {'<' if stable else '>='} 1): {joints} joints; "
              f">= 70 % below I (I > 0.05 rad): {hits} of {hits + misses}; creep <= 1.2: {creep_ok} of {joints}")
    for label, values in chatter.items():
        v = np.array(values)
        print(f"applied torque change per tick / effort limit, {label}: median {np.median(v):.3f}, "
              f"90th percentile {np.percentile(v, 90):.3f}, max {v.max():.3f}; joints above 0.1: {(v > 0.1).sum()} of {v.size}")
    for ratio, name, j, g in sorted(worst, reverse=True):
        print(f"  miss: {name} joint {j}: IV / I = {ratio:.2f} (g / g* = {g:.2f})")


if __name__ == "__main__":
    main()
