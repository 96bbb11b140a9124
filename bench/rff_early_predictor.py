"""Where rff_rls's online error on icubdyn comes from, and what an early second model would give
(docs/benchmarks.md § Granular layers, "icubdyn"; a simulation with the Python package, nothing of it
is in the library).

Streams data/icubdyn's 2 000 training rows once (predict, then update) through:
- the default rff_rls (F = 500, calibration B = 500, the linear calibration predictor), and prints its
  online nMSE per output split by segment (the first row, the calibration rows, the replay, the rest);
- a provisional rff_rls of F0 features calibrated on B0 rows, used for the predictions from row B0 on
  either until a given row or, per output, whenever its exponentially weighted a-priori squared error
  (weight 0.02 per row) is below the default model's.
The default model is the one that learns in every case, so its test nMSE (0.067) is unchanged; the
tuned LWPR file's online nMSE is 0.041 / 0.037 / 0.086 (docs/benchmarks.md).

Run: PYTHONPATH=build/python /usr/bin/python3 bench/rff_early_predictor.py   (about a minute)
"""
import pathlib

import numpy as np
from mcnn.learning import RffRls

ROOT = pathlib.Path(__file__).resolve().parents[1]


def stream(X, Y, settings):
    """A-priori predictions of an rff_rls model trained online on (X, Y) in order."""
    model = RffRls(X.shape[1], Y.shape[1], settings)
    out = np.zeros_like(Y)
    for t in range(len(X)):
        out[t] = model.predict(X[t])
        model.update(X[t], Y[t])
    return out


def switched(main, early, Y, start, weight=0.02):
    """Per output, from row `start` on, the prediction of whichever model's weighted a-priori squared
    error so far is lower."""
    out = main.copy()
    e_main = np.zeros(Y.shape[1])
    e_early = np.zeros(Y.shape[1])
    for t in range(len(Y)):
        if t >= start:
            out[t] = np.where(e_early < e_main, early[t], main[t])
        e_main += weight * ((main[t] - Y[t]) ** 2 - e_main)
        e_early += weight * ((early[t] - Y[t]) ** 2 - e_early)
    return out


def main():
    rows = np.loadtxt(ROOT / "data" / "icubdyn" / "icubdyn_train.dat")
    X, Y = rows[:, :12], rows[:, 12:15]
    var = Y.var(axis=0)

    def nmse(p, a=0, b=None):
        b = len(Y) if b is None else b
        return ((p[a:b] - Y[a:b]) ** 2).sum(axis=0) / len(Y) / var

    fmt = lambda v: " / ".join(f"{x:.4f}" for x in v)  # noqa: E731
    default = stream(X, Y, {"features": 500})
    print(f"default rff_rls, online nMSE: {fmt(nmse(default))}")
    for label, a, b in [("first row", 0, 1), ("calibration rows 1-499", 1, 500), ("replay rows 500-999", 500, 1000),
                        ("rows 1000-1999", 1000, 2000)]:
        print(f"  share of {label}: {fmt(nmse(default, a, b))}")
    print("| F0 | B0 | early model until row 1 000 | until 2 000 | switched by its error |\n|---|---|---|---|---|")
    for F0, B0 in [(100, 50), (200, 50), (500, 50), (200, 100)]:
        early = stream(X, Y, {"features": F0, "calibration": B0})
        cells = []
        for end in (1000, 2000):
            p = default.copy()
            p[B0:end] = early[B0:end]
            cells.append(fmt(nmse(p)))
        cells.append(fmt(nmse(switched(default, early, Y, B0))))
        print(f"| {F0} | {B0} | " + " | ".join(cells) + " |", flush=True)


if __name__ == "__main__":
    main()
