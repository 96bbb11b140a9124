"""Studies on real engines: a sweep on a real Dask scheduler with two workers, one of them killed in
the middle; two tuners sharing one study in a throw-away PostgreSQL cluster; a tuner interrupted
with SIGINT and resumed on SQLite."""
import csv
import glob
import os
import pathlib
import shutil
import signal
import socket
import subprocess
import sys
import tempfile
import textwrap
import time

import pytest

SOURCE = pathlib.Path(os.environ.get("MCNN_SOURCE_DIR", pathlib.Path(__file__).resolve().parents[2]))
ARM2 = SOURCE / "examples" / "arm2_IV.yaml"

pytestmark = pytest.mark.skipif(os.environ.get("MCNN_SANITIZED") == "1",
                                reason="Dask, PostgreSQL and tuner processes are not run under the sanitizers")


def free_port():
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        return s.getsockname()[1]


def wait_for(predicate, timeout, what, process=None, log=None):
    """Polls `predicate`; fails at the timeout, or at once when `process` (if given) has exited."""
    end = time.monotonic() + timeout
    while time.monotonic() < end:
        if predicate():
            return
        if process is not None and process.poll() is not None:
            raise AssertionError(f"exited ({process.returncode}) while waiting for {what}:\n"
                                 + (log.read_text() if log else ""))
        time.sleep(0.1)
    raise AssertionError(f"timed out after {timeout} s waiting for {what}")


def start(args, log, **kw):
    return subprocess.Popen([str(a) for a in args], stdout=log, stderr=subprocess.STDOUT, start_new_session=True,
                            env=dict(os.environ), **kw)


def stop(p, sig=signal.SIGTERM):
    if p.poll() is None:
        os.killpg(p.pid, sig)
        try:
            p.wait(20)
        except subprocess.TimeoutExpired:
            os.killpg(p.pid, signal.SIGKILL)
            p.wait()


def rows_without_timing(path):
    with open(path) as f:
        return [{k: v for k, v in r.items() if k != "wall_s"} for r in csv.DictReader(f)]


def test_a_sweep_survives_a_killed_dask_worker_with_every_run_once_and_the_same_numbers(tmp_path):
    spec = tmp_path / "sweep.yaml"
    spec.write_text(textwrap.dedent(f"""\
        experiments: [{ARM2}]
        repetitions: 3
        set: {{duration: 400}}
        parameters:
          - product:
              controller.inverse.plasticity.io_dcn.mtp: [5.0e-5, 1.0e-4, 2.0e-4, 4.0e-4]
        """))
    port = free_port()
    logs = open(tmp_path / "dask.log", "w")
    scheduler = start([shutil.which("dask-scheduler"), "--host", "127.0.0.1", "--port", port,
                       "--dashboard-address", ":0", "--no-show"], logs)
    workers = []
    sweeper = None
    try:
        address = f"tcp://127.0.0.1:{port}"
        for _ in range(2):
            workers.append(start([shutil.which("dask-worker"), address, "--nthreads", "1", "--no-nanny",
                                  "--no-dashboard", "--local-directory", tmp_path / "dask"], logs))
        out = tmp_path / "cluster"
        sweeper = start([sys.executable, "-m", "mcnn.sweep", spec, "--out", out, "--scheduler", address],
                        open(tmp_path / "sweep.log", "w"))
        runs = out / "runs"
        wait_for(lambda: runs.exists() and len(list(runs.glob("*.json"))) >= 2, 240, "two finished runs", sweeper,
                 tmp_path / "sweep.log")
        assert len(list(runs.glob("*.json"))) < 12, "the sweep finished before a worker could be killed"
        os.killpg(workers[0].pid, signal.SIGKILL)  # a worker dies in the middle, with a run in hand
        workers[0].wait()
        assert sweeper.wait(600) == 0, (tmp_path / "sweep.log").read_text()
        cluster_rows = rows_without_timing(out / "results.csv")
        assert len(cluster_rows) == 12 and len({r["key"] for r in cluster_rows}) == 12
        assert len(list(runs.glob("*.json"))) == 12 and not list(runs.glob("*.tmp"))
    finally:
        for p in [sweeper, *workers, scheduler]:
            if p is not None:
                stop(p)
    single = tmp_path / "single"
    p = subprocess.run([sys.executable, "-m", "mcnn.sweep", spec, "--out", single, "--workers", "1"],
                       capture_output=True, text=True, timeout=600)
    assert p.returncode == 0, p.stderr
    assert rows_without_timing(single / "results.csv") == cluster_rows  # bit for bit, timings excepted


TUNING = """\
    name: shared
    experiments: [{arm2}]
    repetitions: 1
    set: {{duration: {duration}}}
    space:
      controller.inverse.plasticity.io_dcn.mtp: {{low: 1.0e-5, high: 1.0e-3, log: true}}
      controller.inverse.output_gain: {{low: 2.0, high: 8.0}}
    sampler: {{type: random, seed: 3}}
    pruner: none
    """


def study_trials(storage):
    import optuna
    optuna.logging.set_verbosity(optuna.logging.WARNING)
    try:
        return optuna.load_study(study_name="shared", storage=storage).get_trials(deepcopy=False)
    except KeyError:  # the study is not created yet
        return []


def finished(trials):
    return [t for t in trials if t.state.name in ("COMPLETE", "PRUNED")]


def postgres_bin(name):
    found = sorted(glob.glob(f"/usr/lib/postgresql/*/bin/{name}"))
    return found[-1] if found else shutil.which(name)


def test_two_tuners_share_one_postgresql_study_and_a_restarted_tuner_continues(tmp_path):
    initdb, pg_ctl = postgres_bin("initdb"), postgres_bin("pg_ctl")
    if not initdb or not pg_ctl:
        pytest.fail("PostgreSQL's initdb / pg_ctl are missing (Debian: postgresql; scripts/install-deps installs it)")
    # PostgreSQL refuses to run as root: then the cluster belongs to the postgres user, in a folder of
    # its own that it can reach (pytest's tmp_path is private to root).
    data = pathlib.Path(tempfile.mkdtemp(prefix="mcnn-pg-"))
    as_user = []
    if os.geteuid() == 0:
        shutil.chown(data, "postgres")
        as_user = ["runuser", "-u", "postgres", "--"]
    port = free_port()
    tuners = []
    try:
        for step in ([initdb, "-D", data / "db", "-U", "mcnn", "--auth=trust", "-E", "UTF8"],
                     [pg_ctl, "-D", data / "db", "-w", "-l", data / "log", "-o",
                      f"-p {port} -k {data} -c listen_addresses=127.0.0.1", "start"]):
            p = subprocess.run([str(a) for a in [*as_user, *step]], capture_output=True, text=True, timeout=120)
            assert p.returncode == 0, f"{step[0]}: {p.stdout}{p.stderr}"
        storage = f"postgresql://mcnn@127.0.0.1:{port}/postgres"
        spec = tmp_path / "tune.yaml"
        spec.write_text(textwrap.dedent(TUNING.format(arm2=ARM2, duration=300)))
        # the study is created once, then two tuners work on it at the same time
        cmd = lambda n, out: [sys.executable, "-m", "mcnn.tune", spec, "--out", tmp_path / out, "--storage", storage,
                              "--trials", n, "--workers", "1"]
        subprocess.run([str(c) for c in cmd(1, "a")], check=True, capture_output=True, timeout=300)
        tuners = [start(cmd(14, "a"), open(tmp_path / "a.log", "w")),
                  start(cmd(14, "b"), open(tmp_path / "b.log", "w"))]
        wait_for(lambda: len(finished(study_trials(storage))) >= 5, 300, "five trials", tuners[0], tmp_path / "a.log")
        os.killpg(tuners[0].pid, signal.SIGINT)  # one tuner stops in the middle …
        assert tuners[0].wait(120) == 130, (tmp_path / "a.log").read_text()
        tuners[0] = start(cmd(14, "a"), open(tmp_path / "a2.log", "w"))  # … and is started again
        for i, t in enumerate(tuners):
            assert t.wait(600) == 0, (tmp_path / ("a2.log" if i == 0 else "b.log")).read_text()
        trials = study_trials(storage)
        numbers = [t.number for t in trials]
        assert len(numbers) == len(set(numbers)) == numbers[-1] + 1  # shared, no duplicate trial numbers
        done = finished(trials)
        assert 14 <= len(done) <= 14 + 2  # both tuners stop at the budget; each may finish one in flight
        assert {t.state.name for t in trials} <= {"COMPLETE", "PRUNED", "FAIL"}
        assert sum(t.state.name == "FAIL" for t in trials) <= 2  # only what the interrupted tuner had running
        assert (tmp_path / "b" / "best.yaml").exists()
    finally:
        for t in tuners:
            stop(t)
        subprocess.run([str(a) for a in [*as_user, pg_ctl, "-D", data / "db", "-m", "immediate", "stop"]], capture_output=True, timeout=60)
        shutil.rmtree(data, ignore_errors=True)


def test_an_interrupted_sqlite_tuner_continues_its_trial_count(tmp_path):
    spec = tmp_path / "tune.yaml"
    spec.write_text(textwrap.dedent(TUNING.format(arm2=ARM2, duration=600)))
    out = tmp_path / "out"
    storage = f"sqlite:///{out / 'study.db'}"
    cmd = lambda n: [sys.executable, "-m", "mcnn.tune", spec, "--out", out, "--trials", n, "--workers", "1"]
    tuner = start(cmd(50), open(tmp_path / "first.log", "w"))
    try:
        # read the study only once the tuner has made it (this process must not race it to the tables)
        wait_for(lambda: "trials finished in" in (tmp_path / "first.log").read_text() or tuner.poll() is not None,
                 120, "the tuner's start")
        assert tuner.poll() is None, (tmp_path / "first.log").read_text()
        wait_for(lambda: len(finished(study_trials(storage))) >= 3, 300, "three trials", tuner, tmp_path / "first.log")
        os.kill(tuner.pid, signal.SIGINT)  # the tuner alone: it closes its own Dask cluster
        assert tuner.wait(120) == 130, (tmp_path / "first.log").read_text()
    finally:
        stop(tuner)
    before = study_trials(storage)
    n = len(finished(before))
    assert 3 <= n < 50
    assert all(t.state.name != "RUNNING" for t in before)  # the interrupted trial is marked failed
    p = subprocess.run([str(c) for c in cmd(n + 2)], capture_output=True, text=True, timeout=600)
    assert p.returncode == 0, p.stderr
    assert f"{n} of {n + 2} trials finished" in p.stdout
    after = study_trials(storage)
    assert len(finished(after)) == n + 2
    assert [t.number for t in after] == list(range(len(after)))
    assert min(t.number for t in finished(after)[n:]) >= max(t.number for t in before)
