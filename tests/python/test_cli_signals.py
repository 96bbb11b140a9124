"""`mcnn run` stops on SIGINT, SIGTERM and SIGHUP alike: the summary says interrupted, no temporary
file is left, and it exits fast even with many repetitions pending (the CLI, driven from pytest)."""
import json
import os
import signal
import subprocess
import time

import pytest

from yaml_free_loader import arm2_short


@pytest.mark.parametrize("sig", [signal.SIGINT, signal.SIGTERM, signal.SIGHUP])
def test_a_stop_signal_leaves_a_complete_summary_and_no_temporaries(tmp_path, source_dir, sig):
    cli = os.environ.get("MCNN_CLI")
    if not cli:
        pytest.skip("MCNN_CLI not set (run through ctest)")
    experiment = tmp_path / "long.json"
    long = arm2_short(source_dir, duration=50000.0, repetitions=100000)
    long["period"] = 500.0  # 100 periods: the results of 10^5 repetitions stay within the 2 GB limit
    experiment.write_text(json.dumps(long))
    out = tmp_path / "out"
    p = subprocess.Popen([cli, "run", str(experiment), "--out", str(out), "--jobs", "2", "--no-report"],
                         stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
    time.sleep(1.5)
    t0 = time.time()
    p.send_signal(sig)
    p.communicate(timeout=60)
    assert time.time() - t0 < 5.0
    summary = json.loads((out / "summary.json").read_text())
    assert summary["interrupted"] is True
    assert len(summary["repetitions"]) <= 2  # only the repetitions that had started
    assert not [f for f in os.listdir(out) if ".tmp." in f]
