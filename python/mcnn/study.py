"""Parameter studies: what `python3 -m mcnn.sweep` and `python3 -m mcnn.tune` share.

- Study files (YAML) read with the line of every key, so that errors name file, line and key
  (`StudyError`, a ValueError).
- Dotted parameters: any key of an experiment document by its dotted name, with indices where a
  value is a list, e.g. ``controller.inverse.plasticity.io_dcn.mtp`` or
  ``controller.forward.range_io[1][0][1]``. Under ``controller.inverse`` / ``controller.forward`` an
  index addresses the circuit's fully resolved value, with the shape of the matching attribute of
  `mcnn.cerebellum.CircuitParameters` (plasticity fields N × C, range_io N × C × 2, output_gain N, …),
  whatever short form the file uses; elsewhere a list of the file is indexed as it is, and a single
  number is first repeated once per joint. ``scale: true`` multiplies the value (all of it, or the
  indexed part) instead of replacing it; ``keys: [...]`` makes a named parameter set one value on
  several keys.
- One run = one experiment document with its parameters applied and one seed, run as one
  repetition of `mcnn run` (seed s here is repetition s − seed of `mcnn run` on the same file: the
  same numbers). Runs are keyed by a hash of the resolved document and the seed.
"""
from __future__ import annotations

import contextlib
import copy
import hashlib
import json
import math
import os
import pathlib
import re
import tempfile

from . import experiments

__all__ = ["StudyError", "StudyFile", "Parameter", "parse_path", "apply_setting", "run_key", "run_one",
           "write_json_atomically", "write_text_atomically", "final_mae", "final_dtau_c", "final_torque_change",
           "METRICS", "run_command", "dask_client", "progress_bar", "DeferredInterrupt", "add_cluster_arguments", "say"]


class StudyError(ValueError):
    """A study file that cannot be used: the message names file, line and key."""


# --------------------------------------------------------------------------------------------------
# Study files with line numbers
# --------------------------------------------------------------------------------------------------

class StudyFile:
    """A YAML study file as plain Python values, with the line of every key (1-based).

    `data` is the document; `line(*keys)` the line of the key path (the nearest enclosing key known);
    `fail(keys, problem)` raises StudyError naming file, line and the dotted key path.
    """

    def __init__(self, path):
        import yaml  # PyYAML (Debian python3-yaml): the node tree keeps the lines
        self.path = os.fspath(path)
        self.dir = pathlib.Path(self.path).resolve().parent
        self._lines = {}
        try:
            with open(self.path, encoding="utf-8") as f:
                text = f.read()
        except OSError as e:
            raise StudyError(f"{self.path}: cannot read the study file: {e.strerror}") from None
        except UnicodeDecodeError:
            raise StudyError(f"{self.path}: not a UTF-8 text file") from None
        try:
            nodes = list(yaml.compose_all(text, Loader=yaml.SafeLoader))
        except yaml.YAMLError as e:
            mark = getattr(e, "problem_mark", None)
            where = f"{self.path}:{mark.line + 1}" if mark else self.path
            raise StudyError(f"{where}: YAML syntax error: {getattr(e, 'problem', e)}") from None
        if len(nodes) != 1 or nodes[0] is None:
            raise StudyError(f"{self.path}: expected one YAML document (found {len(nodes)})")
        self.data = self._value(nodes[0], ())
        if not isinstance(self.data, dict):
            self.fail((), "a study file must be a map of keys")

    def _value(self, node, keys):
        import yaml
        if isinstance(node, yaml.MappingNode):
            out = {}
            for k, v in node.value:
                if not isinstance(k, yaml.ScalarNode):
                    raise StudyError(f"{self.path}:{k.start_mark.line + 1}: a key must be a name")
                key = k.value
                if key in out:
                    self._lines[keys + (key,)] = k.start_mark.line + 1
                    self.fail(keys + (key,), "key given twice")
                self._lines[keys + (key,)] = k.start_mark.line + 1
                out[key] = self._value(v, keys + (key,))
            return out
        if isinstance(node, yaml.SequenceNode):
            out = []
            for i, v in enumerate(node.value):
                self._lines[keys + (i,)] = v.start_mark.line + 1
                out.append(self._value(v, keys + (i,)))
            return out
        loader = yaml.SafeLoader("")
        try:
            return loader.construct_object(node)
        finally:
            loader.dispose()

    def line(self, keys):
        keys = tuple(keys)
        while keys and keys not in self._lines:
            keys = keys[:-1]
        return self._lines.get(keys, 1)

    def where(self, keys):
        name = ".".join(str(k) if not isinstance(k, int) else f"[{k}]" for k in keys).replace(".[", "[")
        return f"{self.path}:{self.line(keys)}: {name}" if name else f"{self.path}:{self.line(keys)}"

    def fail(self, keys, problem):
        raise StudyError(f"{self.where(keys)}: {problem}")

    def get(self, keys, kind, default=None, required=False):
        """The value at `keys` checked to be of `kind` (a type or tuple of types); `default` if absent."""
        node = self.data
        for k in keys:
            present = (isinstance(node, dict) and k in node) or (isinstance(node, list) and isinstance(k, int)
                                                                  and 0 <= k < len(node))
            if not present:
                if required:
                    self.fail(keys, "missing required key")
                return default
            node = node[k]
        if kind is float and isinstance(node, int) and not isinstance(node, bool):
            node = float(node)
        if not isinstance(node, kind) or (kind in (int, float) and isinstance(node, bool)):
            self.fail(keys, f"expected {_kind_name(kind)}, got {node!r}")
        return node

    def check_keys(self, keys, allowed):
        node = self.get(keys, dict, default={})
        for k in node:
            if k not in allowed:
                self.fail(tuple(keys) + (k,), f"unknown key (known: {', '.join(sorted(allowed))})")

    def experiment_files(self, keys=("experiments",), required=True):
        """A file name or a list of them, relative to the study file: the resolved paths."""
        value = self.get(keys, (str, list), default=[], required=required)
        names = [value] if isinstance(value, str) else value
        if required and not names:
            self.fail(keys, "expected at least one experiment file")
        out = []
        for i, name in enumerate(names):
            at = tuple(keys) + ((i,) if isinstance(value, list) else ())
            if not isinstance(name, str):
                self.fail(at, f"expected a file name, got {name!r}")
            p = pathlib.Path(name)
            p = p if p.is_absolute() else self.dir / p
            if not p.is_file():
                self.fail(at, f"file not found: {p}")
            out.append((str(p), at))
        return out


def _kind_name(kind):
    names = {dict: "a map", list: "a list", str: "a string", int: "an integer", float: "a number", bool: "true or false"}
    if isinstance(kind, tuple):
        return " or ".join(names.get(k, k.__name__) for k in kind)
    return names.get(kind, kind.__name__)


# --------------------------------------------------------------------------------------------------
# Dotted parameters
# --------------------------------------------------------------------------------------------------

_TOKEN = re.compile(r"([A-Za-z_][A-Za-z0-9_]*)|\[(\d+)\]|(\.)")


def parse_path(name):
    """'a.b[1][0].c' -> ['a', 'b', 1, 0, 'c']; ValueError for anything else."""
    if not isinstance(name, str) or not name:
        raise ValueError("a parameter name must be a non-empty dotted name")
    tokens, pos, expect_key = [], 0, True
    while pos < len(name):
        m = _TOKEN.match(name, pos)
        if not m:
            raise ValueError(f"cannot read the parameter name {name!r} at character {pos + 1}")
        key, index, dot = m.groups()
        if key is not None:
            if not expect_key:
                raise ValueError(f"parameter name {name!r}: expected '.' or '[' before {key!r}")
            tokens.append(key)
            expect_key = False
        elif index is not None:
            if not tokens:
                raise ValueError(f"parameter name {name!r} starts with an index")
            tokens.append(int(index))
        else:
            if expect_key:
                raise ValueError(f"parameter name {name!r}: '.' where a key is expected")
            expect_key = True
        pos = m.end()
    if expect_key:
        raise ValueError(f"parameter name {name!r} ends with '.'")
    return tokens


_CIRCUIT_VALUES = {}  # (what the value depends on) -> value: building a controller costs milliseconds


def _circuit_value(doc, circuit, keys):
    """The fully resolved value of controller.<circuit>.<keys> as nested lists (numbers). It depends
    on the controller section, the plant (the joints) and dt only, which key the cache."""
    from . import control
    memo = json.dumps([circuit, keys, doc.get("controller"), doc.get("plant"), doc.get("dt")], sort_keys=True,
                      default=str)
    if memo in _CIRCUIT_VALUES:
        return copy.deepcopy(_CIRCUIT_VALUES[memo])
    if len(_CIRCUIT_VALUES) > 4096:
        _CIRCUIT_VALUES.clear()
    _CIRCUIT_VALUES[memo] = _resolved_circuit_value(control, doc, circuit, keys)
    return copy.deepcopy(_CIRCUIT_VALUES[memo])


def _resolved_circuit_value(control, doc, circuit, keys):
    dt = doc.get("dt", 0.02)
    circ = control.circuit_parameters(doc.get("controller", {}), _joints(doc), dt)[circuit]
    if circ is None:
        raise ValueError(f"the experiment has no {circuit} circuit "
                         f"(architecture {doc.get('controller', {}).get('architecture')})")
    value = circ
    for k in keys:
        if not hasattr(value, k):
            raise ValueError(f"controller.{circuit} has no setting {'.'.join(keys)!r}")
        value = getattr(value, k)
    return value.tolist() if hasattr(value, "tolist") else value  # _circuit_value hands out copies


_JOINTS = {}  # the plant section -> its joint count (reading a MuJoCo model costs milliseconds)


def _joints(doc):
    memo = json.dumps(doc.get("plant"), sort_keys=True, default=str)
    if memo not in _JOINTS:
        if len(_JOINTS) > 256:
            _JOINTS.clear()
        _JOINTS[memo] = experiments.check(doc)["joints"]
    return _JOINTS[memo]


def apply_setting(doc, tokens, value, scale=False):
    """Sets (or with `scale`, multiplies) the parameter `tokens` (parse_path) of the experiment
    document `doc` in place. Raises ValueError naming the problem."""
    first_index = next((i for i, t in enumerate(tokens) if isinstance(t, int)), len(tokens))
    keys, indices = tokens[:first_index], tokens[first_index:]
    if any(not isinstance(t, int) for t in indices):
        raise ValueError("keys after an index are not supported: index the innermost list")
    parent = doc
    for k in keys[:-1]:
        nxt = parent.get(k)
        if nxt is None:
            nxt = parent[k] = {}
        if not isinstance(nxt, dict):
            raise ValueError(f"{k!r} holds {nxt!r}, not a map of keys")
        parent = nxt
    last = keys[-1]
    in_circuit = len(keys) >= 3 and keys[0] == "controller" and keys[1] in ("inverse", "forward")
    if indices or (scale and last not in parent):
        if in_circuit:
            parent[last] = _circuit_value(doc, keys[1], keys[2:])
        elif last not in parent:
            raise ValueError(f"{'.'.join(keys)} is not in the experiment: give it there as a list to index it")
        elif isinstance(parent[last], (int, float)) and not isinstance(parent[last], bool) and indices:
            parent[last] = [parent[last]] * _joints(doc)
    if not indices:
        parent[last] = _scaled(parent[last], value) if scale else value
        return
    node = parent[last]
    for depth, i in enumerate(indices[:-1]):
        if not isinstance(node, list) or i >= len(node):
            raise ValueError(f"index [{i}] is outside {'.'.join(keys)}{''.join(f'[{j}]' for j in indices[:depth])}"
                             f" (a list of {len(node) if isinstance(node, list) else 'no'} entries)")
        node = node[i]
    i = indices[-1]
    if not isinstance(node, list) or i >= len(node):
        raise ValueError(f"index [{i}] is outside {'.'.join(keys)}{''.join(f'[{j}]' for j in indices[:-1])}"
                         f" (a list of {len(node) if isinstance(node, list) else 'no'} entries)")
    node[i] = _scaled(node[i], value) if scale else value


def _scaled(current, factor):
    if isinstance(current, list):
        return [_scaled(c, factor) for c in current]
    if isinstance(current, bool) or not isinstance(current, (int, float)):
        raise ValueError(f"scale: the value {current!r} is not a number")
    return current * factor


class Parameter:
    """One study parameter: its name, the dotted keys it sets (its name, or the `keys` it lists: one
    value for all of them, e.g. a rule's LTP and LTD in both circuits), whether it scales, and where
    it was given."""

    def __init__(self, name, where, scale=False, keys=None):
        self.name = name
        self.where = where  # "FILE:LINE: key" for messages
        self.scale = bool(scale)
        self.keys = list(keys) if keys else [name]
        self.paths = []
        for key in self.keys:
            try:
                self.paths.append(parse_path(key))
            except ValueError as e:
                raise StudyError(f"{where}: {e}") from None

    @property
    def tokens(self):
        """The path of the first key."""
        return self.paths[0]

    def apply(self, doc, value):
        for key, tokens in zip(self.keys, self.paths):
            try:
                apply_setting(doc, tokens, value, self.scale)
            except ValueError as e:
                label = repr(key) if key == self.name else f"{self.name!r} (key {key!r})"
                raise StudyError(f"{self.where}: parameter {label}: {e}") from None


def with_setting(base, parameters, setting, fixed=()):
    """A copy of the experiment document `base` with `fixed` [(Parameter, value)] then `setting`
    {name: value} applied; checked (StudyError naming the parameters' places if the result is not a
    valid experiment)."""
    doc = copy.deepcopy(base)
    for p, v in fixed:
        p.apply(doc, v)
    for p in parameters:
        if p.name in setting:
            p.apply(doc, setting[p.name])
    try:
        experiments.check(doc)
    except ValueError as e:
        names = ", ".join(f"{p.name} = {setting[p.name]!r} ({p.where})" for p in parameters if p.name in setting)
        fixed_names = ", ".join(f"{p.name} ({p.where})" for p, _ in fixed)
        given = "; ".join(x for x in (names, fixed_names and "fixed: " + fixed_names) if x)
        raise StudyError(f"{given or 'the experiment'}: not a valid experiment: {e}") from None
    return doc


def read_fixed(study, keys=("set",)):
    """The `set:` map of a study file: [(Parameter, value)] applied to every run."""
    out = []
    for name, value in study.get(keys, dict, default={}).items():
        out.append((Parameter(name, study.where(tuple(keys) + (name,))), value))
    return out


# --------------------------------------------------------------------------------------------------
# Runs
# --------------------------------------------------------------------------------------------------

def run_key(doc, seed):
    """The key of a run: the first 20 hex digits of SHA-256 of its canonical document and seed."""
    text = json.dumps({"experiment": doc, "seed": int(seed)}, sort_keys=True, separators=(",", ":"), allow_nan=False)
    return hashlib.sha256(text.encode()).hexdigest()[:20]


def final_period(values):
    """The last column of a [joint, period] array as a list (None for NaN); [] without periods."""
    return [None if math.isnan(v) else float(v) for v in values[:, -1].tolist()] if values.shape[1] else []


def run_one(doc, seed, stop_above=None):
    """Runs `doc` once with `seed` (one repetition, one thread; the GIL is released) and returns a
    JSON-ready record: per-joint MAE per period, the final-period MAE, divergence and timing.
    `stop_above` (per period, optional): stop early when a period's joint-summed MAE exceeds it."""
    s = experiments.run_experiment(doc, reps=1, seed=int(seed), jobs=1, stop_above=stop_above)
    rep = s["repetitions"][0] if s.get("repetitions") else {}
    mae = s["mae_per_repetition"][0]  # [joint, period]
    periods = [float(p) for p in s["periods"]]
    return {
        "name": s["name"],
        "seed": int(seed),
        "completed": bool(rep.get("completed", False)),
        "diverged": bool(rep.get("diverged", False)),
        "stopped_early": bool(rep.get("stopped_early", False)),
        "message": rep.get("message", ""),
        "periods": periods,
        "mae": [[None if math.isnan(v) else float(v) for v in row] for row in mae.tolist()],
        "final_mae": final_period(mae),
        "final_dtau_c": final_period(s["dtau_c_per_repetition"][0]),
        "final_torque_change": final_period(s["torque_change_per_repetition"][0]),
        "wall_s": float(rep.get("wall_s", s.get("wall_s", 0.0))),
        "receptive_fields": s.get("receptive_fields"),
    }


def _final_sum(record, key):
    """Σ_joints of the record's per-joint list `key`; inf if the run diverged, stopped early or has no value."""
    values = record.get(key) or []
    if record.get("diverged") or record.get("stopped_early") or not values or any(v is None for v in values):
        return math.inf
    return float(sum(values))


def final_mae(record):
    """Σ_joints final-period MAE of a run record [rad]; inf if it diverged or has no value."""
    return _final_sum(record, "final_mae")


def final_dtau_c(record):
    """Σ_joints mean |Δτ_c| of the final period of a run record [N·m] (the inverse circuit's
    correction effort); inf if the run diverged, stopped early or has no value."""
    return _final_sum(record, "final_dtau_c")


def final_torque_change(record):
    """Σ_joints mean |u(k) − u(k−1)| of the final period of a run record [N·m per tick] (how much the torque
    the motors apply chatters, summary.json's torque_change); inf if the run diverged, stopped early or has
    no value."""
    return _final_sum(record, "final_torque_change")


METRICS = {"mae": (final_mae, "Σ final-period MAE [rad]"),
           "dtau_c": (final_dtau_c, "Σ final-period mean |Δτ_c| [N·m]"),
           "torque_change": (final_torque_change, "Σ final-period mean |Δu| per tick [N·m]")}


def write_json_atomically(path, value):
    """Writes `value` as JSON (sorted keys, no NaN) to `path` atomically (write_text_atomically)."""
    write_text_atomically(path, json.dumps(value, indent=1, sort_keys=True, allow_nan=False) + "\n")


def write_text_atomically(path, text):
    """Writes `text` to `path` through a temporary file in the same folder, flushed to disk, and a
    rename: readers see the old file or the new one, never a part."""
    path = pathlib.Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    fd, tmp = tempfile.mkstemp(prefix=path.name + ".", suffix=".tmp", dir=path.parent)
    try:
        with os.fdopen(fd, "w", encoding="utf-8") as f:
            f.write(text)
            f.flush()
            os.fsync(f.fileno())
        os.replace(tmp, path)
    except BaseException:
        try:
            os.unlink(tmp)
        except OSError:
            pass
        raise


def say(message):
    """The study commands' log: one line on stdout, flushed (a log file shows it at once)."""
    print(message, flush=True)


def add_cluster_arguments(parser):
    """--scheduler ADDRESS and --workers N (≥ 1) of a study command."""
    def workers(text):
        import argparse
        try:
            n = int(text)
        except ValueError:
            raise argparse.ArgumentTypeError(f"expected a number of processes, got {text!r}") from None
        if n < 1:
            raise argparse.ArgumentTypeError(f"must be >= 1 (got {n})")
        return n
    parser.add_argument("--scheduler", help="address of a running Dask scheduler, e.g. tcp://host:8786")
    parser.add_argument("--workers", type=workers, help="processes of the local Dask cluster (default: the cores)")


def run_command(name, run):
    """The body of a study command's main(): runs `run()`; a StudyError is one line on stderr and
    exit status 2, Ctrl-C exit status 130. Returns the exit status (run's own, or 0)."""
    import sys
    import time
    t0 = time.monotonic()
    try:
        status = run() or 0
    except StudyError as e:
        print(f"{name}: error: {e}", file=sys.stderr)
        return 2
    except KeyboardInterrupt:
        print(f"{name}: interrupted; what finished is kept, running the command again continues", file=sys.stderr)
        return 130
    print(f"{name}: {time.monotonic() - t0:.1f} s", file=sys.stderr)
    return status


class DeferredInterrupt:
    """Ctrl-C (SIGINT) held back while the study's books are being written.

    Inside ``with guard.held():`` a SIGINT only sets a flag; KeyboardInterrupt is raised when the
    outermost held block ends, so that a trial is never asked for without being recorded, nor told
    half-way. Outside held blocks SIGINT raises KeyboardInterrupt at once, as by default. `install()`
    and `restore()` set and undo the handler (a no-op outside the main thread, where Python cannot
    install signal handlers)."""

    def __init__(self):
        self._depth = 0
        self._pending = False
        self._previous = None

    def install(self):
        import signal
        import threading
        if threading.current_thread() is threading.main_thread():
            self._previous = signal.signal(signal.SIGINT, self._handle)
        return self

    def restore(self):
        import signal
        if self._previous is not None:
            signal.signal(signal.SIGINT, self._previous)
            self._previous = None

    def _handle(self, signum, frame):
        if self._depth:
            self._pending = True
        else:
            raise KeyboardInterrupt

    @contextlib.contextmanager
    def held(self):
        """A block inside which SIGINT is deferred to the end of the outermost such block."""
        self._depth += 1
        try:
            yield
        finally:
            self._depth -= 1
            if not self._depth and self._pending:
                self._pending = False
                raise KeyboardInterrupt


def progress_bar(total, initial, unit):
    """A progress bar on stderr (tqdm, or one line per step without it) with update(k), n, close()."""
    import sys
    try:
        from tqdm import tqdm
        return tqdm(total=total, initial=initial, unit=unit, file=sys.stderr, dynamic_ncols=True)
    except ImportError:
        class Lines:
            def __init__(self):
                self.n = initial

            def update(self, k=1):
                if k:
                    self.n += k
                    print(f"  {self.n}/{total} {unit}s", file=sys.stderr, flush=True)

            def close(self):
                pass
        return Lines()


def dask_client(scheduler=None, workers=None):
    """A dask.distributed Client: on the scheduler at `scheduler` (an address), or on a new
    LocalCluster of `workers` processes (default: the cores), one thread each. Returns (client,
    cluster or None, dashboard link or None — None when the dashboard, which needs bokeh, is off)."""
    import importlib.util
    import logging
    from dask.distributed import Client, LocalCluster
    logging.getLogger("distributed").setLevel(logging.ERROR)
    dashboard = importlib.util.find_spec("bokeh") is not None
    if scheduler:
        try:
            client = Client(scheduler, timeout=10)
        except (OSError, TimeoutError) as e:
            raise StudyError(f"cannot connect to the Dask scheduler at {scheduler}: {e}") from None
        return client, None, (client.dashboard_link if dashboard else None)
    n = workers or os.cpu_count() or 1
    cluster = LocalCluster(n_workers=n, threads_per_worker=1, processes=True,
                           dashboard_address=":0" if dashboard else None, silence_logs=logging.ERROR)
    client = Client(cluster)
    return client, cluster, (client.dashboard_link if dashboard else None)
