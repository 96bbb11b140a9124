"""Parameter sweeps on Dask: ``python3 -m mcnn.sweep SWEEP.yaml --out DIR [--scheduler ADDRESS] [--workers N]``.

A sweep file (every key; paths relative to it; see examples/studies/sweep_arm2.yaml)::

    experiments: [../arm2_IV.yaml]   # one or more base experiment files
    repetitions: 3                   # seeds seed, seed+1, …: repetition i of `mcnn run` (default 1)
    seed: 1                          # optional: instead of each file's seed
    set: {duration: 60}              # optional: dotted settings applied to every run
    parameters:                      # blocks, combined with each other by product
      - product:                     # every combination of the values
          controller.inverse.plasticity.io_dcn.mtp: [5.0e-5, 1.0e-4, 2.0e-4]
          controller.inverse.range_io: {values: [0.5, 1, 2], scale: true}   # multiplies the value
          pf_pc: {values: [0.3, 1, 3], scale: true,                         # one value, several keys
                  keys: [controller.inverse.plasticity.pf_pc.ltp, controller.inverse.plasticity.pf_pc.ltd]}
      - zip:                         # the i-th values together (equal lengths)
          controller.pid.kp[0]: [2.0, 3.0]
          controller.pid.ki[0]: [1.0, 1.5]
      - random: {samples: 8, seed: 3,  # seeded samples: uniform, log-uniform, integer or a choice
                 space: {controller.forward.output_gain: {low: 1, high: 5, log: true}}}
      - settings: [{controller.architecture: I}, {controller.architecture: IV}]   # explicit

Every run (one experiment × one setting × one seed) is a Dask task: on a LocalCluster of N
processes (default: the cores) or on the scheduler at ADDRESS (its workers must import mcnn; results
come back to this process, so no shared folder is needed). A finished run is written at once to
DIR/runs/KEY.json, KEY a hash of its resolved experiment and seed: a re-run skips finished runs, a
killed worker's tasks are redone by Dask, and each run is counted once. At the end: DIR/results.csv
(one row per run: parameters, per-joint final-period MAE) and DIR/report.md with figures.
"""
from __future__ import annotations

import argparse
import csv
import io
import itertools
import json
import math
import os
import pathlib
import random
import sys

from . import experiments
from .study import (Parameter, StudyFile, add_cluster_arguments, dask_client, final_mae, progress_bar,
                    read_fixed, run_command, run_key, run_one, say, with_setting, write_json_atomically,
                    write_text_atomically)

__all__ = ["Sweep", "load_sweep", "run_sweep", "main"]


class Sweep:
    """A sweep file read and checked: `runs` lists every planned run as dicts with key, experiment
    (file), setting ({name: value}), seed and doc (the experiment document with the setting applied)."""

    def __init__(self, path):
        self.file = StudyFile(path)
        f = self.file
        f.check_keys((), {"experiments", "repetitions", "seed", "set", "parameters", "name"})
        self.name = f.get(("name",), str, default=pathlib.Path(f.path).stem)
        self.experiments = f.experiment_files()
        self.repetitions = f.get(("repetitions",), int, default=1)
        if not 1 <= self.repetitions <= 100000:
            f.fail(("repetitions",), f"must be in [1, 100000], got {self.repetitions}")
        seed = f.get(("seed",), int, default=None)
        if seed is not None and not 0 <= seed < 2 ** 64:
            f.fail(("seed",), f"a seed is an integer in [0, 2^64 - 1], got {seed}")
        self.fixed = read_fixed(f)
        self.parameters, self.settings = self._read_parameters()
        self.runs = []
        seen = set()
        for file, at in self.experiments:
            try:
                base = experiments.resolve(file)
            except (ValueError, OSError) as e:
                f.fail(at, f"cannot read the experiment: {e}")
            for setting in self.settings:
                doc = with_setting(base, self.parameters, setting, self.fixed)
                first = seed if seed is not None else experiments.check(doc)["seed"]
                for r in range(self.repetitions):
                    s = (first + r) % 2 ** 64
                    key = run_key(doc, s)
                    if key in seen:
                        continue
                    seen.add(key)
                    self.runs.append({"key": key, "experiment": file, "setting": setting, "seed": s, "doc": doc})

    def _read_parameters(self):
        f = self.file
        blocks = f.get(("parameters",), list, default=[])
        parameters, block_settings = {}, []
        for b, block in enumerate(blocks):
            at = ("parameters", b)
            if not isinstance(block, dict) or len(block) != 1:
                f.fail(at, "each block is one of product:, zip:, random:, settings:")
            kind, body = next(iter(block.items()))
            at = at + (kind,)
            if kind in ("product", "zip"):
                if not isinstance(body, dict) or not body:
                    f.fail(at, "expected a map of parameter names to value lists")
                names, columns = [], []
                for name, spec in body.items():
                    values, scale, keys = self._values(at + (name,), spec)
                    parameters.setdefault(name, Parameter(name, f.where(at + (name,)), scale, keys))
                    names.append(name)
                    columns.append(values)
                if kind == "zip":
                    lengths = {len(c) for c in columns}
                    if len(lengths) != 1:
                        f.fail(at, f"zip: the value lists have different lengths ({sorted(lengths)})")
                    combos = list(zip(*columns))
                else:
                    combos = list(itertools.product(*columns))
                block_settings.append([dict(zip(names, c)) for c in combos])
            elif kind == "random":
                block_settings.append(self._random(at, body, parameters))
            elif kind == "settings":
                if not isinstance(body, list) or not body or not all(isinstance(s, dict) for s in body):
                    f.fail(at, "expected a list of maps {parameter: value}")
                for i, s in enumerate(body):
                    for name in s:
                        parameters.setdefault(name, Parameter(name, f.where(at + (i, name))))
                block_settings.append([dict(s) for s in body])
            else:
                f.fail(at, "unknown block (known: product, zip, random, settings)")
        settings = [{}]
        for options in block_settings:
            settings = [dict(a, **b) for a in settings for b in options]
        return list(parameters.values()), settings

    def _values(self, at, spec):
        f = self.file
        scale, keys = False, None
        if isinstance(spec, dict):
            unknown = set(spec) - {"values", "scale", "keys"}
            if unknown:
                f.fail(at + (sorted(unknown)[0],), "unknown key (known: values, scale, keys)")
            scale = spec.get("scale", False)
            if not isinstance(scale, bool):
                f.fail(at + ("scale",), "expected true or false")
            keys = read_keys(f, at, spec)
            spec = spec.get("values")
            at = at + ("values",)
        if not isinstance(spec, list) or not spec:
            f.fail(at, "expected a non-empty list of values")
        return spec, scale, keys

    def _random(self, at, body, parameters):
        f = self.file
        if not isinstance(body, dict):
            f.fail(at, "expected {samples: N, seed: S, space: {...}}")
        f.check_keys(at, {"samples", "seed", "space"})
        n = f.get(at + ("samples",), int, required=True)
        if n < 1:
            f.fail(at + ("samples",), f"must be >= 1, got {n}")
        rng = random.Random(f.get(at + ("seed",), int, default=0))
        space = f.get(at + ("space",), dict, required=True)
        draws = []
        for name, spec in space.items():
            where = at + ("space", name)
            dist = read_distribution(f, where, spec)
            parameters.setdefault(name, Parameter(name, f.where(where), dist.get("scale", False), dist.get("keys")))
            draws.append((name, dist))
        out = []
        for _ in range(n):
            out.append({name: draw(dist, rng) for name, dist in draws})
        return out


def read_keys(f, at, spec):
    """The `keys:` list of a parameter (dotted names it sets with one value), or None."""
    keys = spec.get("keys")
    if keys is None:
        return None
    if not isinstance(keys, list) or not keys or not all(isinstance(k, str) for k in keys):
        f.fail(at + ("keys",), "expected a non-empty list of dotted names")
    return keys


def read_distribution(f, at, spec):
    """A parameter's range in a study file: {low, high[, log][, step]} for numbers (type float or
    int, from the bounds' types unless `type` says), or {choices: [...]}; `scale: true` multiplies.
    Checked: bounds in order (and > 0 for log), choices not empty."""
    if not isinstance(spec, dict):
        f.fail(at, "expected {low: A, high: B[, log: true]} or {choices: [...]}")
    f.check_keys(at, {"type", "low", "high", "log", "step", "choices", "scale", "keys"})
    d = dict(spec)
    d["keys"] = read_keys(f, at, spec)
    kind = d.get("type")
    if "choices" in d:
        if kind not in (None, "categorical"):
            f.fail(at + ("type",), "choices go with type: categorical")
        if not isinstance(d["choices"], list) or not d["choices"]:
            f.fail(at + ("choices",), "a categorical parameter needs a non-empty list of choices")
        d["type"] = "categorical"
    else:
        for k in ("low", "high"):
            v = f.get(at + (k,), (int, float), required=True)
            if not math.isfinite(v):
                f.fail(at + (k,), f"must be finite, got {v}")
        if kind is None:
            kind = "int" if isinstance(d["low"], int) and isinstance(d["high"], int) and not d.get("log") else "float"
        if kind not in ("float", "int"):
            f.fail(at + ("type",), f"unknown type {kind!r} (known: float, int, categorical)")
        d["type"] = kind
        if not d["low"] < d["high"]:
            f.fail(at + ("low",), f"bounds inverted or empty: low {d['low']} is not below high {d['high']}")
        if d.get("log") and d["low"] <= 0:
            f.fail(at + ("low",), f"a log range needs low > 0, got {d['low']}")
        if "step" in d and not (isinstance(d["step"], (int, float)) and d["step"] > 0):
            f.fail(at + ("step",), f"step must be > 0, got {d['step']!r}")
    if not isinstance(d.get("scale", False), bool):
        f.fail(at + ("scale",), "expected true or false")
    return d


def draw(dist, rng):
    """One seeded sample of a distribution from read_distribution."""
    if dist["type"] == "categorical":
        return dist["choices"][rng.randrange(len(dist["choices"]))]
    lo, hi = dist["low"], dist["high"]
    if dist["type"] == "int":
        step = int(dist.get("step", 1))
        return lo + step * rng.randrange((hi - lo) // step + 1)
    if dist.get("log"):
        return math.exp(rng.uniform(math.log(lo), math.log(hi)))
    return rng.uniform(lo, hi)


def load_sweep(path):
    """Reads and checks a sweep file (StudyError naming file, line and key)."""
    return Sweep(path)


def run_sweep(sweep, out, scheduler=None, workers=None, log=say):
    """Runs the runs of `sweep` not yet in out/runs on Dask and writes results.csv and report.md.
    Returns the number of runs that failed (0: all there)."""
    out = pathlib.Path(out)
    (out / "runs").mkdir(parents=True, exist_ok=True)
    write_json_atomically(out / "sweep.json", {
        "sweep": sweep.file.path, "name": sweep.name,
        "runs": [{k: r[k] for k in ("key", "experiment", "setting", "seed")} for r in sweep.runs]})
    done = {r["key"] for r in sweep.runs if _finished(out, r["key"])}
    pending = [r for r in sweep.runs if r["key"] not in done]
    log(f"mcnn.sweep {sweep.name}: {len(sweep.runs)} runs ({len(done)} already finished, {len(pending)} to run)")
    failures = 0
    if pending:
        from dask.distributed import as_completed
        client, cluster, dashboard = dask_client(scheduler, workers)
        try:
            n_workers = len(client.scheduler_info().get("workers", {}))
            log(f"Dask: {n_workers} worker(s) at {client.scheduler.address}"
                + (f"; dashboard {dashboard}" if dashboard else "; no dashboard (it needs bokeh)"))
            futures = {}
            for r in pending:
                fut = client.submit(run_one, r["doc"], r["seed"], key=f"mcnn-run-{r['key']}", pure=False)
                futures[fut] = r
            bar = progress_bar(len(sweep.runs), len(done), "run")
            try:
                for fut in as_completed(futures):
                    r = futures[fut]
                    try:
                        record = fut.result()
                    except Exception as e:  # a run that raised: reported, the others go on
                        failures += 1
                        log(f"run {r['key']} ({pathlib.Path(r['experiment']).name}, {r['setting']}, seed {r['seed']}) "
                            f"failed: {type(e).__name__}: {e}")
                        continue
                    write_json_atomically(out / "runs" / f"{r['key']}.json", {
                        "key": r["key"], "experiment": r["experiment"], "setting": r["setting"], "seed": r["seed"],
                        "document": r["doc"], "record": record})
                    bar.update(1)
            finally:
                bar.close()
                for fut in futures:
                    fut.cancel()
        finally:
            client.close()
            if cluster is not None:
                cluster.close()
    rows = write_results(sweep, out)
    write_report(sweep, rows, out)
    log(f"wrote {out / 'results.csv'} ({len(rows)} runs) and {out / 'report.md'}")
    return failures


def _finished(out, key):
    path = out / "runs" / f"{key}.json"
    try:
        with open(path, encoding="utf-8") as f:
            return json.load(f).get("key") == key
    except (OSError, ValueError):
        return False


def write_results(sweep, out):
    """results.csv from the run files of the planned runs, in plan order; returns the rows as dicts."""
    names = [p.name for p in sweep.parameters]
    rows, joints = [], 0
    for r in sweep.runs:
        path = out / "runs" / f"{r['key']}.json"
        if not path.exists():
            continue
        with open(path, encoding="utf-8") as f:
            rec = json.load(f)["record"]
        joints = max(joints, len(rec["final_mae"]))
        rows.append({"experiment": os.path.relpath(r["experiment"], sweep.file.dir), "key": r["key"],
                     "seed": r["seed"], **{n: _cell(r["setting"].get(n)) for n in names},
                     "diverged": int(rec["diverged"]), "final_mae": rec["final_mae"],
                     "final_mae_sum": final_mae(rec), "wall_s": rec["wall_s"]})
    header = ["experiment", "key", "seed", *names, "diverged",
              *[f"final_mae_{j}" for j in range(joints)], "final_mae_sum", "wall_s"]
    buf = io.StringIO()
    w = csv.writer(buf, lineterminator="\n")
    w.writerow(header)
    for row in rows:
        maes = [("" if v is None else repr(v)) for v in row["final_mae"]] + [""] * (joints - len(row["final_mae"]))
        w.writerow([row["experiment"], row["key"], row["seed"], *[row[n] for n in names], row["diverged"], *maes,
                    repr(row["final_mae_sum"]), repr(row["wall_s"])])
    write_text_atomically(out / "results.csv", buf.getvalue())
    return rows


def _cell(v):
    return json.dumps(v) if isinstance(v, (list, dict)) else ("" if v is None else v)


def write_report(sweep, rows, out):
    """report.md: MAE against each parameter (mean and 95 % CI over seeds and the other parameters),
    heat maps for two-parameter grids, and the best settings."""
    from . import _study_plots as plots
    names = [p.name for p in sweep.parameters]
    lines = [f"# Sweep {sweep.name}", "",
             f"{len(rows)} of {len(sweep.runs)} runs; {len(sweep.experiments)} experiment(s), "
             f"{sweep.repetitions} seed(s) per setting; generated by `python3 -m mcnn.sweep {sweep.file.path}`.",
             "", "Objective shown: the final-period MAE summed over the joints [rad] (diverged runs: inf, left out of "
             "the means and counted).", ""]
    figures = out / "figures"
    for name in names:
        png = plots.mae_against(rows, name, figures / f"mae_vs_{_safe(name)}.png")
        if png:
            lines += [f"![MAE against {name}](figures/{png.name})", ""]
    pairs = [(a, b) for i, a in enumerate(names) for b in names[i + 1:] if plots.full_grid(rows, a, b)]
    if pairs:
        lines += ["## Heat maps", "", "Each pair of parameters that forms a full grid: the mean Σ final MAE over the "
                  "seeds and over every value of the other parameters.", ""]
    for a, b in pairs[:10]:
        png = plots.heat_map(rows, a, b, figures / f"heat_{_safe(a)}__{_safe(b)}.png")
        if png:
            lines += [f"![heat map of {a} and {b}](figures/{png.name})", ""]
    lines += ["## Best settings", "", "| rank | setting | mean Σ final MAE [rad] | 95 % CI | runs | diverged |",
              "|---|---|---|---|---|---|"]
    for i, (setting, m, ci, n, div) in enumerate(plots.ranked_settings(rows, names)[:10]):
        text = ", ".join(f"`{k}` = {v}" for k, v in setting.items()) or "(base)"
        lines.append(f"| {i + 1} | {text} | {m:.5g} | ± {ci:.2g} | {n} | {div} |")
    write_text_atomically(out / "report.md", "\n".join(lines) + "\n")


def _safe(name):
    return "".join(c if c.isalnum() else "_" for c in name).strip("_")


def main(argv=None):
    ap = argparse.ArgumentParser(prog="python3 -m mcnn.sweep", description=__doc__.split("\n\n")[0])
    ap.add_argument("sweep", help="the sweep file (YAML)")
    ap.add_argument("--out", required=True, help="output folder (re-running skips the runs already there)")
    add_cluster_arguments(ap)
    args = ap.parse_args(argv)

    def run():
        return 1 if run_sweep(load_sweep(args.sweep), args.out, args.scheduler, args.workers) else 0
    return run_command("mcnn.sweep", run)

if __name__ == "__main__":
    sys.exit(main())
