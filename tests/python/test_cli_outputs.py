"""`mcnn run` output folders: `--csv none|N|all` chooses which repetitions write their per-tick CSV,
and a reused `--out` first loses the files its manifest lists (no stale run_2.csv beside a
2-repetition summary), while files mcnn did not write stay."""
import json
import os
import subprocess

import pytest

from yaml_free_loader import arm2_short


def run(cli, experiment, out, *args):
    return subprocess.run([cli, "run", str(experiment), "--out", str(out), "--jobs", "2", *args],
                          capture_output=True, text=True, timeout=300)


@pytest.fixture
def cli():
    cli = os.environ.get("MCNN_CLI")
    if not cli:
        pytest.skip("MCNN_CLI not set (run through ctest)")
    return cli


@pytest.fixture
def experiment(tmp_path, source_dir):
    path = tmp_path / "arm2.json"
    path.write_text(json.dumps(arm2_short(source_dir, duration=4.0, repetitions=3)))
    return path


def csvs(out):
    return sorted(f for f in os.listdir(out) if f.endswith(".csv"))


@pytest.mark.parametrize("choice,expected", [("none", []), ("1", ["run_0.csv"]), ("2", ["run_0.csv", "run_1.csv"]),
                                             ("all", ["run_0.csv", "run_1.csv", "run_2.csv"])])
def test_csv_chooses_the_repetitions_that_write_their_csv(cli, experiment, tmp_path, choice, expected):
    out = tmp_path / "out"
    p = run(cli, experiment, out, "--csv", choice, "--no-report")
    assert p.returncode == 0, p.stderr
    assert csvs(out) == expected
    summary = json.loads((out / "summary.json").read_text())
    assert len(summary["repetitions"]) == 3 and all(r["completed"] for r in summary["repetitions"])


@pytest.mark.parametrize("bad", ["some", "-1", "1.5", ""])
def test_a_bad_csv_choice_is_refused(cli, experiment, tmp_path, bad):
    p = run(cli, experiment, tmp_path / "out", "--csv", bad)
    assert p.returncode != 0
    assert "--csv" in p.stderr and "none, all or a number" in p.stderr


def test_a_reused_out_folder_loses_only_the_stale_files_of_the_run_before(cli, experiment, tmp_path):
    out = tmp_path / "out"
    assert run(cli, experiment, out, "--no-report").returncode == 0
    assert csvs(out) == ["run_0.csv", "run_1.csv", "run_2.csv"]
    manifest = json.loads((out / "manifest.json").read_text())
    assert sorted(manifest["files"]) == ["columns.json", "run_0.csv", "run_1.csv", "run_2.csv", "summary.json"]
    (out / "notes.txt").write_text("mine")
    p = run(cli, experiment, out, "--reps", "2", "--no-report")
    assert p.returncode == 0, p.stderr
    assert csvs(out) == ["run_0.csv", "run_1.csv"]  # run_2.csv of the run before is gone
    assert (out / "notes.txt").read_text() == "mine"
    assert len(json.loads((out / "summary.json").read_text())["repetitions"]) == 2


def test_a_manifest_that_mcnn_did_not_write_stops_the_run_before_anything_is_removed(cli, experiment, tmp_path):
    out = tmp_path / "out"
    out.mkdir()
    (out / "keep.txt").write_text("x")
    (out / "manifest.json").write_text(json.dumps({"written_by": "mcnn", "files": ["../keep.txt"]}))
    p = run(cli, experiment, out, "--no-report")
    assert p.returncode != 0
    assert "manifest.json" in p.stderr and "not a plain file name" in p.stderr
    assert (out / "keep.txt").exists() and not (out / "summary.json").exists()
    (out / "manifest.json").write_text("not json")
    p = run(cli, experiment, out, "--no-report")
    assert p.returncode != 0 and "not a manifest written by mcnn" in p.stderr


def test_the_report_files_are_in_the_manifest_and_go_with_the_next_run(cli, experiment, tmp_path):
    out = tmp_path / "out"
    p = run(cli, experiment, out)
    if p.returncode != 0 and "matplotlib" in p.stderr:
        pytest.skip("matplotlib missing")
    assert p.returncode == 0, p.stderr
    files = json.loads((out / "manifest.json").read_text())["files"]
    assert "report.html" in files and "mae.svg" in files
    assert run(cli, experiment, out, "--no-report").returncode == 0
    assert not (out / "report.html").exists()  # a stale report of other numbers does not stay


def test_a_full_disk_is_an_error_naming_the_file(cli, experiment, tmp_path):
    # A real full file system: a 256 KiB tmpfs (needs the right to mount; skipped without it).
    mnt = tmp_path / "small"
    mnt.mkdir()
    if subprocess.run(["mount", "-t", "tmpfs", "-o", "size=256k", "tmpfs", str(mnt)], capture_output=True).returncode:
        pytest.skip("cannot mount a tmpfs here")
    try:
        long = json.loads(experiment.read_text())
        long["duration"] = 200.0  # a 2 MB CSV
        experiment.write_text(json.dumps(long))
        out = mnt / "out"
        p = run(cli, experiment, out, "--reps", "1", "--no-report")
        assert p.returncode == 1
        assert f"cannot write '{out}/run_0.csv'" in p.stderr and "No space left on device" in p.stderr
        assert not [f for f in os.listdir(out) if ".tmp." in f]  # the partial CSV is gone
        summary = json.loads((out / "summary.json").read_text())
        assert summary["repetitions"][0]["completed"] is False
    finally:
        subprocess.run(["umount", str(mnt)], capture_output=True)
