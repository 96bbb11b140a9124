"""Tandem-network tick against the number of joints, per granular layout and regressor
(docs/benchmarks.md § Cerebellar network): runs mcnn_bench_cerebellum and plots median and p99.

Run: /usr/bin/python3 bench/tick_scaling.py --bench build/bench/mcnn_bench_cerebellum --out docs/figures/tandem_tick.png
"""
import argparse
import json
import pathlib
import subprocess

ROOT = pathlib.Path(__file__).resolve().parents[1]
CASES = [("lwpr", "all_inputs", 100), ("lwpr", "per_joint", 100), ("rff_rls", "all_inputs", 100),
         ("rff_rls", "per_joint", 20)]


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--bench", default=str(ROOT / "build" / "bench" / "mcnn_bench_cerebellum"))
    ap.add_argument("--joints", default="3,7,14,30,60")
    ap.add_argument("--ticks", default="5000")
    ap.add_argument("--out", default=str(ROOT / "docs" / "figures" / "tandem_tick.png"))
    a = ap.parse_args()
    rows = []
    for granular, layout, features in CASES:
        out = subprocess.run([a.bench, a.ticks, "--json", "--joints", a.joints, "--layout", layout, "--granular",
                              granular, "--features", str(features)], check=True, capture_output=True, text=True)
        rows += json.loads(out.stdout)
    print("| regressor | layout | " + " | ".join(f"N = {n}" for n in a.joints.split(",")) + " |")
    print("|---|---|" + "---|" * len(a.joints.split(",")))
    for granular, layout, features in CASES:
        mine = [r for r in rows if r["granular"] == granular and r["layout"] == layout]
        label = f"{granular} (F = {features})" if granular == "rff_rls" else granular
        print(f"| {label} | {layout} | " + " | ".join(f"{r['median_us']:.1f} / {r['p99_us']:.0f}" for r in mine) + " |")
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    fig, ax = plt.subplots(figsize=(6.4, 4.2))
    for granular, layout, features in CASES:
        mine = [r for r in rows if r["granular"] == granular and r["layout"] == layout]
        n = [r["joints"] for r in mine]
        label = f"{granular}{f' F={features}' if granular == 'rff_rls' else ''}, {layout}"
        line, = ax.loglog(n, [r["median_us"] for r in mine], "o-", label=label)
        ax.loglog(n, [r["p99_us"] for r in mine], ":", color=line.get_color())
    ax.axhline(500, color="grey", lw=0.8)
    ax.text(3, 560, "500 µs (1 kHz budget, 30 joints)", fontsize=8, color="grey")
    ax.set_xlabel("joints N")
    ax.set_ylabel("tandem tick, µs (median —, p99 ··)")
    ax.set_title("One tick of the tandem network (forward + inverse circuit)")
    ax.legend(fontsize=8)
    ax.grid(True, which="both", alpha=0.3)
    fig.tight_layout()
    fig.savefig(a.out, dpi=110)
    print(f"wrote {a.out}")


if __name__ == "__main__":
    main()
