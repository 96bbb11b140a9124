import json
import os
import pathlib
import subprocess

import numpy as np
import pytest

from mcnn.experiments import Environment, run_experiment
from yaml_free_loader import arm2_short


def test_run_experiment_equals_the_cli(tmp_path, source_dir):
    cli = os.environ.get("MCNN_CLI")
    if not cli:
        pytest.skip("MCNN_CLI not set (run through ctest)")
    experiment = tmp_path / "arm2.json"  # JSON is YAML: the same document for both
    experiment.write_text(json.dumps(arm2_short(source_dir)))
    subprocess.run([cli, "run", str(experiment), "--out", str(tmp_path / "cli"), "--jobs", "2", "--no-report"]
                   if "--no-report" in subprocess.run([cli, "run", "--help"], capture_output=True, text=True).stdout
                   else [cli, "run", str(experiment), "--out", str(tmp_path / "cli"), "--jobs", "2"],
                   check=True, capture_output=True)
    cli_summary = json.loads((tmp_path / "cli" / "summary.json").read_text())
    py = run_experiment(str(experiment), jobs=2, out=str(tmp_path / "py"))
    assert py["mae"] == cli_summary["mae"]  # bit for bit
    assert (tmp_path / "py" / "run_0.csv").read_text() == (tmp_path / "cli" / "run_0.csv").read_text()
    from_dict = run_experiment(arm2_short(source_dir), jobs=1)
    assert from_dict["mae"] == cli_summary["mae"]
    assert from_dict["mae_per_repetition"].shape == (2, 2, 2) and from_dict["completed"].all()
    assert from_dict["mae_per_repetition"][1, 0, 1] == cli_summary["mae"][0][1][1]
    # the applied torque's change per tick, per repetition, as summary.json has it
    assert from_dict["torque_change_per_repetition"].shape == (2, 2, 2)
    assert from_dict["torque_change_per_repetition"][1, 1, 1] == cli_summary["torque_change"][1][1][1] > 0


def test_run_experiment_overrides_and_errors(source_dir):
    s = run_experiment(arm2_short(source_dir, duration=4.0), reps=3, seed=5, jobs=1)
    assert s["mae_per_repetition"].shape == (3, 2, 1)
    assert [r["seed"] for r in s["repetitions"]] == [5, 6, 7]
    bad = arm2_short(source_dir)
    bad["controller"]["inverse"]["output_gain"] = -1
    with pytest.raises(ValueError, match="controller.inverse.output_gain"):
        run_experiment(bad)
    with pytest.raises(ValueError, match="reps must be >= 1"):
        run_experiment(arm2_short(source_dir), reps=0)
    with pytest.raises(OSError, match="cannot open"):
        run_experiment("/nonexistent/experiment.yaml")


def test_environment_follows_gymnasium_conventions(source_dir):
    env = Environment(arm2_short(source_dir, duration=1.0))
    obs, info = env.reset(seed=1)
    assert obs.shape == env.observation_shape == (8,) and env.action_shape == (2,)
    assert env.max_episode_steps == 50 and info["t"] == 0.0
    total, steps, truncated = 0.0, 0, False
    while not truncated:
        obs, reward, terminated, truncated, info = env.step(np.zeros(2))
        assert not terminated and reward <= 0.0
        total += reward
        steps += 1
    assert steps == 50 and info["t"] == pytest.approx(1.0)
    with pytest.raises(RuntimeError, match="reset"):
        env.step(np.zeros(2))
    again, _ = env.reset(seed=1)
    first, *_ = env.step(np.zeros(2))
    env.reset(seed=1)
    assert np.array_equal(env.step(np.zeros(2))[0], first)  # same seed, same episode
    with pytest.raises(ValueError, match=r"action must have shape \(2,\)"):
        env.step(np.zeros(3))


def test_environment_with_the_controller_improves_on_no_control(source_dir):
    def episode(controller):
        env = Environment(arm2_short(source_dir, duration=4.0), controller=controller)
        env.reset(seed=1)
        total, done = 0.0, False
        while not done:
            _, r, term, trunc, _ = env.step(np.zeros(2))
            total += r
            done = term or trunc
        return total

    assert episode(True) > 2 * episode(False)  # rewards are negative: the PID's is much closer to 0


def test_run_experiment_releases_the_gil(source_dir):
    import threading
    count = [0]
    done = threading.Event()

    def spin():
        while not done.is_set():
            count[0] += 1

    t = threading.Thread(target=spin)
    t.start()
    try:
        before = count[0]
        run_experiment(arm2_short(source_dir, duration=40.0), reps=2, jobs=1)
        during = count[0] - before
    finally:
        done.set()
        t.join()
    assert during > 10000  # the Python thread kept running while C++ simulated


def test_progress_is_reported_and_its_exceptions_stop_the_run(source_dir):
    seen = []
    run_experiment(arm2_short(source_dir, duration=4.0), reps=3, jobs=2, progress=lambda d, t: seen.append((d, t)))
    assert sorted(seen) == [(1, 3), (2, 3), (3, 3)]

    def fail(done, total):
        raise RuntimeError("stop here")

    with pytest.raises(RuntimeError, match="stop here"):
        run_experiment(arm2_short(source_dir, duration=4.0), reps=3, jobs=1, progress=fail)
    with pytest.raises(TypeError, match="callable"):
        run_experiment(arm2_short(source_dir), progress=3)


def test_ctrl_c_stops_a_run_and_raises_keyboard_interrupt(tmp_path, source_dir):
    import signal
    import sys
    import time
    script = tmp_path / "long.py"
    script.write_text(
        "import json, sys\n"
        f"sys.path.insert(0, {str(pathlib.Path(__file__).parent)!r})\n"
        "from yaml_free_loader import arm2_short\n"
        "from mcnn.experiments import run_experiment\n"
        f"x = arm2_short({str(source_dir)!r}, duration=20000.0, repetitions=2)\n"
        "print('started', flush=True)\n"
        f"run_experiment(x, jobs=2, out={str(tmp_path / 'out')!r}, csv=False)\n")
    p = subprocess.Popen([sys.executable, str(script)], stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True,
                         env=dict(os.environ))
    assert p.stdout.readline().strip() == "started"
    # Ctrl-C once the run is under way (its output folder made), not while Python is still setting
    # up: on a loaded machine a fixed sleep may end before the run begins.
    deadline = time.time() + 60
    while not (tmp_path / "out").is_dir() and p.poll() is None and time.time() < deadline:
        time.sleep(0.05)
    assert p.poll() is None, p.communicate()[1]
    time.sleep(0.5)
    p.send_signal(signal.SIGINT)
    t0 = time.time()
    _, err = p.communicate(timeout=60)
    assert time.time() - t0 < 10 and p.returncode != 0 and "KeyboardInterrupt" in err
    summary = json.loads((tmp_path / "out" / "summary.json").read_text())
    assert summary["interrupted"] is True


def test_environment_applies_the_actuator_lag_to_the_action(source_dir):
    # τ_a = dt / ln 2: the pole is 1/2, so a step command reaches the plant as 1/2, 3/4, 7/8, ... of itself.
    x = arm2_short(source_dir, duration=1.0)
    x.pop("disturbance", None)
    x["actuators"] = {"time_constant": 0.02 / np.log(2.0)}
    env = Environment(x)
    env.reset(seed=1)
    for k in range(4):
        info = env.step(np.array([1.0, -2.0]))[-1]
        assert info["tau"] == pytest.approx(np.array([1.0, -2.0]) * (1 - 0.5 ** (k + 1)), abs=1e-14)
    env.reset(seed=1)  # the reset empties the lag
    assert env.step(np.array([1.0, -2.0]))[-1]["tau"] == pytest.approx([0.5, -1.0], abs=1e-14)
