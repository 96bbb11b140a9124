#!/usr/bin/env python3
"""Invariance check: the figures of mcnn must not change under refactoring.

Runs the `mcnn` command on fixed inputs and compares its outputs with values recorded before a
change (tests/golden/recorded.json):
  - `mcnn demo-cross --seed 1`: every column of every CSV it writes (SHA-256 of its text) (learned surface, receptive fields);
  - `mcnn learn` on the iCub dynamics data with examples/lwpr/icubdyn.yaml: the JSON results without
    the timings, and the SHA-256 of the saved binary model;
  - `mcnn replay` of the recorded reference stream: every column of the signal CSV;
  - `mcnn reproduce appendix-c --reps 2 --csv 1 --no-report`: every summary.json without its timings, the jobs
    (wall_s, realtime_factor) and the paths, and every column of each experiment's run_0.csv.

Usage: check_invariance.py MCNN SOURCE_DIR WORK_DIR [--record]
Exit 0 when everything equals the record (bit for bit: JSON numbers are printed round-trip exact).
Keys of a JSON output that the record does not have (outputs added since) are not compared; every
recorded key must still be there.
"""
import hashlib
import json
import os
import re
import subprocess
import sys


def sha(path):
    with open(path, "rb") as f:
        return hashlib.sha256(f.read()).hexdigest()


def csv_columns(path):
    """Column name -> SHA-256 of that column's text: exact values, independent of the column order."""
    with open(path) as f:
        rows = [line.rstrip("\n").split(",") for line in f]
    header, body = rows[0], rows[1:]
    return {name: hashlib.sha256("\n".join(r[i] for r in body).encode()).hexdigest() for i, name in enumerate(header)}


def strip_timings(value):
    if isinstance(value, dict):
        return {k: strip_timings(v) for k, v in value.items() if k not in ("wall_s", "realtime_factor", "file", "jobs")}
    if isinstance(value, list):
        return [strip_timings(v) for v in value]
    if isinstance(value, str):  # resolved YAML: no comment lines (they name the output folder), paths relative
        value = "\n".join(line for line in value.split("\n") if not line.startswith("#"))
        return re.sub(r"/[^\s,\]]*/(examples|models)/", r"<SRC>/\1/", value)
    return value


def run(cmd):
    r = subprocess.run(cmd, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
    if r.returncode != 0:
        sys.exit(f"command failed ({r.returncode}): {' '.join(cmd)}\n{r.stderr}")
    return r.stdout


def measure(mcnn, src, work):
    out = {}
    cross = os.path.join(work, "cross")
    run([mcnn, "demo-cross", "--out", cross, "--seed", "1"])
    out["demo_cross"] = {f: csv_columns(os.path.join(cross, f)) for f in sorted(os.listdir(cross)) if f.endswith(".csv")}

    data = os.path.join(src, "data", "icubdyn")
    model = os.path.join(work, "icubdyn.bin")
    text = run([mcnn, "learn", "--train", os.path.join(data, "icubdyn_train.dat"), "--test", os.path.join(data, "icubdyn_test.dat"),
                "--inputs", "1-12", "--outputs", "13-15", "--config", os.path.join(src, "examples", "lwpr", "icubdyn.yaml"),
                "--json", "--save", model])
    learned = json.loads(text.strip().splitlines()[-1])
    out["learn_icubdyn"] = {k: v for k, v in learned.items() if not k.endswith("_us")}
    out["learn_icubdyn_model"] = sha(model)

    stream = os.path.join(src, "tests", "data", "cerebellum")
    replayed = os.path.join(work, "replay.csv")
    run([mcnn, "replay", "--config", os.path.join(stream, "circuit_2x2_external.yaml"), "--input", os.path.join(stream, "stream_2x2.csv"),
         "--output", replayed])
    out["replay"] = csv_columns(replayed)

    rep = os.path.join(work, "reproduce")
    run([mcnn, "reproduce", "appendix-c", "--reps", "2", "--csv", "1", "--no-report", "--out", rep])
    summaries, csvs = {}, {}
    for name in sorted(os.listdir(rep)):
        folder = os.path.join(rep, name)
        if not os.path.isfile(os.path.join(folder, "summary.json")):
            continue
        with open(os.path.join(folder, "summary.json")) as f:
            summaries[name] = strip_timings(json.load(f))
        csvs[name] = csv_columns(os.path.join(folder, "run_0.csv"))
    out["reproduce_appendix_c_summaries"] = summaries
    out["reproduce_appendix_c_run0_csv"] = csvs
    return out


def first_difference(a, b, path="(root)"):
    if type(a) is not type(b):
        return f"{path}: {a!r} vs {b!r}"
    if isinstance(a, dict):
        for k in sorted(set(a) | set(b)):
            if k not in b:  # an output added since the record: not a recorded figure, allowed
                continue
            if k not in a:
                return f"{path}.{k}: {'missing' if k not in a else 'present'} now vs {'missing' if k not in b else 'present'} recorded"
            d = first_difference(a[k], b[k], f"{path}.{k}")
            if d:
                return d
        return ""
    if isinstance(a, list):
        if len(a) != len(b):
            return f"{path}: {len(a)} entries now vs {len(b)} recorded"
        for i, (x, y) in enumerate(zip(a, b)):
            d = first_difference(x, y, f"{path}[{i}]")
            if d:
                return d
        return ""
    return "" if a == b else f"{path}: {a!r} now vs {b!r} recorded"


def main():
    if len(sys.argv) < 4:
        sys.exit(__doc__)
    mcnn, src, work = sys.argv[1:4]
    os.makedirs(work, exist_ok=True)
    record = os.path.join(src, "tests", "golden", "recorded.json")
    now = measure(mcnn, src, work)
    if "--record" in sys.argv:
        with open(record, "w") as f:
            json.dump(now, f, indent=1, sort_keys=True)
            f.write("\n")
        print(f"recorded {record}")
        return
    with open(record) as f:
        expected = json.load(f)
    d = first_difference(now, expected)
    if d:
        sys.exit(f"invariance check FAILED: {d}")
    print("invariance check: 1 passed, 0 failed")


if __name__ == "__main__":
    main()
