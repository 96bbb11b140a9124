"""The plant suite in the closed loop with each granular layer (docs/benchmarks.md § Granular layers,
"In the closed loop").

For every plant of examples/suite (or those given), runs with `mcnn run`, each for --reps repetitions
of the suite's 1 200 s:
- I, the weak PID alone;
- IV in automatic mode with the default granular layer (LWPR);
- IV in automatic mode with rff_rls (F features, every other setting by its default rule);
- IV in automatic mode with a granular layer that does not learn (x_pf stays at its initial 0), the
  ablation that measures what the learned internal model contributes.
Prints a markdown table of the final-period MAE per joint [rad] and the creep (MAE of the final period
over that of the period starting at 100 s, worst joint), then the suite's targets per variant
(IV <= 0.3 x I wherever I exceeds 0.05 rad; creep <= 1.2) and pairwise comparisons.

Run: /usr/bin/python3 bench/suite_granular_layers.py --mcnn build/apps/mcnn --reps 10 --out /tmp/suite_granular
(about 10 minutes on 2 cores without the 7-DOF arm; add --plants ... mujoco_arm7 for it).
"""
import argparse
import pathlib

import numpy as np

from suite_variant import run_variant  # a suite plant with extra keys

ROOT = pathlib.Path(__file__).resolve().parents[1]
PLANTS = ["arm2", "arm2_heavy_payload", "arm2_noise_delay", "arm2_reference_change", "chain3_random_torque",
          "chain5_coulomb", "mujoco_arm3_vertical", "mujoco_arm4_gripper", "pendulum_delay"]


def controllers(features):
    rff = f"{{granular: {{type: rff_rls, features: {features}}}}}"
    return {
        "I": "{architecture: I}",
        "lwpr": "{architecture: IV, mode: auto}",
        "rff_rls": f"{{architecture: IV, mode: auto, inverse: {rff}, forward: {rff}}}",
        "not_learning": "{architecture: IV, mode: auto, inverse: {learn_granular: false}, "
                        "forward: {learn_granular: false}}",
    }


def run(mcnn, out, plant, variant, controller, reps, jobs):
    """Final-period MAE per joint and its ratio to the MAE of the period starting at 100 s."""
    d = run_variant(mcnn, out, plant, f"{plant}_{variant}", f"controller: {controller}\n", reps, jobs, csv=False)
    mae = np.array(d["mae_mean"])  # joint x period
    start = int(round(100.0 / d["config"]["period"]))
    return mae[:, -1], mae[:, -1] / mae[:, start]


def main():
    a = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    a.add_argument("--mcnn", default=str(ROOT / "build" / "apps" / "mcnn"))
    a.add_argument("--reps", type=int, default=10)
    a.add_argument("--jobs", type=int, default=2)
    a.add_argument("--features", type=int, default=200)
    a.add_argument("--plants", nargs="*", default=PLANTS)
    a.add_argument("--out", default="/tmp/suite_granular")
    o = a.parse_args()
    out = pathlib.Path(o.out)
    out.mkdir(parents=True, exist_ok=True)
    variants = controllers(o.features)
    res = {p: {v: run(o.mcnn, out, p, v, c, o.reps, o.jobs) for v, c in variants.items()} for p in o.plants}
    joined = lambda v: " / ".join(f"{x:.3f}" for x in v)  # noqa: E731
    print(f"| plant | I | IV, LWPR | IV, rff_rls F = {o.features} | IV, granular layer not learning "
          "| creep, worst joint: LWPR / rff_rls / not learning |")
    print("|---|---|---|---|---|---|")
    for p, r in res.items():
        creep = " / ".join(f"{r[v][1].max():.2f}" for v in ["lwpr", "rff_rls", "not_learning"])
        print(f"| {p} | " + " | ".join(joined(r[v][0]) for v in variants) + f" | {creep} |")
    print()
    for v in ["lwpr", "rff_rls", "not_learning"]:
        hit = total = creep_ok = joints = 0
        misses = []
        for p, r in res.items():
            for j, (final, creep) in enumerate(zip(*r[v])):
                joints += 1
                creep_ok += creep <= 1.2
                pid = r["I"][0][j]
                if pid > 0.05:
                    total += 1
                    if final <= 0.3 * pid:
                        hit += 1
                    else:
                        misses.append(f"{p} joint {j + 1} {100 * (final / pid - 1):+.0f} %")
        print(f"- {v}: 70 % target on {hit} of {total} joints; creep <= 1.2 on {creep_ok} of {joints}; "
              f"misses: {', '.join(misses) or 'none'}")
    for first, second in [("rff_rls", "lwpr"), ("lwpr", "not_learning"), ("rff_rls", "not_learning")]:
        ratios = np.concatenate([r[first][0] / r[second][0] for r in res.values()])
        print(f"- {first} below {second} on {int((ratios < 1).sum())} of {len(ratios)} joints; ratio median "
              f"{np.median(ratios):.2f}, range {ratios.min():.2f}-{ratios.max():.2f}")


if __name__ == "__main__":
    main()
