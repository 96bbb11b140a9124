#!/usr/bin/env python3
"""Independent reference for the circuit tests: docs/model.md §3.2 implemented directly, in plain Python.

Writes, for a 2-joint, 2-channel circuit with the granular prediction given from outside and the
Appendix-B plasticity (the nested-tanh DCN, gains [2, 0.5]), a 50-tick input stream
(`stream_2x2.csv`, the format `mcnn replay` reads) and every internal signal after each tick
(`expected_2x2.csv`, the format `mcnn replay` writes). The C++ test compares the two to 1e-12.
Written from docs/model.md, without looking at the C++ code. Usage: reference_mcc.py OUT_DIR
"""
import math
import sys

N, C = 2, 2
RANGE_IO = [[(-0.4, 0.4), (-0.4, 0.4)], [(-0.3, 0.1), (-0.2, 0.2)]]  # joint 2 channel 1 asymmetric
RANGE_SIG = [(-1.0, 1.0), (-0.5, 2.0)]                               # joint 2 asymmetric
GAIN = [2.0, 0.5]
PFPC = dict(ltp=1e-3, ltd=1e-3, alpha=170.0)
PCDCN = dict(ltp=1e-4, ltd=1e-4, alpha=2.0)
MFDCN = dict(ltp=1e-4, ltd=1e-4, alpha=2.0)
IODCN = dict(mtp=1e-4, mtd=1e-5, alpha=100.0)


def nsym(x, lo, hi):
    v = min(max(x, lo), hi)
    z = hi - (abs(lo) + abs(hi)) / 2.0
    if v >= z:
        return (v - z) / (hi - z)
    return (v - z) / (z - lo)


def k(x):
    return 2.0 / (1.0 + math.exp(-2.0 * x)) - 1.0


def stream(t):
    """Deterministic inputs of tick t: mossy fibres, teaching signal, errors, external granular signal."""
    mf = [math.sin(0.1 * t), math.cos(0.07 * t)]
    teach = [0.8 * math.sin(0.05 * t + 0.3), -0.4 + 0.3 * math.cos(0.11 * t)]
    e = [[0.5 * math.sin(0.2 * t), 0.3 * math.cos(0.13 * t)],
         [0.05 + 0.2 * math.sin(0.17 * t + 1.0), -0.1 * math.sin(0.09 * t)]]
    pf = [1.5 * math.sin(0.03 * t + 0.5), 0.7 * math.cos(0.04 * t)]
    return mf, teach, e, pf


def main(out):
    w = {name: [[0.0] * C for _ in range(N)] for name in ("pfpc", "pcdcn", "mfdcn", "iodcn")}
    x_dcn = [0.0] * N
    names = ["mf1", "mf2", "teach1", "teach2"] + [f"e{n}_{c}" for n in (1, 2) for c in (1, 2)] + ["pf1", "pf2"]
    sig = ["io", "x_pc", "p", "d", "w_pfpc", "w_pcdcn", "w_mfdcn", "w_iodcn", "x_pcdcn", "x_mfdcn", "x_iodcn"]
    header = [f"dcn{n}" for n in (1, 2)] + [f"{s}_{n}_{c}" for n in (1, 2) for c in (1, 2) for s in sig]
    header += [f"{s}_{n}" for n in (1, 2) for s in ("x_pf", "x_dcn", "rfs")]
    srows, erows = [], []
    for t in range(50):
        mf, teach, e, pf = stream(t)
        srows.append(mf + teach + [e[n][c] for n in range(N) for c in range(C)] + pf)
        per = {}
        new_dcn = [0.0] * N
        for n in range(N):
            s_pc = s_mf = s_io = 0.0
            for c in range(C):
                io = nsym(e[n][c], *RANGE_IO[n][c])
                w["pfpc"][n][c] += PFPC["ltp"] / (1 + abs(io)) ** PFPC["alpha"] - PFPC["ltd"] * abs(io)
                x_pc = w["pfpc"][n][c] * pf[n]
                p = nsym(x_pc, *RANGE_SIG[n])
                d = nsym(x_dcn[n], *RANGE_SIG[n])
                w["pcdcn"][n][c] += (PCDCN["ltp"] * abs(p) ** PCDCN["alpha"] * (1 - 1 / (1 + abs(d)) ** PCDCN["alpha"])
                                     - PCDCN["ltd"] * (1 - abs(p)))
                x_pcdcn = w["pcdcn"][n][c] * p
                w["mfdcn"][n][c] += MFDCN["ltp"] / (1 + abs(p)) ** MFDCN["alpha"] - MFDCN["ltd"] * abs(p)
                x_mfdcn = w["mfdcn"][n][c] * teach[n]
                w["iodcn"][n][c] += IODCN["mtp"] * abs(io) - IODCN["mtd"] / (1 + abs(io)) ** IODCN["alpha"]
                x_iodcn = w["iodcn"][n][c] * io
                per[(n, c)] = [io, x_pc, p, d, w["pfpc"][n][c], w["pcdcn"][n][c], w["mfdcn"][n][c], w["iodcn"][n][c],
                               x_pcdcn, x_mfdcn, x_iodcn]
                s_pc += x_pcdcn
                s_mf += x_mfdcn
                s_io += x_iodcn
            new_dcn[n] = k(-k(s_pc) + k(s_mf) + k(s_io))
        x_dcn = new_dcn
        row = [GAIN[n] * x_dcn[n] for n in range(N)]
        for n in range(N):
            for c in range(C):
                row += per[(n, c)]
        for n in range(N):
            row += [pf[n], x_dcn[n], 0]
        erows.append(row)
    with open(f"{out}/stream_2x2.csv", "w") as f:
        f.write(",".join(names) + "\n")
        for r in srows:
            f.write(",".join(repr(v) for v in r) + "\n")
    with open(f"{out}/expected_2x2.csv", "w") as f:
        f.write(",".join(header) + "\n")
        for r in erows:
            f.write(",".join(repr(v) for v in r) + "\n")


if __name__ == "__main__":
    main(sys.argv[1] if len(sys.argv) > 1 else ".")
