"""Parameter studies: dotted parameters on experiment documents, sweeps (equal to `mcnn run`, resumed
without re-running), and the errors of bad study files (file, line, key, before any run)."""
import csv
import os
import pathlib
import subprocess
import sys
import textwrap

import numpy as np
import pytest

import mcnn
from mcnn.study import StudyError, apply_setting, parse_path, run_key
from mcnn import sweep as sweep_module
from mcnn import tune as tune_module

SOURCE = pathlib.Path(os.environ.get("MCNN_SOURCE_DIR", pathlib.Path(__file__).resolve().parents[2]))
ARM2 = SOURCE / "examples" / "arm2_IV.yaml"
SANITIZED = os.environ.get("MCNN_SANITIZED") == "1"


def circuit(doc, which):
    c = mcnn.control.CerebellarController.from_experiment(doc)
    return (c.inverse_circuit if which == "inverse" else c.forward_circuit).parameters


# ---------------------------------------------------------------------------------------------- names

def test_parse_path_reads_keys_and_indices():
    assert parse_path("controller.forward.range_io[1][0][1]") == ["controller", "forward", "range_io", 1, 0, 1]
    assert parse_path("duration") == ["duration"]
    for bad in ["", "a..b", "[1]", "a.", "a b", "a[x]", "a.[1]", "a[-1]"]:
        with pytest.raises(ValueError):
            parse_path(bad)


def test_a_circuit_index_addresses_the_resolved_shape_whatever_the_file_form():
    doc = mcnn.experiments.resolve(ARM2)
    doc["controller"]["forward"]["range_io"] = [-0.2, 0.2]  # the short form: one range for all
    apply_setting(doc, parse_path("controller.forward.range_io[1][0][1]"), 0.5)
    r = circuit(doc, "forward").range_io  # (N, C, 2)
    expected = np.array([[[-0.2, 0.2], [-0.2, 0.2]], [[-0.2, 0.5], [-0.2, 0.2]]])
    np.testing.assert_array_equal(r, expected)
    # a plasticity field, per joint and channel, absent from the file
    apply_setting(doc, parse_path("controller.inverse.plasticity.io_dcn.mtp[1][0]"), 3e-4)
    np.testing.assert_array_equal(circuit(doc, "inverse").plasticity.io_dcn.mtp, [[1e-4, 1e-4], [3e-4, 1e-4]])
    np.testing.assert_array_equal(circuit(doc, "forward").plasticity.io_dcn.mtp, np.full((2, 2), 1e-4))


def test_scale_multiplies_the_whole_value_or_the_indexed_part():
    doc = mcnn.experiments.resolve(ARM2)
    apply_setting(doc, parse_path("controller.inverse.range_io"), 0.5, scale=True)
    np.testing.assert_array_equal(circuit(doc, "inverse").range_io, [[[-0.1, 0.1], [-0.4, 0.4]]] * 2)
    apply_setting(doc, parse_path("controller.inverse.output_gain[1]"), 2.0, scale=True)
    np.testing.assert_array_equal(circuit(doc, "inverse").output_gain, [5.0, 10.0])
    apply_setting(doc, parse_path("controller.pid.kp[0]"), 2.0, scale=True)
    assert doc["controller"]["pid"]["kp"] == [5.8, 2.3]


def test_outside_a_circuit_a_list_is_indexed_and_a_number_is_repeated_per_joint():
    doc = mcnn.experiments.resolve(ARM2)
    apply_setting(doc, parse_path("reference.amplitude[1]"), 0.3)
    assert doc["reference"]["amplitude"] == [0.4, 0.3]
    doc["plant"]["friction"] = 0.05
    apply_setting(doc, parse_path("plant.friction[0]"), 0.1)
    assert doc["plant"]["friction"] == [0.1, 0.05]
    with pytest.raises(ValueError, match=r"index \[5\] is outside reference.amplitude"):
        apply_setting(doc, parse_path("reference.amplitude[5]"), 0.3)
    with pytest.raises(ValueError, match="not in the experiment"):
        apply_setting(doc, parse_path("plant.nothing_here[0]"), 1.0)


def test_resolve_merges_extends_and_makes_file_names_absolute():
    doc = mcnn.experiments.resolve(SOURCE / "examples" / "studies" / "icub_thesis_ranges.yaml")
    assert os.path.isabs(doc["plant"]["model"]) and os.path.exists(doc["plant"]["model"])
    assert doc["controller"]["inverse"]["range_io"][0] == [[-0.4, 0.4], [-0.4, 0.4]]  # thesis_ranges over quarter
    assert "extends" not in doc
    info = mcnn.experiments.check(doc)
    assert (info["joints"], info["architecture"], info["repetitions"]) == (3, "IV", 20)


def test_run_key_changes_with_any_setting_and_the_seed():
    doc = mcnn.experiments.resolve(ARM2)
    k = run_key(doc, 1)
    assert k == run_key(mcnn.experiments.resolve(ARM2), 1) and len(k) == 20
    assert run_key(doc, 2) != k
    doc["controller"]["inverse"]["output_gain"] = 5.000000001
    assert run_key(doc, 1) != k


# ---------------------------------------------------------------------------------------------- sweeps

def write(path, text):
    path.write_text(textwrap.dedent(text))
    return path


def run_cli(module, *args, check=True):
    env = dict(os.environ)
    p = subprocess.run([sys.executable, "-m", module, *map(str, args)], capture_output=True, text=True, env=env,
                       timeout=600)
    if check and p.returncode != 0:
        raise AssertionError(f"{module} {args} exited {p.returncode}:\n{p.stdout}\n{p.stderr}")
    return p


def read_rows(path):
    with open(path) as f:
        return list(csv.DictReader(f))


@pytest.mark.skipif(SANITIZED, reason="Dask worker processes are not run under the sanitizers")
def test_a_sweep_equals_mcnn_run_and_a_rerun_only_redoes_missing_runs(tmp_path):
    spec = write(tmp_path / "sweep.yaml", f"""\
        experiments: [{ARM2}]
        repetitions: 2
        set: {{duration: 12}}
        parameters:
          - product:
              controller.inverse.plasticity.io_dcn.mtp: [1.0e-4, 4.0e-4]
        """)
    out = tmp_path / "out"
    p = run_cli("mcnn.sweep", spec, "--out", out, "--workers", "1")
    assert "4 runs (0 already finished, 4 to run)" in p.stdout
    rows = read_rows(out / "results.csv")
    assert len(rows) == 4 and len({r["key"] for r in rows}) == 4
    # The same numbers as `mcnn run` (run_experiment) of the same setting: seed s is repetition s - 1.
    for mtp in (1e-4, 4e-4):
        doc = mcnn.experiments.resolve(ARM2)
        doc["duration"] = 12
        doc["controller"]["inverse"]["plasticity"] = {"io_dcn": {"mtp": mtp}}
        s = mcnn.experiments.run_experiment(doc, reps=2)
        final = s["mae_per_repetition"][:, :, -1]
        mine = [r for r in rows if float(r["controller.inverse.plasticity.io_dcn.mtp"]) == mtp]
        for r in mine:
            i = int(r["seed"]) - 1
            assert [float(r["final_mae_0"]), float(r["final_mae_1"])] == final[i].tolist()  # bit for bit
    assert (out / "report.md").read_text().count("![") >= 1
    # A re-run runs nothing; with one run file gone it runs that one only, to the same numbers.
    p = run_cli("mcnn.sweep", spec, "--out", out, "--workers", "1")
    assert "4 runs (4 already finished, 0 to run)" in p.stdout
    (out / "runs" / f"{rows[2]['key']}.json").unlink()
    p = run_cli("mcnn.sweep", spec, "--out", out, "--workers", "1")
    assert "4 runs (3 already finished, 1 to run)" in p.stdout
    again = read_rows(out / "results.csv")
    strip = lambda rs: [{k: v for k, v in r.items() if k != "wall_s"} for r in rs]
    assert strip(again) == strip(rows)


def test_sweep_blocks_combine_by_product_and_zip_and_random_are_seeded(tmp_path):
    spec = write(tmp_path / "sweep.yaml", f"""\
        experiments: [{ARM2}]
        parameters:
          - zip:
              controller.pid.kp[0]: [2.0, 3.0]
              controller.pid.ki[0]: [1.0, 1.5]
          - product:
              controller.inverse.output_gain: [4, 5, 6]
          - random: {{samples: 2, seed: 7, space: {{controller.forward.output_gain: {{low: 1, high: 5, log: true}}}}}}
        """)
    s = sweep_module.load_sweep(spec)
    assert len(s.runs) == 2 * 3 * 2
    pairs = {(r["setting"]["controller.pid.kp[0]"], r["setting"]["controller.pid.ki[0]"]) for r in s.runs}
    assert pairs == {(2.0, 1.0), (3.0, 1.5)}
    draws = sorted({r["setting"]["controller.forward.output_gain"] for r in s.runs})
    assert len(draws) == 2 and all(1 <= d <= 5 for d in draws)
    assert draws == sorted({r["setting"]["controller.forward.output_gain"] for r in sweep_module.load_sweep(spec).runs})
    assert s.runs[0]["doc"]["controller"]["pid"]["kp"] == [2.0, 2.3]


# ---------------------------------------------------------------------------------------------- errors

BAD_SWEEPS = {
    "unknown dotted parameter": ("""\
        experiments: [{arm2}]
        parameters:
          - product:
              controller.inverse.plasticity.io_dcn.mtpp: [1.0e-4]
        """, r"sweep.yaml:4: .*controller.inverse.plasticity.io_dcn.mtpp.*not a valid experiment.*mtpp"),
    "key given twice": ("""\
        experiments: [{arm2}]
        repetitions: 2
        repetitions: 3
        """, r"sweep.yaml:3: repetitions: key given twice"),
    "zip lengths": ("""\
        experiments: [{arm2}]
        parameters:
          - zip: {{"controller.pid.kp[0]": [1, 2], "controller.pid.ki[0]": [1]}}
        """, r"sweep.yaml:3: parameters\[0\].zip: zip: the value lists have different lengths"),
    "missing experiment": ("""\
        experiments: [nowhere.yaml]
        """, r"sweep.yaml:1: experiments\[0\]: file not found"),
    "bad name": ("""\
        experiments: [{arm2}]
        parameters:
          - product: {{"controller..pid": [1]}}
        """, r"sweep.yaml:3: .*'\.' where a key is expected"),
    "index outside": ("""\
        experiments: [{arm2}]
        parameters:
          - product: {{"controller.pid.kp[7]": [1]}}
        """, r"sweep.yaml:3: .*index \[7\] is outside controller.pid.kp"),
}


@pytest.mark.parametrize("case", sorted(BAD_SWEEPS))
def test_bad_sweep_files_name_file_line_and_key(tmp_path, case):
    text, pattern = BAD_SWEEPS[case]
    spec = write(tmp_path / "sweep.yaml", text.format(arm2=ARM2))
    with pytest.raises(StudyError, match=pattern):
        sweep_module.load_sweep(spec)


BAD_TUNINGS = {
    "bounds inverted": ("""\
        experiments: [{arm2}]
        space:
          controller.inverse.plasticity.io_dcn.mtp: {{low: 1.0e-3, high: 1.0e-5, log: true}}
        """, r"tune.yaml:3: space.controller.inverse.plasticity.io_dcn.mtp.low: bounds inverted"),
    "categorical without choices": ("""\
        experiments: [{arm2}]
        space:
          controller.inverse.dcn: {{choices: []}}
        """, r"tune.yaml:3: space.controller.inverse.dcn.choices: a categorical parameter needs a non-empty list"),
    "unknown dotted parameter": ("""\
        experiments: [{arm2}]
        space:
          controller.inverse.no_such_setting: {{low: 1, high: 2}}
        """, r"tune.yaml:3: .*controller.inverse.no_such_setting.*not a valid experiment"),
    "log range through zero": ("""\
        experiments: [{arm2}]
        space:
          controller.inverse.output_gain: {{low: 0, high: 2, log: true}}
        """, r"tune.yaml:3: .*log range needs low > 0"),
    "unknown sampler": ("""\
        experiments: [{arm2}]
        space: {{controller.inverse.output_gain: {{low: 1.0, high: 2.0}}}}
        sampler: {{type: grid}}
        """, r"tune.yaml:3: sampler.type: unknown type 'grid'"),
    "a value out of the field's bounds": ("""\
        experiments: [{arm2}]
        space: {{controller.inverse.plasticity.io_dcn.alpha: {{low: -5.0, high: 2.0}}}}
        """, r"tune.yaml:2: .*alpha.*not a valid experiment"),
}


@pytest.mark.parametrize("case", sorted(BAD_TUNINGS))
def test_bad_tuning_files_name_file_line_and_key(tmp_path, case):
    text, pattern = BAD_TUNINGS[case]
    spec = write(tmp_path / "tune.yaml", text.format(arm2=ARM2))
    with pytest.raises(StudyError, match=pattern):
        tune_module.load_tuning(spec)


def test_a_storage_that_does_not_connect_is_an_error_before_any_run(tmp_path):
    spec = write(tmp_path / "tune.yaml", f"""\
        experiments: [{ARM2}]
        space: {{controller.inverse.output_gain: {{low: 1.0, high: 2.0}}}}
        """)
    p = run_cli("mcnn.tune", spec, "--out", tmp_path / "out", "--storage",
                "postgresql://nobody:secret@127.0.0.1:1/none", check=False)
    assert p.returncode == 2, p.stderr
    assert "cannot open the study storage postgresql://nobody:***@127.0.0.1:1/none" in p.stderr
    assert "secret" not in p.stderr
    assert "Dask" not in p.stdout  # nothing was started


def test_the_cli_reports_a_bad_file_in_one_line(tmp_path):
    spec = write(tmp_path / "sweep.yaml", "experiments: [nowhere.yaml]\n")
    p = run_cli("mcnn.sweep", spec, "--out", tmp_path / "out", check=False)
    assert p.returncode == 2
    assert p.stderr.strip().count("\n") == 0 and "sweep.yaml:1: experiments[0]: file not found" in p.stderr


def test_a_named_parameter_sets_one_value_on_all_its_keys(tmp_path):
    spec = write(tmp_path / "sweep.yaml", f"""\
        experiments: [{ARM2}]
        parameters:
          - product:
              io_dcn: {{values: [2.0], scale: true,
                       keys: [controller.inverse.plasticity.io_dcn.mtp, controller.forward.plasticity.io_dcn.mtd]}}
        """)
    (run,) = sweep_module.load_sweep(spec).runs
    assert run["setting"] == {"io_dcn": 2.0}
    np.testing.assert_array_equal(circuit(run["doc"], "inverse").plasticity.io_dcn.mtp, np.full((2, 2), 2e-4))
    np.testing.assert_array_equal(circuit(run["doc"], "inverse").plasticity.io_dcn.mtd, np.full((2, 2), 1e-5))
    np.testing.assert_array_equal(circuit(run["doc"], "forward").plasticity.io_dcn.mtd, np.full((2, 2), 2e-5))
    bad = write(tmp_path / "bad.yaml", f"""\
        experiments: [{ARM2}]
        parameters:
          - product:
              io_dcn: {{values: [2.0], keys: [controller.inverse.plasticity.io_dcn.mtp, controller.nothing]}}
        """)
    with pytest.raises(StudyError, match=r"bad.yaml:4: .*io_dcn.*not a valid experiment"):
        sweep_module.load_sweep(bad)


@pytest.mark.skipif(SANITIZED, reason="Dask worker processes are not run under the sanitizers")
def test_tuning_prunes_inside_runs_and_writes_a_preset_that_extends_an_experiment(tmp_path):
    import optuna
    import yaml
    spec = write(tmp_path / "tune.yaml", f"""\
        name: prune
        experiments: [{ARM2}]
        repetitions: 1
        set: {{duration: 40}}
        space:
          controller.inverse.plasticity.io_dcn.mtp: {{low: 1.0e-6, high: 1.0e-3, log: true}}
          controller.inverse.output_gain: {{low: 0.5, high: 8.0}}
        sampler: {{type: random, seed: 3}}
        pruner: {{type: median, startup_trials: 2}}
        trials: 10
        """)
    out = tmp_path / "out"
    run_cli("mcnn.tune", spec, "--out", out, "--workers", "1")
    study = optuna.load_study(study_name="prune", storage=f"sqlite:///{out / 'study.db'}")
    trials = study.get_trials()
    assert sum(t.state.name in ("COMPLETE", "PRUNED") for t in trials) == 10
    complete = [t for t in trials if t.state.name == "COMPLETE"]
    pruned = [t for t in trials if t.state.name == "PRUNED"]
    assert complete and pruned
    for t in pruned:  # stopped inside the run, at the end of a period worse than the median so far
        assert "stopped early" in t.user_attrs["pruned_because"] and not t.user_attrs["diverged"]
        assert 0 < len(t.intermediate_values) < 10
    for t in complete:
        assert len(t.user_attrs["period_mae"][0]) == 10 and sorted(t.intermediate_values) == list(range(10))
        assert t.value == pytest.approx(t.user_attrs["final_mae"][0])
    # best.yaml is a preset: an experiment extending the base and it runs with the best setting
    best = yaml.safe_load((out / "best.yaml").read_text())
    assert best["controller"]["inverse"]["plasticity"]["io_dcn"]["mtp"] == study.best_params[
        "controller.inverse.plasticity.io_dcn.mtp"]
    tuned = write(tmp_path / "tuned.yaml", f"""\
        extends: [{ARM2}, {out / 'best.yaml'}]
        duration: 40
        """)
    s = mcnn.experiments.run_experiment(tuned, reps=1)
    assert s["mae_per_repetition"][0, :, -1].sum() == pytest.approx(study.best_value, rel=1e-12)
    report = (out / "report.md").read_text()
    assert "## Check on the objective's and the held-out experiments" in report and "figures/history.png" in report


@pytest.mark.skipif(SANITIZED, reason="Dask worker processes are not run under the sanitizers")
def test_weighted_and_multi_objective_tuning(tmp_path):
    import optuna
    base = f"""\
        experiments: [{ARM2}]
        repetitions: 1
        set: {{duration: 40}}
        space:
          controller.inverse.output_gain: {{low: 0.5, high: 8.0}}
        sampler: {{type: {{sampler}}, seed: 3}}
        trials: 6
        """
    weighted = write(tmp_path / "weighted.yaml", "name: weighted\nobjective: {mae: 1.0, dtau_c: 0.25}\n"
                     + textwrap.dedent(base).replace("{sampler}", "random"))
    run_cli("mcnn.tune", weighted, "--out", tmp_path / "w", "--workers", "1")
    study = optuna.load_study(study_name="weighted", storage=f"sqlite:///{tmp_path / 'w' / 'study.db'}")
    for t in study.get_trials():
        assert t.state.name == "COMPLETE"  # pruning is off: it works on the MAE alone
        # the value is the weighted sum of the two metrics of its one run, recomputed independently
        doc = mcnn.experiments.resolve(ARM2)
        doc["duration"] = 40
        doc["controller"]["inverse"]["output_gain"] = t.params["controller.inverse.output_gain"]
        s = mcnn.experiments.run_experiment(doc, reps=1)
        mae = s["mae_per_repetition"][0, :, -1].sum()
        effort = s["dtau_c_per_repetition"][0, :, -1].sum()
        assert effort > 0 and t.value == pytest.approx(mae + 0.25 * effort, rel=1e-12)
    multi = write(tmp_path / "multi.yaml", "name: multi\nobjective: [mae, dtau_c]\n"
                  + textwrap.dedent(base).replace("{sampler}", "nsga2"))
    run_cli("mcnn.tune", multi, "--out", tmp_path / "m", "--workers", "1")
    study = optuna.load_study(study_name="multi", storage=f"sqlite:///{tmp_path / 'm' / 'study.db'}")
    assert len(study.directions) == 2 and all(len(t.values) == 2 for t in study.get_trials())
    report = (tmp_path / "m" / "report.md").read_text()
    assert "## Pareto front" in report and "figures/pareto.png" in report
    assert "Σ final-period mean |Δτ_c| [N·m]" in report
    assert (tmp_path / "m" / "best.yaml").exists()


@pytest.mark.parametrize("objective,pattern", [
    ("objective: effort", r"tune.yaml:3: objective: unknown metric 'effort'"),
    ("objective: {mae: -1}", r"tune.yaml:3: objective.mae: a weight must be a number > 0"),
    ("objective: [mae, dtau_c]\nsampler: cmaes", r"tune.yaml:4: sampler.type: cmaes optimises one objective"),
])
def test_bad_objectives_are_errors(tmp_path, objective, pattern):
    spec = write(tmp_path / "tune.yaml", f"experiments: [{ARM2}]\nspace: {{controller.inverse.output_gain: "
                                         f"{{low: 1.0, high: 2.0}}}}\n{objective}\n")
    with pytest.raises(StudyError, match=pattern):
        tune_module.load_tuning(spec)


def test_an_interrupt_inside_a_held_block_is_raised_when_the_block_ends():
    import signal
    from mcnn.study import DeferredInterrupt
    before = signal.getsignal(signal.SIGINT)
    guard = DeferredInterrupt().install()
    try:
        reached = []
        with pytest.raises(KeyboardInterrupt):
            with guard.held():
                with guard.held():  # nested: only the outermost end raises
                    os.kill(os.getpid(), signal.SIGINT)
                    reached.append("inner")
                reached.append("outer")
        assert reached == ["inner", "outer"]
        with pytest.raises(KeyboardInterrupt):  # outside a held block: at once
            os.kill(os.getpid(), signal.SIGINT)
            for _ in range(1000):
                pass
        with guard.held():  # nothing pending is left over
            pass
    finally:
        guard.restore()
    assert signal.getsignal(signal.SIGINT) is before
