"""bench/random_plants.py: the linear stability bound it classifies joints by, the determinism of its
generator, and that its drawn experiments run in mcnn (a short version of the benchmark)."""
import math
import os
import subprocess
import sys

import numpy as np
import pytest

from conftest import SOURCE

sys.path.insert(0, str(SOURCE / "bench"))
import random_plants  # noqa: E402


def test_critical_gain_is_the_bound_of_the_delayed_inertia_loop():
    # z^(d+1) - z^d + g = 0 on |z| = 1: d = 0 gives z = 1 - g = -1 (g = 2); d = 1 a complex pair whose
    # product is g (g = 1); d = 2 the golden-ratio conjugate (sqrt(5) - 1) / 2.
    for delay, expected in [(0, 2.0), (1, 1.0), (2, (math.sqrt(5.0) - 1.0) / 2.0)]:
        assert random_plants.critical_gain(delay) == pytest.approx(expected, abs=1e-9)
    assert random_plants.critical_gain(3) < random_plants.critical_gain(2)


def test_the_generator_is_seeded():
    draw = lambda seed: [random_plants.draw_experiment(np.random.default_rng(seed), f"p{i}") for i in range(5)]
    first, again, other = draw(3), draw(3), draw(4)
    assert [p["text"] for p in first] == [p["text"] for p in again]
    assert [p["text"] for p in first] != [p["text"] for p in other]
    for p in first:
        assert len(p["inertia"]) == p["n"] and all(i > 0 for i in p["inertia"])
        assert f"delay: {p['delay']}" in p["text"]


def test_a_short_benchmark_runs_and_reports_the_targets(tmp_path):
    cli = os.environ.get("MCNN_CLI")
    if not cli:
        pytest.skip("MCNN_CLI not set (run through ctest)")
    if os.environ.get("MCNN_SANITIZED"):
        pytest.skip("runs the mcnn program, not the instrumented extension")
    r = subprocess.run([sys.executable, str(SOURCE / "bench" / "random_plants.py"), "--mcnn", cli, "--plants", "3",
                        "--reps", "1", "--duration", "40", "--out", str(tmp_path)],
                       capture_output=True, text=True, timeout=600)
    assert r.returncode == 0, r.stderr
    assert r.stdout.count("| p0") >= 3  # one row per joint of the three plants
    assert ">= 70 % below I" in r.stdout and "applied torque change per tick / effort limit, IV" in r.stdout
