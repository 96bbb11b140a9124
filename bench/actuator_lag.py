"""The plant suite behind a first-order actuator lag (docs/benchmarks.md § Plant suite, "An actuator lag";
docs/model.md §9.7).

For every plant and every time constant τ_a given, runs I and IV in automatic mode with
`actuators: {time_constant: τ_a}`, --reps repetitions of the suite's 1 200 s, and with --declare also IV
told the lag as extra sensor delay (`controller.auto.sensor_delay` = the plant's sensors.delay +
⌈τ_a / dt⌉). Prints a markdown table per plant and τ_a: I's and IV's final-period MAE summed over the
joints [rad], IV's largest joint, the joints where IV meets the suite's target (≥ 70 % below I where I
exceeds 0.05 rad) and those whose creep ratio (final MAE over the MAE at 100 s) is at most 1.2, the
suite report's definitions (scripts/suite_report.py).

Run: /usr/bin/python3 bench/actuator_lag.py --mcnn build/apps/mcnn --reps 2 --lags 0 0.02 0.05 0.1 --declare \\
         --out /tmp/actuator_lag
(about 25 minutes for the ten plants and four lags on 2 cores; --plants picks some).
"""
import argparse
import math
import pathlib
import sys

import yaml

ROOT = pathlib.Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT / "scripts"))
from suite_report import CREEP_LIMIT, final, verdicts  # noqa: E402
from suite_variant import run_variant, suite_plants  # noqa: E402  (a suite plant with extra keys)


def sensor_delay_and_dt(summary):
    """The experiment's sensors.delay [ticks] (0 without one) and dt [s], from the resolved file in its
    summary.json."""
    doc = yaml.safe_load(summary["config"]["yaml"])
    return (doc.get("sensors") or {}).get("delay", 0), doc["dt"]


def scores(s_i, s_iv):
    """(Σ I, Σ IV, max IV, 'met/of', 'creep ok/of') over a plant's joints."""
    joints = len(s_iv["mae_mean"])
    i_f = [final(s_i, n) for n in range(joints)]
    iv_f = [final(s_iv, n) for n in range(joints)]
    v = [verdicts(s_i, s_iv, n) for n in range(joints)]
    met = sum(1 for _, target, _ in v if target == "met")
    where = sum(1 for _, target, _ in v if target != "n/a")
    creep = sum(1 for _, _, c in v if c <= CREEP_LIMIT)
    return sum(i_f), sum(iv_f), max(iv_f), f"{met}/{where}", f"{creep}/{joints}"


def main():
    a = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    a.add_argument("--mcnn", default=str(ROOT / "build" / "apps" / "mcnn"))
    a.add_argument("--reps", type=int, default=2)
    a.add_argument("--jobs", type=int, default=2)
    a.add_argument("--lags", type=float, nargs="+", default=[0.0, 0.02, 0.05, 0.1])
    a.add_argument("--declare", action="store_true", help="also run IV told the lag as extra sensor delay")
    a.add_argument("--plants", nargs="+", default=suite_plants())
    a.add_argument("--out", default="/tmp/actuator_lag")
    args = a.parse_args()
    out = pathlib.Path(args.out)
    out.mkdir(parents=True, exist_ok=True)
    print("| plant | τ_a [s] | IV told | Σ I | Σ IV | IV's largest joint | target met | creep ≤ 1.2 |\n"
          "|---|---|---|---|---|---|---|---|")
    for plant in args.plants:
        for lag in args.lags:
            keys = f"actuators: {{time_constant: {lag}}}\n"
            tag = f"{plant}_lag{lag:g}"
            s_i = run_variant(args.mcnn, out, plant, f"{tag}_I", keys + "controller: {architecture: I}\n",
                              args.reps, args.jobs, csv=False)
            delay, dt = sensor_delay_and_dt(s_i)
            told = [(f"d = {delay}", "")]
            if args.declare and lag > 0:
                extra = math.ceil(lag / dt - 1e-9)
                told.append((f"d = {delay} + {extra}", f", auto: {{sensor_delay: {delay + extra}}}"))
            for label, auto in told:
                s_iv = run_variant(args.mcnn, out, plant, f"{tag}_IV{'_told' if auto else ''}",
                                   keys + f"controller: {{architecture: IV{auto}}}\n", args.reps, args.jobs, csv=False)
                si, siv, big, met, creep = scores(s_i, s_iv)
                print(f"| {plant} | {lag:g} | {label} | {si:.3f} | {siv:.3f} | {big:.3f} | {met} | {creep} |", flush=True)


if __name__ == "__main__":
    main()
