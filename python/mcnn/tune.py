"""Tuning with Optuna: ``python3 -m mcnn.tune TUNE.yaml --out DIR [--storage URL] [--trials N] [--workers N]``.

A tuning file (every key; paths relative to it; see examples/studies/tune_icub.yaml)::

    name: tune_icub                  # the Optuna study name (default: the file's name)
    experiments: [icub_thesis_ranges.yaml]   # the objective's experiment files
    seeds: [1, 2]                    # or repetitions: R (seeds: each file's seed + 0 … R−1)
    held_out: [../icub/appendix_c/archIV_caseB.yaml]   # optional: checked with the best setting only
    references: [../icub/appendix_c/archIV_caseA.yaml] # optional: run as they are in the check, to compare
    check_repetitions: 10            # seeds of the check, after the objective's (default: the objective's)
    set: {duration: 80}              # optional: dotted settings applied to every run
    space:                           # dotted parameters: float / log-float / int / categorical
      controller.inverse.plasticity.io_dcn.mtp: {low: 1.0e-5, high: 1.0e-3, log: true}
      controller.inverse.range_io: {low: 0.1, high: 1.5, log: true, scale: true}   # multiplies
      controller.pid.window: {low: 5, high: 20}                                   # int bounds: int
      controller.inverse.dcn: {choices: [nested_tanh, plain_sum]}
    objective: mae                   # or {mae: 1, dtau_c: 0.5} (weighted sum), or [mae, dtau_c] (Pareto)
    sampler: {type: tpe, seed: 1}    # tpe (default), cmaes, nsga2 or random; startup_trials (default 10)
    pruner: {type: median, startup_trials: 5}   # or none

The objective of a trial is the mean over experiments × seeds of a run's metric: `mae`, the final-
period MAE summed over the joints [rad] (the default), `dtau_c`, the final-period mean |Δτ_c| summed
over the joints [N·m] (the inverse circuit's correction effort), `torque_change`, the final-period mean
|u(k) − u(k−1)| of the applied torque summed over the joints [N·m per tick] (its chatter), or a weighted
sum of them; a list
of objectives makes a multi-objective study (Pareto front; best.yaml from the front's trial with the
lowest first objective). Each (experiment, seed) evaluation is a Dask task (a LocalCluster of N
processes, default the cores, or --scheduler ADDRESS); this process alone talks to the storage (ask
and tell), so SQLite works for one tuner and PostgreSQL (--storage postgresql://…) lets tuners on
several machines share one study. Pruning (median, per MAE period, inside the run; for the objective
mae alone): an evaluation stops as soon as one of its periods ends with a joint-summed MAE above the
median of the same evaluation's value in that period over the complete trials (after
`startup_trials` complete trials and `warmup_steps` periods), and its trial is pruned; a run that
diverges prunes its trial too, recorded with the trial attribute diverged = true. Interrupting
(Ctrl-C) marks the running trials failed; running the same command again continues the study until
it has --trials finished (complete or pruned)
trials. Outputs in DIR: best.yaml (the best setting as a preset for `extends:`), report.md (history,
importances, slices, the held-out check), trials.csv.
"""
from __future__ import annotations

import argparse
import csv
import io
import math
import os
import pathlib
import sys

from . import experiments
from .study import (METRICS, DeferredInterrupt, Parameter, StudyError, StudyFile, add_cluster_arguments, dask_client,
                    final_dtau_c, final_mae, progress_bar, read_fixed, run_command, run_one, say, with_setting,
                    write_text_atomically)
from .sweep import read_distribution

__all__ = ["Tuning", "load_tuning", "tune", "main"]


class Tuning:
    """A tuning file read and checked (StudyError naming file, line and key)."""

    def __init__(self, path):
        self.file = f = StudyFile(path)
        f.check_keys((), {"name", "experiments", "seeds", "repetitions", "held_out", "references",
                          "check_repetitions", "set", "space", "objective", "sampler", "pruner", "trials"})
        self.name = f.get(("name",), str, default=pathlib.Path(f.path).stem)
        self.experiments = f.experiment_files()
        self.held_out = f.experiment_files(("held_out",), required=False)
        self.references = f.experiment_files(("references",), required=False)
        self.check_repetitions = f.get(("check_repetitions",), int, default=None)
        if self.check_repetitions is not None and not 1 <= self.check_repetitions <= 1000:
            f.fail(("check_repetitions",), f"must be in [1, 1000], got {self.check_repetitions}")
        self.fixed = read_fixed(f)
        seeds = f.get(("seeds",), list, default=None)
        reps = f.get(("repetitions",), int, default=None)
        if seeds is not None and reps is not None:
            f.fail(("repetitions",), "give seeds or repetitions, not both")
        if seeds is not None:
            if not seeds or not all(isinstance(s, int) and not isinstance(s, bool) and 0 <= s < 2 ** 64 for s in seeds):
                f.fail(("seeds",), "expected a non-empty list of seeds (integers in [0, 2^64 - 1])")
        elif reps is not None and not 1 <= reps <= 1000:
            f.fail(("repetitions",), f"must be in [1, 1000], got {reps}")
        self.trials = f.get(("trials",), int, default=20)
        space = f.get(("space",), dict, required=True)
        if not space:
            f.fail(("space",), "expected at least one parameter")
        self.space, self.parameters = {}, []
        for name, spec in space.items():
            at = ("space", name)
            d = read_distribution(f, at, spec)
            if d["type"] == "categorical" and not all(
                    c is None or isinstance(c, (bool, int, float, str)) for c in d["choices"]):
                f.fail(at + ("choices",), "choices must be numbers, strings, true/false or null")
            self.space[name] = d
            self.parameters.append(Parameter(name, f.where(at), d.get("scale", False), d.get("keys")))
        self.objectives = self._objectives()
        self.sampler = self._options(("sampler",), {"type": "tpe", "seed": 1, "startup_trials": 10},
                                     {"tpe", "cmaes", "random", "nsga2"})
        if len(self.objectives) > 1 and self.sampler["type"] == "cmaes":
            f.fail(("sampler", "type"), "cmaes optimises one objective; use tpe, nsga2 or random for several")
        self.pruner = self._options(("pruner",), {"type": "median", "startup_trials": 5, "warmup_steps": 0},
                                    {"median", "none"})
        # The bases, and every parameter checked on each at its low bound / first choice and its high
        # bound / last choice, before any run.
        self.bases = {}
        for file, at in self.experiments + self.held_out + self.references:
            try:
                self.bases[file] = experiments.resolve(file)
            except (ValueError, OSError) as e:
                f.fail(at, f"cannot read the experiment: {e}")
        for ends in (0, -1):
            setting = {n: (d["choices"][ends] if d["type"] == "categorical" else d["low" if ends == 0 else "high"])
                       for n, d in self.space.items()}
            for file in self.bases:
                with_setting(self.bases[file], self.parameters, setting, self.fixed)
        self.seeds, self.check_seeds = {}, {}
        for file in self.bases:
            first = experiments.check(with_setting(self.bases[file], [], {}, self.fixed))["seed"]
            self.seeds[file] = list(seeds) if seeds is not None else [(first + i) % 2 ** 64 for i in range(reps or 1)]
            # the check's seeds: fresh ones after the objective's, or the objective's own
            start = max(self.seeds[file]) + 1
            self.check_seeds[file] = ([(start + i) % 2 ** 64 for i in range(self.check_repetitions)]
                                      if self.check_repetitions else self.seeds[file])

    def _objectives(self):
        """[{metric: weight}]: one weighted sum per objective (several: a multi-objective study)."""
        f = self.file
        value = f.get(("objective",), (str, dict, list), default="mae")
        items = value if isinstance(value, list) else [value]
        if not items:
            f.fail(("objective",), "expected at least one objective")
        out = []
        for i, item in enumerate(items):
            at = ("objective", i) if isinstance(value, list) else ("objective",)
            weights = {item: 1.0} if isinstance(item, str) else item
            if not isinstance(weights, dict) or not weights:
                f.fail(at, "an objective is a metric name or a map {metric: weight}")
            for name, w in weights.items():
                if name not in METRICS:
                    f.fail(at + ((name,) if isinstance(item, dict) else ()),
                           f"unknown metric {name!r} (known: {', '.join(METRICS)})")
                if isinstance(w, bool) or not isinstance(w, (int, float)) or not math.isfinite(w) or w <= 0:
                    f.fail(at + (name,), f"a weight must be a number > 0, got {w!r}")
            out.append({k: float(w) for k, w in weights.items()})
        return out

    def objective_values(self, record):
        """The objectives of one run record: Σ_metric weight · metric, per objective."""
        return [sum(w * METRICS[m][0](record) for m, w in obj.items()) for obj in self.objectives]

    def objective_text(self):
        def one(obj):
            return " + ".join(f"{w:g} × {METRICS[m][1]}" if w != 1 else METRICS[m][1] for m, w in obj.items())
        return " and ".join(f"({one(o)})" if len(self.objectives) > 1 else one(o) for o in self.objectives)

    @property
    def prunes(self):
        """The per-period median pruning works on the MAE: only for the single objective mae."""
        return self.pruner["type"] != "none" and self.objectives == [{"mae": 1.0}]

    def _options(self, keys, defaults, types):
        f = self.file
        value = f.get(keys, (str, dict), default={})
        if isinstance(value, str):
            value = {"type": value}
        out = dict(defaults)
        for k, v in value.items():
            if k not in defaults:
                f.fail(keys + (k,), f"unknown key (known: {', '.join(defaults)})")
            out[k] = v
        if out["type"] not in types:
            f.fail(keys + ("type",), f"unknown type {out['type']!r} (known: {', '.join(sorted(types))})")
        for k in out:
            if k != "type" and not (isinstance(out[k], int) and not isinstance(out[k], bool) and out[k] >= 0):
                f.fail(keys + (k,), f"expected an integer >= 0, got {out[k]!r}")
        return out

    def distributions(self):
        """The Optuna distributions of the space."""
        import optuna.distributions as od
        out = {}
        for name, d in self.space.items():
            if d["type"] == "categorical":
                out[name] = od.CategoricalDistribution(d["choices"])
            elif d["type"] == "int":
                out[name] = od.IntDistribution(int(d["low"]), int(d["high"]), log=bool(d.get("log", False)),
                                               step=int(d.get("step", 1)))
            else:
                out[name] = od.FloatDistribution(float(d["low"]), float(d["high"]), log=bool(d.get("log", False)),
                                                 step=float(d["step"]) if "step" in d else None)
        return out

    def evaluations(self, setting, files=None):
        """[(file, seed, document)] of a setting over `files` (default: the objective's experiments)."""
        out = []
        for file in files or [f for f, _ in self.experiments]:
            doc = with_setting(self.bases[file], self.parameters, setting, self.fixed)
            out.extend((file, s, doc) for s in self.seeds[file])
        return out


def load_tuning(path):
    return Tuning(path)


def _sampler(t):
    import optuna
    s = t.sampler
    if s["type"] == "cmaes":
        return optuna.samplers.CmaEsSampler(seed=s["seed"], n_startup_trials=s["startup_trials"])
    if s["type"] == "random":
        return optuna.samplers.RandomSampler(seed=s["seed"])
    if s["type"] == "nsga2":
        return optuna.samplers.NSGAIISampler(seed=s["seed"])
    return optuna.samplers.TPESampler(seed=s["seed"], n_startup_trials=s["startup_trials"])


def _pruner(t):
    # The median pruning runs in the workers (stop_above limits from _limits); Optuna's own pruner
    # would see the intermediate values only after a run.
    import optuna
    return optuna.pruners.NopPruner()


def open_study(t, storage):
    """The Optuna study of `t` in `storage` (created, or loaded to continue). StudyError if the
    storage cannot be reached."""
    import time
    import optuna
    optuna.logging.set_verbosity(optuna.logging.WARNING)
    for attempt in range(5):
        try:
            # SQLite: wait up to 60 s for a lock another process (a second tuner, a reader) holds,
            # instead of failing at once with "database is locked".
            store = (optuna.storages.RDBStorage(storage, engine_kwargs={"connect_args": {"timeout": 60}})
                     if storage.startswith("sqlite:") else storage)
            return optuna.create_study(study_name=t.name, storage=store, load_if_exists=True,
                                       directions=["minimize"] * len(t.objectives), sampler=_sampler(t),
                                       pruner=_pruner(t))
        except Exception as e:  # SQLAlchemy's OperationalError, ArgumentError, ImportError of a driver, …
            text = str(e).strip().splitlines()[0] if str(e).strip() else type(e).__name__
            # Two tuners starting on a new storage at once race to create its tables (or the study):
            # the loser finds them made and tries again.
            if attempt < 4 and ("already exists" in text or "UNIQUE constraint" in text or "duplicate key" in text):
                time.sleep(0.2 * (attempt + 1))
                continue
            raise StudyError(f"cannot open the study storage {_redacted(storage)}: {type(e).__name__}: {text}") from None


def _redacted(url):
    import re
    return re.sub(r"//([^:/@]+):[^@]*@", r"//\1:***@", url)


def _finished(study):
    from optuna.trial import TrialState
    return len(study.get_trials(deepcopy=False, states=(TrialState.COMPLETE, TrialState.PRUNED)))


def tune(t, out, storage=None, trials=None, scheduler=None, workers=None, log=say):
    """Runs trials until the study has `trials` (default: the file's) finished ones; then writes the
    outputs. Returns the study."""
    from dask.distributed import wait
    from optuna.trial import TrialState
    out = pathlib.Path(out)
    out.mkdir(parents=True, exist_ok=True)
    storage = storage or f"sqlite:///{(out / 'study.db').resolve()}"
    target = trials if trials is not None else t.trials
    study = open_study(t, storage)
    distributions = t.distributions()
    log(f"mcnn.tune {t.name}: {_finished(study)} of {target} trials finished in {_redacted(storage)}")
    client, cluster, dashboard = dask_client(scheduler, workers)
    active = {}  # future -> (trial, index)
    slots = {}   # trial number -> {"trial", "n", "results": {index: record}, "futures", "reported"}
    # Ctrl-C lands only while waiting for results: between asking for a trial and recording it in
    # `slots`, or while a trial is told, it would leave the trial RUNNING in the storage for ever.
    interrupts = DeferredInterrupt().install()
    try:
        n_workers = max(1, len(client.scheduler_info().get("workers", {})))
        log(f"Dask: {n_workers} worker(s) at {client.scheduler.address}"
            + (f"; dashboard {dashboard}" if dashboard else "; no dashboard (it needs bokeh)"))
        first = t.evaluations({n: _low(d) for n, d in t.space.items()})
        per_trial = len(first)
        periods = [experiments.check(doc)["periods"] for _, _, doc in first]
        # enough trials in flight to fill the workers, and one more to cover the wait for a trial's last
        # evaluation (with one worker, exactly one: then the trials run in a fixed order)
        parallel = max(1, math.ceil(n_workers / per_trial)) + (1 if n_workers > 1 else 0)
        bar = progress_bar(target, _finished(study), "trial")
        while True:
            while len(slots) < parallel and _finished(study) + len(slots) < target:
                with interrupts.held():
                    _start_trial(t, study, client, distributions, periods, slots, active)
            if not slots:
                break
            done, _ = wait(list(active), return_when="FIRST_COMPLETED")
            with interrupts.held():
                for fut in done:
                    if fut not in active:  # cancelled with its trial, pruned by a sibling evaluation
                        continue
                    number, i = active.pop(fut)
                    slot = slots.get(number)
                    if slot is None or fut.cancelled():
                        continue
                    try:
                        slot["results"][i] = fut.result()
                    except Exception as e:
                        log(f"trial {number}: an evaluation failed: {type(e).__name__}: {e}")
                        _close(study, slots.pop(number), TrialState.FAIL, active)
                        continue
                    _advance(study, slots, number, active, log)
                bar.update(_finished(study) - bar.n)
        bar.close()
    except KeyboardInterrupt:
        with interrupts.held():  # a second Ctrl-C does not cut the marking short
            for number in list(slots):
                try:
                    _close(study, slots.pop(number), TrialState.FAIL, active)
                except Exception as e:  # the storage is unreachable: the trial stays RUNNING in it
                    log(f"mcnn.tune: could not mark trial {number} failed: {type(e).__name__}: {e}")
            log("mcnn.tune: interrupted; the running trials are marked failed, a re-run continues the study")
        raise
    finally:
        interrupts.restore()
        for fut in list(active):
            fut.cancel()
    try:
        write_outputs(t, study, out, client, log)
    finally:
        client.close()
        if cluster is not None:
            cluster.close()
    return study


def _start_trial(t, study, client, distributions, periods, slots, active):
    """Asks the study for a trial, submits its evaluations to the cluster and records it in `slots`
    (its futures in `active`)."""
    trial = study.ask(distributions)
    evals = t.evaluations(trial.params)
    slot = {"trial": trial, "n": len(evals), "results": {}, "futures": [], "objectives": t.objective_values,
            "count": len(t.objectives)}
    slots[trial.number] = slot  # recorded first: if anything below fails, the trial is still closed
    trial.set_user_attr("evaluations", [[os.path.relpath(f, t.file.dir), s] for f, s, _ in evals])
    for i, (_, seed, doc) in enumerate(evals):
        limits = _limits(t, study, i, periods[i])
        fut = client.submit(run_one, doc, seed, limits, pure=False)
        active[fut] = (trial.number, i)
        slot["futures"].append(fut)


def _low(d):
    return d["choices"][0] if d["type"] == "categorical" else d["low"]


def _close(study, slot, state, active, value=None):
    for fut in slot["futures"]:
        if fut in active:
            active.pop(fut)
            fut.cancel()
    study.tell(slot["trial"], value if state.name == "COMPLETE" else None, state=state)


def _period_sums(record):
    """Σ_joints MAE per period of a run record (None where the run did not reach the period)."""
    mae = record.get("mae") or []
    out = []
    for p in range(len(record.get("periods", []))):
        values = [row[p] for row in mae]
        out.append(None if any(v is None for v in values) else float(sum(values)))
    return out


def _limits(t, study, index, periods):
    """The median pruner's limits for evaluation `index`: per period, the median over the complete
    trials of the same evaluation's Σ_joints MAE in that period (∞ before `warmup_steps` periods, or
    with fewer than `startup_trials` complete trials, or without pruning)."""
    from optuna.trial import TrialState
    if not t.prunes:
        return None
    curves = [tr.user_attrs["period_mae"][index] for tr in study.get_trials(deepcopy=False, states=(TrialState.COMPLETE,))
              if "period_mae" in tr.user_attrs and index < len(tr.user_attrs["period_mae"])]
    if len(curves) < max(1, t.pruner["startup_trials"]):
        return None
    limits = []
    for p in range(periods):
        values = sorted(c[p] for c in curves if p < len(c) and c[p] is not None and math.isfinite(c[p]))
        if p < t.pruner["warmup_steps"] or not values:
            limits.append(math.inf)
        else:
            n = len(values)
            limits.append(values[n // 2] if n % 2 else 0.5 * (values[n // 2 - 1] + values[n // 2]))
    return limits


def _advance(study, slots, number, active, log):
    """Takes the finished evaluations of trial `number`: a diverged or stopped run prunes the trial,
    all evaluations done complete it (with Σ_joints MAE per period, averaged over the evaluations, as
    its intermediate values)."""
    from optuna.trial import TrialState
    slot = slots[number]
    trial = slot["trial"]
    for record in slot["results"].values():
        if record["diverged"] or record.get("stopped_early") or not all(
                math.isfinite(v) for v in slot["objectives"](record)):
            diverged = bool(record["diverged"]) or not record.get("stopped_early")
            trial.set_user_attr("diverged", diverged)
            trial.set_user_attr("pruned_because", record.get("message", ""))
            if slot["count"] == 1:
                _report_periods(trial, [_period_sums(r) for r in slot["results"].values()])
            if diverged:
                log(f"trial {number}: diverged ({record.get('message', '')}); pruned")
            _close(study, slots.pop(number), TrialState.PRUNED, active)
            return
    if len(slot["results"]) == slot["n"]:
        curves = [_period_sums(slot["results"][j]) for j in range(slot["n"])]
        values = [slot["objectives"](slot["results"][j]) for j in range(slot["n"])]
        means = [sum(v[k] for v in values) / len(values) for k in range(len(values[0]))]
        trial.set_user_attr("diverged", False)
        trial.set_user_attr("final_mae", [final_mae(slot["results"][j]) for j in range(slot["n"])])
        trial.set_user_attr("final_dtau_c", [final_dtau_c(slot["results"][j]) for j in range(slot["n"])])
        trial.set_user_attr("period_mae", curves)
        if len(means) == 1:
            _report_periods(trial, curves)
        _close(study, slots.pop(number), TrialState.COMPLETE, active, means[0] if len(means) == 1 else means)


def _report_periods(trial, curves):
    """Intermediate values: per period, the mean over the evaluations that reached it."""
    periods = max((len(c) for c in curves), default=0)
    for p in range(periods):
        values = [c[p] for c in curves if p < len(c) and c[p] is not None]
        if values:
            trial.report(sum(values) / len(values), step=p)


def preset_of(t, setting):
    """The best setting as an experiment preset (nested keys for `extends:`): for each parameter,
    the whole value of its key (after its indices or scale are applied) in the first experiment."""
    doc = with_setting(t.bases[t.experiments[0][0]], t.parameters, setting, t.fixed)
    preset = {}
    for p in t.parameters:
        for tokens in p.paths:
            keys = [k for k in tokens if not isinstance(k, int)]
            value, node = doc, preset
            for k in keys:
                value = value[k]
            for k in keys[:-1]:
                node = node.setdefault(k, {})
            node[keys[-1]] = value
    return preset


def _evaluate(t, client, setting, files):
    """{file: {metric: (mean, 95 % CI, diverged)}} over the check seeds of `setting` (None: the
    experiments as they are), for every metric of METRICS."""
    from ._study_plots import mean_ci
    params = t.parameters if setting is not None else []
    jobs = []
    for file in files:
        doc = with_setting(t.bases[file], params, setting or {}, t.fixed)
        for s in t.check_seeds[file]:
            jobs.append((file, client.submit(run_one, doc, s, pure=False)))
    records = {}
    for file, fut in jobs:
        records.setdefault(file, []).append(fut.result())
    out = {}
    for f, rs in records.items():
        out[f] = {}
        for name, (metric, _) in METRICS.items():
            v = [metric(r) for r in rs]
            out[f][name] = (*mean_ci(v)[:2], sum(not math.isfinite(x) for x in v))
    return out


def _values_text(values):
    return ", ".join(f"{v:.6g}" for v in values)


def write_outputs(t, study, out, client, log):
    """best.yaml, trials.csv and report.md (with the held-out check) of the study so far."""
    import yaml
    from optuna.trial import TrialState
    from . import _study_plots as plots
    trials = study.get_trials(deepcopy=False)
    complete = [tr for tr in trials if tr.state == TrialState.COMPLETE]
    K = len(t.objectives)
    buf = io.StringIO()
    w = csv.writer(buf, lineterminator="\n")
    names = list(t.space)
    w.writerow(["number", "state", *(["value"] if K == 1 else [f"value_{k}" for k in range(K)]), "diverged", *names])
    for tr in trials:
        values = tr.values if tr.values is not None else [None] * K
        w.writerow([tr.number, tr.state.name, *["" if v is None else repr(v) for v in values],
                    int(bool(tr.user_attrs.get("diverged", False))), *[tr.params.get(n, "") for n in names]])
    write_text_atomically(out / "trials.csv", buf.getvalue())
    lines = [f"# Tuning {t.name}", "",
             f"Study `{t.name}`: {len(trials)} trials ({len(complete)} complete, "
             f"{sum(tr.state == TrialState.PRUNED for tr in trials)} pruned, of which "
             f"{sum(bool(tr.user_attrs.get('diverged')) for tr in trials)} diverged; "
             f"{sum(tr.state == TrialState.FAIL for tr in trials)} failed). "
             f"{'Objective' if K == 1 else f'{K} objectives (Pareto)'}: mean over "
             f"{', '.join(os.path.relpath(f, t.file.dir) for f, _ in t.experiments)} × seeds of "
             f"{t.objective_text()}; sampler {t.sampler['type']}, pruning "
             f"{'median per period' if t.prunes else 'off'}.", ""]
    if not complete:
        lines.append("No complete trial yet.")
        write_text_atomically(out / "report.md", "\n".join(lines) + "\n")
        return
    # the best trial: the one of the Pareto front with the lowest first objective
    best = study.best_trial if K == 1 else min(study.best_trials, key=lambda tr: tr.values[0])
    preset = preset_of(t, best.params)
    header = (f"# Best setting of the mcnn.tune study {t.name} (trial {best.number}, objective "
              f"{_values_text(best.values)})\n"
              f"# from {t.file.path}; use it with extends: [EXPERIMENT.yaml, best.yaml]\n")
    write_text_atomically(out / "best.yaml", header + yaml.safe_dump(preset, sort_keys=False, default_flow_style=None))
    figures = out / "figures"
    first = [tr.values[0] if tr.state == TrialState.COMPLETE else
             (tr.intermediate_values[max(tr.intermediate_values)] if tr.intermediate_values else None)
             for tr in trials]
    plots.history(first, [tr.state.name for tr in trials], figures / "history.png",
                  f"study {t.name}" + ("" if K == 1 else " (first objective)"))
    lines += ["![optimisation history](figures/history.png)", ""]
    if len(complete) >= 2:
        try:
            import optuna
            imp = optuna.importance.get_param_importances(study, target=None if K == 1 else lambda tr: tr.values[0])
            plots.bars(list(imp), list(imp.values()), figures / "importances.png", "importance (fANOVA)")
            lines += ["![parameter importances](figures/importances.png)", ""]
        except Exception as e:  # too few distinct trials, or scikit-learn missing
            lines += [f"(No parameter importances: {type(e).__name__}: {e})", ""]
    plots.slices([tr.params for tr in complete], [tr.values[0] for tr in complete], figures / "slices.png",
                 [n for n, d in t.space.items() if d.get("log")])
    lines += ["![slices](figures/slices.png)", ""]
    if K > 1:
        front = sorted(study.best_trials, key=lambda tr: tr.values[0])
        lines += ["## Pareto front", "", "| trial | objectives | setting |", "|---|---|---|"]
        lines += [f"| {tr.number} | {_values_text(tr.values)} | "
                  + ", ".join(f"`{k}` = {v:.4g}" if isinstance(v, float) else f"`{k}` = {v}" for k, v in tr.params.items())
                  + " |" for tr in front]
        if K == 2:
            plots.pareto([tr.values for tr in complete], [tr.values for tr in front], figures / "pareto.png",
                         [t.objective_text().split(" and ")[k].strip("()") for k in range(2)])
            lines += ["", "![Pareto front](figures/pareto.png)"]
        lines.append("")
    lines += ["## Best setting", "", f"Trial {best.number}: objective **{_values_text(best.values)}**"
              + ("" if K == 1 else " (of the Pareto front, the lowest first objective)") + ".", "",
              "| parameter | value |", "|---|---|"]
    lines += [f"| `{k}` | {v:.6g} |" if isinstance(v, float) else f"| `{k}` | {v} |" for k, v in best.params.items()]
    lines += ["", "As a preset (`best.yaml`):", "", "```yaml",
              yaml.safe_dump(preset, sort_keys=False, default_flow_style=None).rstrip(), "```", ""]
    files = [f for f, _ in t.experiments] + [f for f, _ in t.held_out]
    base = _evaluate(t, client, None, files + [f for f, _ in t.references])
    tuned = _evaluate(t, client, best.params, files)
    shown = ["mae"] + [m for m in METRICS if m != "mae" and any(m in o for o in t.objectives)]
    for metric in shown:
        label = METRICS[metric][1]
        lines += [f"## Check on the objective's and the held-out experiments: {label}", "",
                  f"Mean ± 95 % CI over {_seed_text(t)}: each experiment as it is (base) and with the best setting.",
                  "", "| experiment | in the objective | base | best | change |", "|---|---|---|---|---|"]
        for f in files:
            (bm, bci, bd), (tm, tci, td) = base[f][metric], tuned[f][metric]
            change = (tm / bm - 1) * 100 if math.isfinite(bm) and bm > 0 else float("nan")
            lines.append(f"| {os.path.relpath(f, t.file.dir)} | "
                         f"{'yes' if any(f == g for g, _ in t.experiments) else 'no'} "
                         f"| {bm:.5g} ± {bci:.2g}{_div(bd)} | {tm:.5g} ± {tci:.2g}{_div(td)} | {change:+.1f} % |")
        if t.references:
            lines += ["", "References (run as they are, on the same seeds):", "", f"| experiment | {label} |",
                      "|---|---|"]
            for f, _ in t.references:
                m, ci, d = base[f][metric]
                lines.append(f"| {os.path.relpath(f, t.file.dir)} | {m:.5g} ± {ci:.2g}{_div(d)} |")
        lines.append("")
    write_text_atomically(out / "report.md", "\n".join(lines))
    log(f"best: trial {best.number}, objective {_values_text(best.values)}; wrote {out / 'best.yaml'}, "
        f"{out / 'report.md'}")


def _div(n):
    return f" ({n} diverged)" if n else ""


def _seed_text(t):
    n = len(next(iter(t.check_seeds.values())))
    fresh = "fresh seeds, not those of the objective" if t.check_repetitions else "the objective's seeds"
    return f"{n} {fresh}"


def main(argv=None):
    ap = argparse.ArgumentParser(prog="python3 -m mcnn.tune", description=__doc__.split("\n\n")[0])
    ap.add_argument("tuning", help="the tuning file (YAML)")
    ap.add_argument("--out", required=True, help="output folder (holds the default SQLite study)")
    ap.add_argument("--storage", help="Optuna storage URL (default sqlite:///OUT/study.db), e.g. postgresql://…")
    ap.add_argument("--trials", type=int, help="finished trials the study should have (default: the file's)")
    add_cluster_arguments(ap)
    args = ap.parse_args(argv)
    if args.trials is not None and args.trials < 1:
        ap.error(f"--trials must be >= 1 (got {args.trials})")
    def run():
        tune(load_tuning(args.tuning), args.out, args.storage, args.trials, args.scheduler, args.workers)
    return run_command("mcnn.tune", run)

if __name__ == "__main__":
    sys.exit(main())
