"""Throughput of the study machinery (docs/benchmarks.md § Studies).

Measures, on the iCub Appendix-C task (architecture IV, case A, 80 s per run):
- `mcnn run`'s own time per repetition (run_experiment, one thread): the reference;
- a sweep of R seeds through `mcnn.sweep` on a LocalCluster of 1 and of 2 workers: runs per minute,
  with and without the cluster's start, and the overhead per run against the reference;
- Dask's own cost per task (no-op tasks through the same kind of cluster), and the size of a run's
  result, which bound a large cluster.

Run: PYTHONPATH=build/python /usr/bin/python3 bench/study_throughput.py [--runs 40]
"""
import argparse
import json
import pathlib
import tempfile
import textwrap
import time

import mcnn
from mcnn.study import dask_client
from mcnn.sweep import load_sweep, run_sweep

ROOT = pathlib.Path(__file__).resolve().parents[1]
TASK = ROOT / "examples" / "icub" / "appendix_c" / "archIV_caseA.yaml"


def noop(i):
    return i


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--runs", type=int, default=40)
    args = ap.parse_args()
    R = args.runs
    t0 = time.perf_counter()
    s = mcnn.experiments.run_experiment(TASK, reps=R, jobs=1)
    reference = time.perf_counter() - t0
    per_rep = float(s["wall_s_per_repetition"].mean())
    print(f"mcnn run, 1 thread: {R} repetitions in {reference:.1f} s ({per_rep:.3f} s per repetition, "
          f"{60 * R / reference:.1f} runs/min)")
    results = {"reference_s": reference, "per_repetition_s": per_rep}
    with tempfile.TemporaryDirectory() as tmp:
        spec = pathlib.Path(tmp) / "sweep.yaml"
        spec.write_text(textwrap.dedent(f"""\
            experiments: [{TASK}]
            repetitions: {R}
            """))
        for workers in (1, 2):
            out = pathlib.Path(tmp) / f"w{workers}"
            sweep = load_sweep(spec)
            marks = {}
            t0 = time.perf_counter()

            def log(msg, marks=marks):
                if msg.startswith("Dask:"):
                    marks["ready"] = time.perf_counter()
            run_sweep(sweep, out, workers=workers, log=log)
            total = time.perf_counter() - t0
            running = total - (marks["ready"] - t0)
            sizes = [p.stat().st_size for p in (out / "runs").glob("*.json")]
            overhead = running * workers / (R * per_rep) - 1 if workers == 1 else None
            print(f"mcnn.sweep, {workers} worker(s): {total:.1f} s in all ({60 * R / total:.1f} runs/min), "
                  f"{running:.1f} s after the cluster's start ({60 * R / running:.1f} runs/min)"
                  + (f"; overhead per run against mcnn run: {100 * overhead:+.1f} %" if overhead is not None else ""))
            results[f"workers_{workers}"] = {"total_s": total, "running_s": running,
                                             "runs_per_min": 60 * R / running, "result_bytes": sum(sizes) / len(sizes)}
        print(f"result file per run: {results['workers_1']['result_bytes'] / 1024:.1f} KiB (with the resolved "
              f"experiment document); the part sent back by a worker is smaller")
    client, cluster, _ = dask_client(workers=2)
    try:
        n = 2000
        client.gather(client.map(noop, range(100)))  # warm up
        t0 = time.perf_counter()
        client.gather(client.map(noop, range(n), pure=False))
        per_task = (time.perf_counter() - t0) / n
        print(f"Dask, no-op tasks on 2 workers: {1e3 * per_task:.2f} ms per task ({1 / per_task:.0f} tasks/s)")
        results["dask_ms_per_task"] = 1e3 * per_task
    finally:
        client.close()
        cluster.close()
    print(json.dumps(results, indent=1))


if __name__ == "__main__":
    main()
