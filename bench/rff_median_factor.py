"""rff_rls's median factor across data sets, and whether the calibration window can choose it.

The median rule (docs/model.md §2.3) sets every length scale to median_factor times the median
distance between the standardised calibration samples; the default factor 2 was the best of 1–3 on
the two high-dimensional benchmark data sets. This script measures the factor on three data sets of
different input dimension and asks whether blocked cross-validation on the calibration window could
pick it instead of a fixed number:

- `syn3`: y = sin(2 x1) + x2 x3 + 0.05 noise, x uniform in [-1, 1]^3, 3 000 training and 500 test rows,
  i.i.d. (seed 0, made here);
- `icubdyn`: data/icubdyn, 12 inputs -> 3 forces (2 000 rows, a trajectory);
- `arm7`: `mcnn dataset inverse-dynamics --seed 1`, 21 inputs -> 7 torques (44 484 rows, trajectories).

For each factor of the grid it runs `mcnn learn --model rff_rls` (F = 500, every other setting at
its default, one pass: online nMSE, then the test nMSE; LWPR with the reference library's settings
beside it, as in bench/granular_layers.py), and it scores the factor by blocked 5-fold
cross-validation on the first B training rows (contiguous folds; the ridge on F = 500 random features
of the same Gaussian kernel, noise 0.2 as the layer's default, standardised outputs), for B = 500 (the
default calibration) and 1 500.

Run: /usr/bin/python3 bench/rff_median_factor.py --mcnn build/apps/mcnn   (about 4 minutes)
"""
import argparse
import pathlib
import subprocess
import tempfile

import numpy as np

from granular_layers import learn, lwpr_reference_config

ROOT = pathlib.Path(__file__).resolve().parents[1]
GRID = [0.5, 0.7, 1.0, 1.4, 2.0, 2.8, 4.0]


def blocked_cv(X, Y, factors, features=500, noise=0.2, folds=5, seed=1):
    """Mean squared error of the standardised outputs over contiguous folds, per factor."""
    s = X.std(0)
    s[s == 0] = 1.0
    Z = X / s
    Yn = (Y - Y.mean(0)) / Y.std(0)
    sq = ((Z[:, None, :] - Z[None, :, :]) ** 2).sum(-1)
    median = np.median(np.sqrt(sq[np.triu_indices(len(Z), 1)]))
    omega = np.random.default_rng(seed).standard_normal((features // 2, Z.shape[1]))
    blocks = np.array_split(np.arange(len(Z)), folds)
    scores = []
    for f in factors:
        angle = Z @ omega.T / (f * median)
        phi = np.sqrt(2.0 / features) * np.c_[np.cos(angle), np.sin(angle)]
        gram = phi @ phi.T
        err = 0.0
        for held in blocks:
            kept = np.setdiff1d(np.arange(len(Z)), held)
            alpha = np.linalg.solve(gram[np.ix_(kept, kept)] + noise ** 2 * np.eye(len(kept)), Yn[kept])
            err += np.mean((gram[np.ix_(held, kept)] @ alpha - Yn[held]) ** 2) / folds
        scores.append(err)
    return scores


def synthetic(folder):
    rng = np.random.default_rng(0)
    for rows, name, noisy in [(3000, "train", True), (500, "test", False)]:
        X = rng.uniform(-1, 1, (rows, 3))
        y = np.sin(2 * X[:, 0]) + X[:, 1] * X[:, 2] + (0.05 * rng.standard_normal(rows) if noisy else 0.0)
        np.savetxt(folder / f"syn3_{name}.dat", np.c_[X, y])
    return folder / "syn3_train.dat", folder / "syn3_test.dat"


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--mcnn", default=str(ROOT / "build/apps/mcnn"))
    args = ap.parse_args()
    with tempfile.TemporaryDirectory() as tmp:
        tmp = pathlib.Path(tmp)
        syn_train, syn_test = synthetic(tmp)
        subprocess.run([args.mcnn, "dataset", "inverse-dynamics", "--out", str(tmp / "arm7"), "--seed", "1"],
                       check=True, capture_output=True)
        icub = ROOT / "data/icubdyn"
        sets = [("syn3", syn_train, syn_test, 3, 1),
                ("icubdyn", icub / "icubdyn_train.dat", icub / "icubdyn_test.dat", 12, 3),
                ("arm7", tmp / "arm7/train.dat", tmp / "arm7/test.dat", 21, 7)]
        print("| data set | D | median_factor | online nMSE (mean) | test nMSE (mean) | blocked CV, B = 500 | B = 1 500 |")
        print("|---|---|---|---|---|---|---|")
        for name, train, test, D, N in sets:
            rows = np.loadtxt(train)
            cv = {B: blocked_cv(rows[:B, :D], rows[:B, D:D + N], GRID) for B in (500, 1500)}
            picks = {B: GRID[int(np.argmin(v))] for B, v in cv.items()}
            lw = learn(args.mcnn, train, test, f"1-{D}", f"{D + 1}-{D + N}", "lwpr",
                       lwpr_reference_config(rows[:, :D], rows[:, D:D + N]))
            print(f"| {name} | {D} | LWPR, reference settings | {np.mean(lw['online_nmse']):.4f} | "
                  f"{np.mean(lw['test_nmse']):.4f} | | |", flush=True)
            for i, f in enumerate(GRID):
                r = learn(args.mcnn, train, test, f"1-{D}", f"{D + 1}-{D + N}", "rff_rls", f"median_factor: {f}\n")
                mark = {B: " (pick)" if picks[B] == f else "" for B in cv}
                print(f"| {name} | {D} | {f} | {np.mean(r['online_nmse']):.4f} | {np.mean(r['test_nmse']):.4f} | "
                      f"{cv[500][i]:.4f}{mark[500]} | {cv[1500][i]:.4f}{mark[1500]} |", flush=True)


if __name__ == "__main__":
    main()
