"""What calling mcnn from Python adds: per-call time of Lwpr.update / Lwpr.predict / Circuit.tick from
a Python loop against the same C++ calls looped in C++ (update_many / predict_many / tick_many run the
identical C++ code without the interpreter), and run_experiment against `mcnn run` on the same file.

Usage: PYTHONPATH=build/python /usr/bin/python3 bench/python_overhead.py [--cli build/apps/mcnn] [--rounds 5]
Prints a Markdown table (docs/benchmarks.md, "Python"). Medians over the rounds; each round is a fresh model.
"""
import argparse
import json
import os
import pathlib
import statistics
import subprocess
import sys
import tempfile
import time

import numpy as np

import mcnn

ROOT = pathlib.Path(__file__).resolve().parents[1]


def per_call(fn, n):
    t0 = time.perf_counter()
    fn()
    return (time.perf_counter() - t0) / n * 1e6  # µs


def lwpr_rounds(rounds, n=20000, n_in=4, n_out=2):
    rng = np.random.default_rng(0)
    X = rng.uniform(-1, 1, (n, n_in))
    Y = np.c_[np.sin(2 * X[:, 0]) * X[:, 1], X[:, 2] ** 2 - X[:, 3]][:, :n_out]
    rows = {"update py": [], "update c++": [], "predict py": [], "predict c++": []}
    for _ in range(rounds):
        a, b = mcnn.learning.Lwpr(n_in, n_out, {"init_D": 5}), mcnn.learning.Lwpr(n_in, n_out, {"init_D": 5})
        xs, ys = list(X), list(Y)

        def py_update():
            for x, y in zip(xs, ys):
                a.update(x, y)

        rows["update py"].append(per_call(py_update, n))
        rows["update c++"].append(per_call(lambda: b.update_many(X, Y), n))
        assert a.to_bytes() == b.to_bytes()  # the same work

        def py_predict():
            for x in xs:
                a.predict(x)

        rows["predict py"].append(per_call(py_predict, n))
        rows["predict c++"].append(per_call(lambda: b.predict_many(X), n))
    return {k: statistics.median(v) for k, v in rows.items()}, a.num_rfs()


def circuit_rounds(rounds, T=20000, N=3):
    rng = np.random.default_rng(1)
    MF = rng.uniform(-1, 1, (T, 2 * N))
    TEACH = rng.uniform(-1, 1, (T, N))
    E = rng.uniform(-0.3, 0.3, (T, N, 2))
    rows = {"tick py": [], "tick c++": []}
    for _ in range(rounds):
        a = mcnn.cerebellum.Circuit(mcnn.cerebellum.CircuitParameters(N, 2, 2 * N))
        b = mcnn.cerebellum.Circuit(mcnn.cerebellum.CircuitParameters(N, 2, 2 * N))
        mf, te, er = list(MF), list(TEACH), [np.asfortranarray(e) for e in E]

        def py_tick():
            for k in range(T):
                a.tick(mf[k], te[k], er[k])

        rows["tick py"].append(per_call(py_tick, T))
        rows["tick c++"].append(per_call(lambda: b.tick_many(MF, TEACH, E), T))
        assert a.state_bytes() == b.state_bytes()
    return {k: statistics.median(v) for k, v in rows.items()}


class PySine(mcnn.control.Planner):
    """examples/arm2_IV.yaml's reference written in Python."""

    def __init__(self):
        super().__init__(joints=2, period=4.0)
        self.w, self.a, self.o = 2 * np.pi * 0.25, np.array([0.4, 0.5]), np.array([-1.0, 0.5])

    def sample(self, t):
        return self.o + self.a * np.sin(self.w * t), self.w * self.a * np.cos(self.w * t)


def loop_rounds(rounds, ticks=5000):
    """Per-tick cost of a closed loop written in Python: controller.update + plant.step (2-link arm, IV),
    with the file's C++ reference and with the same reference as a Python Planner; Environment.step."""
    experiment = str(ROOT / "examples" / "arm2_IV.yaml")
    controller_config = {"architecture": "IV", "pid": {"kp": [2.9, 2.3], "ki": [1.94, 1.9], "kd": [0.005, 0.0001]},
                         "learn_start": 20, "correct_start": 28,
                         "inverse": {"range_io": [-0.2, 0.2], "range_signal": [-10, 10], "output_gain": 5},
                         "forward": {"range_io": [-0.2, 0.2], "range_signal": [-1, 1], "output_gain": 3}}
    rows = {"update c++ ref": [], "update py ref": [], "plant.step": [], "env.step": []}
    for _ in range(rounds):
        for key, controller in (("update c++ ref", mcnn.control.CerebellarController.from_experiment(experiment)),
                                ("update py ref", mcnn.control.CerebellarController(controller_config, PySine(), 2, 0.02))):
            plant = mcnn.plants.TwoLinkArm()
            q, qd = plant.q, plant.qdot
            t_update = 0.0
            for k in range(ticks):
                t0 = time.perf_counter()
                tau = controller.update(k * 0.02, 0.02, q, qd)
                t_update += time.perf_counter() - t0
                plant.step(tau, 0.02)
            rows[key].append(t_update / ticks * 1e6)
        plant = mcnn.plants.TwoLinkArm(substep=0.001)
        tau = np.zeros(2)
        rows["plant.step"].append(per_call(lambda: [plant.step(tau, 0.02) for _ in range(ticks)], ticks))
        env = mcnn.experiments.Environment(experiment, controller=True)
        env.reset(seed=1)
        zero = np.zeros(2)
        rows["env.step"].append(per_call(lambda: [env.step(zero) for _ in range(ticks)], ticks))
    return {k: statistics.median(v) for k, v in rows.items()}


def run_rounds(rounds, cli, reps=4):
    experiment = ROOT / "examples" / "arm2_IV.yaml"
    py, c = [], []
    with tempfile.TemporaryDirectory() as tmp:
        for i in range(rounds):
            t0 = time.perf_counter()
            s = mcnn.experiments.run_experiment(str(experiment), reps=reps, jobs=1, out=f"{tmp}/py{i}")
            py.append(time.perf_counter() - t0)
            t0 = time.perf_counter()
            subprocess.run([cli, "run", str(experiment), "--reps", str(reps), "--jobs", "1", "--no-report",
                            "--out", f"{tmp}/cli{i}"], check=True, capture_output=True)
            c.append(time.perf_counter() - t0)
            cli_mae = json.loads(pathlib.Path(f"{tmp}/cli{i}/summary.json").read_text())["mae"]
            assert s["mae"] == cli_mae  # the same results
    return statistics.median(py), statistics.median(c)


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--cli", default=str(ROOT / "build" / "apps" / "mcnn"))
    ap.add_argument("--rounds", type=int, default=5)
    args = ap.parse_args()
    lw, rfs = lwpr_rounds(args.rounds)
    ci = circuit_rounds(args.rounds)
    print(f"| call | from Python [µs] | looped in C++ [µs] | added by Python [µs] |")
    print("|---|---|---|---|")
    for name, py, cc in (("Lwpr.update (4 → 2, %s fields)" % rfs, lw["update py"], lw["update c++"]),
                         ("Lwpr.predict", lw["predict py"], lw["predict c++"]),
                         ("Circuit.tick (N = 3, C = 2, D = 6, LWPR)", ci["tick py"], ci["tick c++"])):
        print(f"| {name} | {py:.2f} | {cc:.2f} | {py - cc:.2f} |")
    lo = loop_rounds(args.rounds)
    print("\n| a closed loop in Python, per 20-ms tick (2-link arm, architecture IV) | µs |")
    print("|---|---|")
    print(f"| controller.update, the file's (C++) reference | {lo['update c++ ref']:.2f} |")
    print(f"| controller.update, the same reference as a Python Planner | {lo['update py ref']:.2f} |")
    print(f"| plant.step (RK4, 20 substeps of 1 ms) | {lo['plant.step']:.2f} |")
    print(f"| Environment.step (controller + plant + sensors, action added) | {lo['env.step']:.2f} |")
    if os.path.exists(args.cli):
        py, c = run_rounds(args.rounds, args.cli)
        print(f"\nrun_experiment(examples/arm2_IV.yaml, reps=4, jobs=1): {py:.3f} s; "
              f"`mcnn run --reps 4 --jobs 1 --no-report`: {c:.3f} s ({(py / c - 1) * 100:+.1f} %)")


if __name__ == "__main__":
    sys.exit(main())
