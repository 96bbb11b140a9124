"""Granular layers on inverse-dynamics data (docs/benchmarks.md § Granular layers).

For the SARCOS-like 7-DOF data set of `mcnn dataset inverse-dynamics` (21 inputs -> 7 torques, 44 484
training and 4 449 test rows) and for data/icubdyn, reports the online nMSE (predict each training row,
then learn it, one pass), the test nMSE, µs per update (all outputs) and model memory of:
- mcnn's LWPR with the reference library's settings (init_D 0.05, init_alpha 0.3, update_D, no meta,
  norm_in / norm_out = the training columns' standard deviations);
- the rff_rls layer with its documented rule (every setting default) for F = 100 ... 2000;
- linear RLS on [x; 1] (online, exact, here in numpy);
- offline ridge regression on random Fourier features with the length scales rff_rls calibrated, F = 2000
  (the asymptote of the random-feature model; its own draw of frequencies).

Run: /usr/bin/python3 bench/granular_layers.py --mcnn build/apps/mcnn [--features 100,250,500,1000,2000]
"""
import argparse
import json
import pathlib
import subprocess
import tempfile

import numpy as np

ROOT = pathlib.Path(__file__).resolve().parents[1]


def learn(mcnn, train, test, inputs, outputs, model, config_text):
    with tempfile.NamedTemporaryFile("w", suffix=".yaml", delete=False) as f:
        f.write(config_text)
    out = subprocess.run([mcnn, "learn", "--model", model, "--train", str(train), "--test", str(test),
                          "--inputs", inputs, "--outputs", outputs, "--config", f.name, "--json"],
                         check=True, capture_output=True, text=True).stdout
    pathlib.Path(f.name).unlink()
    return json.loads(out)


def nmse(pred, target):
    return ((pred - target) ** 2).mean(0) / target.var(0)


def linear_rls(X, Y, Xt, Yt, delta=1e4):
    """Online RLS on [x; 1] (forgetting 1, P0 = delta I): online nMSE and test nMSE."""
    A = np.c_[X, np.ones(len(X))]
    P = delta * np.eye(A.shape[1])
    W = np.zeros((A.shape[1], Y.shape[1]))
    sse = np.zeros(Y.shape[1])
    for a, y in zip(A, Y):
        e = y - a @ W
        sse += e ** 2
        Pa = P @ a
        k = Pa / (1.0 + a @ Pa)
        W += np.outer(k, e)
        P -= np.outer(k, Pa)
    online = sse / len(X) / Y.var(0)
    return online, nmse(np.c_[Xt, np.ones(len(Xt))] @ W, Yt)


def ridge_rff(X, Y, Xt, Yt, ell, F=2000, noise=0.2, seed=0):
    """Offline ridge on F random Fourier features of exp(-|(x-x')/ell|^2/2), outputs standardised."""
    rng = np.random.default_rng(seed)
    omega = rng.standard_normal((F // 2, X.shape[1])) / np.asarray(ell)
    def phi(Z):
        a = Z @ omega.T
        return np.sqrt(2.0 / F) * np.c_[np.cos(a), np.sin(a)]
    ym, ys = Y.mean(0), Y.std(0)
    P = phi(X)
    W = np.linalg.solve(P.T @ P + noise ** 2 * np.eye(F), P.T @ ((Y - ym) / ys))
    return nmse(phi(Xt) @ W * ys + ym, Yt)


def lwpr_reference_config(X, Y, extra=""):
    fmt = lambda v: "[" + ", ".join(f"{x:.6g}" for x in v) + "]"
    return (f"norm_in: {fmt(X.std(0))}\nnorm_out: {fmt(Y.std(0))}\ninit_D: 0.05\ninit_alpha: 0.3\n"
            f"update_D: true\nmeta: false\ndiag_only: true\ncapacity: 512\n{extra}")


def row(name, online, test, us, memory):
    cells = " | ".join(f"{a:.4f} / {b:.4f}" for a, b in zip(online, test))
    return f"| {name} | {cells} | {np.mean(test):.4f} | {us} | {memory} |"


def table(title, mcnn, train, test, n_in, n_out, features, lwpr_files=(), rff_variants=()):
    inputs, outputs = f"1-{n_in}", f"{n_in + 1}-{n_in + n_out}"
    tr, te = np.loadtxt(train), np.loadtxt(test)
    X, Y, Xt, Yt = tr[:, :n_in], tr[:, n_in:n_in + n_out], te[:, :n_in], te[:, n_in:n_in + n_out]
    lines = [f"### {title}", "",
             "Per output: online nMSE / test nMSE. µs: per update, all outputs together.", "",
             "| model | " + " | ".join(f"out {i + 1}" for i in range(n_out)) + " | mean test | µs | memory |",
             "|---" * (n_out + 4) + "|"]
    configs = [("reference settings", lwpr_reference_config(X, Y))]
    configs += [(f"`{name}`", (ROOT / name).read_text()) for name in lwpr_files]
    for name, text in configs:
        lw = learn(mcnn, train, test, inputs, outputs, "lwpr", text)
        lines.append(row(f"LWPR, {name} ({sum(lw['receptive_fields'])} fields)", lw["online_nmse"],
                         lw["test_nmse"], f"{lw['update_us']:.1f}", "—"))
    ell = None
    for F in features:
        r = learn(mcnn, train, test, inputs, outputs, "rff_rls", f"features: {F}\n")
        ell = r["length_scale"]
        lines.append(row(f"rff_rls F = {F}", r["online_nmse"], r["test_nmse"], f"{r['update_us']:.1f}",
                         f"{r['model_bytes'] / 1e6:.1f} MB"))
    for name, text in rff_variants:
        r = learn(mcnn, train, test, inputs, outputs, "rff_rls", text)
        lines.append(row(f"rff_rls {name}", r["online_nmse"], r["test_nmse"], f"{r['update_us']:.1f}",
                         f"{r['model_bytes'] / 1e6:.1f} MB"))
    on, tst = linear_rls(X, Y, Xt, Yt)
    lines.append(row("linear RLS on [x; 1]", on, tst, "—", "—"))
    rr = ridge_rff(X, Y, Xt, Yt, ell)
    lines.append(row("offline ridge, 2 000 random features", [float("nan")] * n_out, rr, "—", "—"))
    return "\n".join(lines) + "\n"


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--mcnn", default=str(ROOT / "build" / "apps" / "mcnn"))
    ap.add_argument("--features", default="100,250,500,1000,2000")
    ap.add_argument("--out", help="also write the tables to this Markdown file")
    a = ap.parse_args()
    features = [int(f) for f in a.features.split(",")]
    with tempfile.TemporaryDirectory() as tmp:
        subprocess.run([a.mcnn, "dataset", "inverse-dynamics", "--out", tmp], check=True, capture_output=True)
        text = table("7-DOF arm (mcnn dataset inverse-dynamics, seed 1)", a.mcnn, pathlib.Path(tmp) / "train.dat",
                     pathlib.Path(tmp) / "test.dat", 21, 7, features,
                     rff_variants=[("F = 500, solver: cholesky", "features: 500\nsolver: cholesky\n"),
                                   ("F = 500, median_factor 1", "features: 500\nmedian_factor: 1\n"),
                                   ("F = 500, median_factor 3", "features: 500\nmedian_factor: 3\n")])
    icub = ROOT / "data" / "icubdyn"
    text += "\n" + table("icubdyn (12 inputs -> 3 forces)", a.mcnn, icub / "icubdyn_train.dat", icub / "icubdyn_test.dat",
                         12, 3, [f for f in features if f <= 1000], lwpr_files=["examples/lwpr/icubdyn.yaml"],
                         rff_variants=[("F = 500, calibration 100", "features: 500\ncalibration: 100\n")])
    print(text)
    if a.out:
        pathlib.Path(a.out).write_text(text)


if __name__ == "__main__":
    main()
