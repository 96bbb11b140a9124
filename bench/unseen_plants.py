"""Suite plants changed where no shipped setting was made for them (docs/benchmarks.md § Plant suite,
"Plants outside the suite"): another reference, pose, sensor delay or noise, and a 4-joint chain, each
run with I, with IV in automatic mode (its PC–DCN gate on, the default), and with IV without the gate
(`controller.auto.pc_dcn_gate: false`, docs/model.md §9.3). Prints the final-period MAE per joint,
each IV against I, and the MAE of the period at 100 s.

Run: /usr/bin/python3 bench/unseen_plants.py --mcnn build/apps/mcnn --reps 2 --out /tmp/unseen_plants
(about 8 minutes on 2 cores).
"""
import argparse
import pathlib

import numpy as np

from suite_variant import run_variant  # a suite plant with extra keys

NOISE = "noise: uniform, position: 0.001, velocity: 0.005"
# name: (suite plant it changes, the keys it changes)
VARIANTS = {
    "arm3_fast": ("mujoco_arm3_vertical",
                  "reference: {type: sinusoid, amplitude: [0.5, 0.5, 0.4], frequency: 0.4, phase: [0, 1.0, 2.0], "
                  f"offset: [-0.2, 0.6, 0.2]}}\nsensors: {{{NOISE}, delay: 0}}\n"),
    "arm7_delay2": ("mujoco_arm7", f"sensors: {{{NOISE}, delay: 2}}\n"),
    "arm7_pose": ("mujoco_arm7", "reference: {type: sinusoid, amplitude: 0.25, frequency: 0.15, offset: 0.1}\n"),
    "arm7_pose_delay2": ("mujoco_arm7", "reference: {type: sinusoid, amplitude: 0.25, frequency: 0.15, offset: 0.1}\n"
                         f"sensors: {{{NOISE}, delay: 2}}\n"),
    "chain4_stiff": ("chain5_coulomb",
                     "plant: {type: joint_chain, joints: 4, inertia: [0.2, 0.15, 0.1, 0.05], viscous: 0.1, "
                     "coulomb: [0.1, 0.08, 0.06, 0.04], load: [3.0, 2.0, 1.0, 0.5], coupling: 0.8, "
                     "effort_limit: [8, 6, 4, 2], initial_spread: {q: 0.02}}\n"
                     "reference: {type: sinusoid, amplitude: [0.4, 0.3, 0.3, 0.2], frequency: 0.2, "
                     f"phase: [0, 0.5, 1.0, 1.5], offset: 0.1}}\nsensors: {{{NOISE}, delay: 1}}\n"),
    "pendulum_delay3_gaussian": ("pendulum_delay",
                                 "sensors: {noise: gaussian, position: 0.003, velocity: 0.02, delay: 3}\n"
                                 "reference: {type: sinusoid, amplitude: [0.7], frequency: 0.3, offset: [0.0]}\n"),
    "arm2_delay1": ("arm2", f"sensors: {{{NOISE}, delay: 1}}\n"
                    "reference: {type: sinusoid, amplitude: [0.6, 0.4], frequency: 0.2, phase: [0, 1.2], "
                    "offset: [0.2, 0.8]}\n"),
}
CONTROLLERS = {
    "I": "{architecture: I}",
    "IV": "{architecture: IV, mode: auto}",
    "IV_no_gate": "{architecture: IV, mode: auto, auto: {pc_dcn_gate: false}}",
}


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--mcnn", default="build/apps/mcnn")
    ap.add_argument("--reps", type=int, default=2)
    ap.add_argument("--jobs", type=int, default=2)
    ap.add_argument("--out", default="/tmp/unseen_plants")
    ap.add_argument("--variants", nargs="*", default=list(VARIANTS))
    a = ap.parse_args()
    out = pathlib.Path(a.out)
    out.mkdir(parents=True, exist_ok=True)
    print("| variant | joint | I | IV | IV / I | IV, no gate | no gate / I | IV at 100 s | no gate at 100 s |")
    print("|---|---|---|---|---|---|---|---|---|")
    for name in a.variants:
        plant, keys = VARIANTS[name]
        mae, period = {}, None
        for label, controller in CONTROLLERS.items():
            d = run_variant(a.mcnn, out, plant, f"{name}_{label}", f"duration: 1200\n{keys}controller: {controller}\n",
                            a.reps, a.jobs, csv=False)
            mae[label] = np.array(d["mae_mean"])  # joint x period
            period = d["config"]["period"]
        start = int(round(100.0 / period))  # the MAE period containing 100 s
        for j in range(mae["I"].shape[0]):
            pid, iv, no_gate = (mae[k][j, -1] for k in CONTROLLERS)
            print(f"| {name} | {j + 1} | {pid:.3f} | {iv:.3f} | {iv / pid:.2f} | {no_gate:.3f} | {no_gate / pid:.2f} | "
                  f"{mae['IV'][j, start]:.3f} | {mae['IV_no_gate'][j, start]:.3f} |", flush=True)


if __name__ == "__main__":
    main()
