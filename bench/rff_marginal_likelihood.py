#!/usr/bin/env python3
"""rff_rls's length scales: the median rule against the GP marginal likelihood on the calibration batch.

The issue asks for a documented rule for rff_rls's length scales and a measurement of the
alternatives (docs/model.md § 2.3, docs/benchmarks.md § Granular layers). This script fits the
alternative the literature suggests, type-II maximum likelihood: a Gaussian-process regression
with an ARD squared-exponential kernel (one length scale per input, a signal and a noise level,
shared by all standardised outputs) on the first B training rows, the same rows rff_rls calibrates
on, by L-BFGS on the exact log marginal likelihood and its gradient. It then runs `mcnn learn
--model rff_rls` with those length scales (and the fitted noise ratio) and with the default rule,
one pass each, and prints the online and test nMSE.

Usage: rff_marginal_likelihood.py [--mcnn build/apps/mcnn] [--rows 500] [--features 250,500,1000]
Needs numpy and scipy (Debian: python3-numpy, python3-scipy). The fit takes about a minute for
B = 500 and ten for B = 1 500 (one core, NumPy).
"""
import argparse
import json
import pathlib
import subprocess
import tempfile

import numpy as np
import scipy.linalg
import scipy.optimize

ROOT = pathlib.Path(__file__).resolve().parents[1]


def negative_log_marginal_likelihood(theta, sq_diffs, Y):
    """-log p(Y | X, θ) summed over the columns of Y and its gradient; θ = [log ℓ_d..., log σ_f, log σ_n]."""
    n, m = Y.shape
    d = len(sq_diffs)
    ell2 = np.exp(2.0 * theta[:d])
    sf2, sn2 = np.exp(2.0 * theta[d]), np.exp(2.0 * theta[d + 1])
    K0 = sf2 * np.exp(-0.5 * sum(D / l2 for D, l2 in zip(sq_diffs, ell2)))
    L = np.linalg.cholesky(K0 + (sn2 + 1e-8) * np.eye(n))
    K_inv = scipy.linalg.cho_solve((L, True), np.eye(n))
    A = K_inv @ Y
    value = 0.5 * np.sum(Y * A) + m * np.sum(np.log(np.diag(L))) + 0.5 * n * m * np.log(2.0 * np.pi)
    G = A @ A.T - m * K_inv  # d value / dK = -G / 2
    grad = np.empty(d + 2)
    for i, (D, l2) in enumerate(zip(sq_diffs, ell2)):
        grad[i] = -0.5 * np.sum(G * K0 * D / l2)
    grad[d] = -np.sum(G * K0)
    grad[d + 1] = -sn2 * np.trace(G)
    return value, grad


def fit_ard(X, Y):
    """ARD length scales [input units] and the noise ratio σ_n / σ_f fitted to (X, Y)."""
    s = X.std(0)
    s[s == 0] = 1.0
    Z = (X - X.mean(0)) / s
    Yn = (Y - Y.mean(0)) / Y.std(0)
    sq_diffs = [(Z[:, None, i] - Z[None, :, i]) ** 2 for i in range(Z.shape[1])]
    dist = np.sqrt(sum(sq_diffs))[np.triu_indices(len(Z), 1)]
    start = np.r_[np.full(Z.shape[1], np.log(2.0 * np.median(dist))), 0.0, np.log(0.2)]
    r = scipy.optimize.minimize(negative_log_marginal_likelihood, start, args=(sq_diffs, Yn), jac=True,
                                method="L-BFGS-B", options={"maxiter": 300})
    d = Z.shape[1]
    return np.exp(r.x[:d]) * s, float(np.exp(r.x[d + 1] - r.x[d])), r


def learn(mcnn, train, test, inputs, outputs, config):
    with tempfile.NamedTemporaryFile("w", suffix=".yaml", delete=False) as f:
        f.write(config)
    out = subprocess.run([mcnn, "learn", "--model", "rff_rls", "--train", str(train), "--test", str(test),
                          "--inputs", inputs, "--outputs", outputs, "--config", f.name, "--json"],
                         check=True, capture_output=True, text=True).stdout
    pathlib.Path(f.name).unlink()
    return json.loads(out)


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--mcnn", default=str(ROOT / "build" / "apps" / "mcnn"))
    ap.add_argument("--rows", type=int, default=500, help="B: the calibration batch (rff_rls's default 500)")
    ap.add_argument("--features", default="500", help="comma-separated F values")
    a = ap.parse_args()
    with tempfile.TemporaryDirectory() as tmp:
        subprocess.run([a.mcnn, "dataset", "inverse-dynamics", "--out", tmp], check=True, capture_output=True)
        train, test = pathlib.Path(tmp) / "train.dat", pathlib.Path(tmp) / "test.dat"
        first = np.loadtxt(train, comments="#")[: a.rows]
        ell, noise, fit = fit_ard(first[:, :21], first[:, 21:28])
        print(f"marginal likelihood on the first {a.rows} rows: -log p {fit.fun:.1f} after {fit.nit} L-BFGS "
              f"iterations; noise ratio {noise:.4f}")
        print("length scales [input units]:", " ".join(f"{v:.3g}" for v in ell))
        lists = "[" + ", ".join(f"{v:.9g}" for v in np.minimum(ell, 1e9)) + "]"
        print("\n| F | rule | online nMSE (mean) | test nMSE per joint | test nMSE (mean) | µs per update |")
        print("|---|---|---|---|---|---|")
        for F in [int(f) for f in a.features.split(",")]:
            base = f"features: {F}\ncalibration: {a.rows}\n"
            rows = [("median rule (default)", base),
                    ("marginal likelihood, ARD + fitted noise", base + f"length_scale: {lists}\nnoise: {noise:.9g}\n"),
                    ("marginal likelihood, ARD, default noise", base + f"length_scale: {lists}\n")]
            for name, config in rows:
                r = learn(a.mcnn, train, test, "1-21", "22-28", config)
                print(f"| {F} | {name} | {np.mean(r['online_nmse']):.4f} | "
                      f"{' / '.join(f'{v:.4f}' for v in r['test_nmse'])} | {np.mean(r['test_nmse']):.4f} | "
                      f"{r['update_us']:.1f} |")

if __name__ == "__main__":
    main()
