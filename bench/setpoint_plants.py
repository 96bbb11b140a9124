"""Setpoints: suite plants asked to hold their reference's offset pose (amplitude 0, a step from the
model's initial pose), and the SCARA-like model with its own actuators (examples/mujoco_scara_lift.yaml)
tracking its sinusoid and holding its offset. Each runs I and IV in automatic mode; prints per joint the
final-period MAE, IV / I, the MAE of the period at 100 s, the creep ratio final / 100 s and the applied
torque's mean change per tick in the final period (docs/benchmarks.md § "Setpoints, and a model with its
own actuators").

Run: /usr/bin/python3 bench/setpoint_plants.py --mcnn build/apps/mcnn --reps 6 --out /tmp/setpoints
(about 4 minutes on 2 cores).
"""
import argparse
import pathlib

import numpy as np

from suite_variant import ROOT, run_variant

SCARA = str(ROOT / "examples" / "mujoco_scara_lift.yaml")
HOLD = "reference: {amplitude: 0}\n"
# name: (plant: a suite plant or an experiment file, the keys it changes)
VARIANTS = {
    "scara_track": (SCARA, ""),
    "scara_hold": (SCARA, HOLD),
    "arm2_hold": ("arm2", HOLD),
    "chain5_hold": ("chain5_coulomb", HOLD),
    "pendulum_delay_hold": ("pendulum_delay", HOLD),
    "arm3_vertical_hold": ("mujoco_arm3_vertical", HOLD),
    "arm7_hold": ("mujoco_arm7", HOLD),
}
CONTROLLERS = {"I": "{architecture: I}", "IV": "{architecture: IV, mode: auto}"}


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--mcnn", default="build/apps/mcnn")
    ap.add_argument("--reps", type=int, default=6)
    ap.add_argument("--jobs", type=int, default=2)
    ap.add_argument("--duration", type=float, default=600.0)
    ap.add_argument("--out", default="/tmp/setpoints")
    ap.add_argument("--variants", nargs="*", default=list(VARIANTS))
    a = ap.parse_args()
    out = pathlib.Path(a.out)
    out.mkdir(parents=True, exist_ok=True)
    print("| variant | joint | I | IV | IV / I | IV at 100 s | final / 100 s | IV torque change per tick / limit |")
    print("|---|---|---|---|---|---|---|---|")
    for name in a.variants:
        plant, keys = VARIANTS[name]
        runs = {label: run_variant(a.mcnn, out, plant, f"{name}_{label}",
                                   f"duration: {a.duration:g}\n{keys}controller: {controller}\n", a.reps, a.jobs,
                                   csv=False)
                for label, controller in CONTROLLERS.items()}
        mae = {k: np.array(d["mae_mean"]) for k, d in runs.items()}  # joint x period
        change = np.array(runs["IV"]["torque_change_mean"])
        limit = runs["IV"]["config"]["effort_limit"]
        start = min(int(round(100.0 / runs["IV"]["config"]["period"])), mae["IV"].shape[1] - 1)  # the period at 100 s
        for j in range(mae["I"].shape[0]):
            pid, iv, early = mae["I"][j, -1], mae["IV"][j, -1], mae["IV"][j, start]
            print(f"| {name} | {j + 1} | {pid:.4f} | {iv:.4f} | {iv / pid:.2f} | {early:.4f} | {iv / early:.2f} | "
                  f"{change[j, -1] / limit[j]:.3f} |", flush=True)


if __name__ == "__main__":
    main()
