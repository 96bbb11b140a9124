"""The Python examples run end to end (small versions)."""
import os
import pathlib
import subprocess
import sys

import pytest

pytestmark = pytest.mark.skipif(os.environ.get("MCNN_SANITIZED") == "1",
                                reason="sanitizer build: no stubs, examples too slow under instrumentation")

EXAMPLES = pathlib.Path(__file__).resolve().parents[2] / "examples" / "python"


def run(tmp_path, script, *args):
    r = subprocess.run([sys.executable, str(EXAMPLES / script), *args], cwd=tmp_path, capture_output=True, text=True,
                       env=dict(os.environ), timeout=600)
    assert r.returncode == 0, r.stderr
    return r.stdout


def test_arm2_own_loop_learns(tmp_path):
    out = run(tmp_path, "arm2_own_loop.py", "--duration", "60")
    first, mid, last = (list(map(float, l.split()[-2:])) for l in out.splitlines()[1:4])
    assert sum(last) < 0.5 * sum(first)  # architecture IV after learning: well below the start


def test_icub_plot(tmp_path):
    pytest.importorskip("matplotlib")
    out = run(tmp_path, "icub_mae_per_trial.py", "--reps", "1", "--jobs", "1", "--out", "mae.png")
    assert (tmp_path / "mae.png").stat().st_size > 1000 and "yaw" in out


def test_study(tmp_path):
    pytest.importorskip("matplotlib")
    out = run(tmp_path, "study_io_dcn.py", "--reps", "2", "--duration", "12", "--out", "study.png")
    assert out.count("mtp =") == 5 and (tmp_path / "study.png").exists()


def test_mcc_class_port(tmp_path):
    out = run(tmp_path, "thesis_mcc_class_port.py", "--ticks", "400")
    assert out.count("tick") == 4
