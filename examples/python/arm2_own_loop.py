"""The 2-link arm in your own loop: plant, reference and cerebellar controller (architecture IV) from
examples/arm2_IV.yaml, stepped by this script instead of `mcnn run`.

Run: PYTHONPATH=build/python /usr/bin/python3 examples/python/arm2_own_loop.py [--duration 100]
"""
import argparse
import pathlib

import numpy as np

import mcnn

ROOT = pathlib.Path(__file__).resolve().parents[2]


def main():
    ap = argparse.ArgumentParser(description=__doc__)
    ap.add_argument("--duration", type=float, default=100.0, help="simulated seconds")
    args = ap.parse_args()
    experiment = ROOT / "examples" / "arm2_IV.yaml"
    controller = mcnn.control.CerebellarController.from_experiment(str(experiment))
    plant = mcnn.plants.Plant({"type": "two_link_arm", "m1": 1.0, "m2": 0.8, "l1": 0.3, "l2": 0.25, "lc1": 0.15,
                               "lc2": 0.125, "I1": 0.0075, "I2": 0.8 * 0.25 ** 2 / 12, "friction": [0.05, 0.05],
                               "armature": [0.05, 0.05], "q0": [-1.0, 0.5], "substep": 0.001})
    dt, period = controller.dt, 4.0
    errors = []  # |ε| per tick
    for k in range(int(round(args.duration / dt))):
        tau = controller.update(k * dt, dt, plant.q, plant.qdot)  # τ_tot; controller.epsilon is ε of this tick
        errors.append(np.abs(controller.epsilon))
        plant.step(tau, dt)
    per_period = np.array(errors).reshape(-1, int(round(period / dt)), 2).mean(axis=1)
    print("MAE per 4-s period [rad] (joint 1, joint 2):")
    for i in (0, len(per_period) // 2, len(per_period) - 1):
        print(f"  period {i + 1:3d}: {per_period[i, 0]:.4f} {per_period[i, 1]:.4f}")
    fields = controller.inverse_circuit.units
    print(f"inverse circuit receptive fields per joint: {list(fields)}")
    return per_period


if __name__ == "__main__":
    main()
