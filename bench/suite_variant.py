"""One suite plant run with extra experiment keys: the shared step of the bench scripts that sweep a
setting over examples/suite/ (bench/correction_average.py, bench/actuator_lag.py,
bench/suite_granular_layers.py, bench/long_run.py)."""
import json
import pathlib
import subprocess

ROOT = pathlib.Path(__file__).resolve().parents[1]


def suite_plants():
    """The plants of the suite: the experiment files of examples/suite/, by name."""
    return sorted(p.stem for p in (ROOT / "examples" / "suite").glob("*.yaml"))


def run_variant(mcnn, out, plant, name, keys, reps, jobs, csv=True):
    """Writes OUT/NAME.yaml (examples/suite/PLANT.yaml, or PLANT itself when it is a path ending in .yaml,
    extended by the YAML text `keys`), runs it with
    `mcnn run --reps REPS --jobs JOBS --no-report` (with repetition 0's CSV if `csv`) into OUT/NAME, and
    returns its summary.json as a dict. A failing run raises subprocess.CalledProcessError."""
    out = pathlib.Path(out)
    exp = out / f"{name}.yaml"
    base = pathlib.Path(plant) if plant.endswith(".yaml") else ROOT / "examples" / "suite" / (plant + ".yaml")
    exp.write_text(f"extends: ['{base}']\nname: {name}\n{keys}")
    subprocess.run([mcnn, "run", str(exp), "--reps", str(reps), "--jobs", str(jobs), "--csv", "1" if csv else "none",
                    "--no-report", "--out", str(out / name)], check=True, capture_output=True, text=True)
    return json.loads((out / name / "summary.json").read_text())
