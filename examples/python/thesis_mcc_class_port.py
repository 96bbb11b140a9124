"""Moving from the thesis authors' MCC class to mcnn.cerebellum.Circuit.

The authors' Python MCC class (2020), as the thesis describes it (docs/model.md §3), holds one LWPR
granular layer (`from lwpr import LWPR`) and, per joint, C microcircuits whose PF–PC, PC–DCN, MF–DCN and
IO–DCN weights change by the four rules; every control tick the user's code calls it with the mossy
fibres, the teaching signal and the errors and reads the DCN output. Written by us from that
description (not from their code), a user of such a class typically wrote:

    mcc = MCC(n_joints=3, n_inputs=6, ...)          # LWPR(6, 3) inside, weights as numpy arrays
    mcc.lwpr.init_D = 0.5 * np.eye(6); ...           # LWPR settings as attributes
    out = mcc.step(mossy, teach, errors)             # every tick: learn, predict, plasticity, DCN

With mcnn the same is a Circuit: its parameters are attributes named as in circuit files, one tick is
Circuit.tick, every signal and weight is a numpy view, and the work runs in C++ (microseconds a tick).
This script shows the calls on a toy 3-joint stream and prints the circuit's signals as it runs. It is
not a tuned task: with these untuned ranges the error does not settle (the IO–DCN weights keep growing:
they are unbounded); for a loop that learns, see arm2_own_loop.py.

Run: PYTHONPATH=build/python /usr/bin/python3 examples/python/thesis_mcc_class_port.py [--ticks 20000]
"""
import argparse

import numpy as np

import mcnn


def main():
    ap = argparse.ArgumentParser(description=__doc__)
    ap.add_argument("--ticks", type=int, default=20000)
    args = ap.parse_args()
    N = 3
    # MCC(...) → CircuitParameters: N joints, C = 2 channels (position, velocity error), D = 2N mossy fibres.
    p = mcnn.cerebellum.CircuitParameters(N, 2, 2 * N)  # the authors' LWPR: init_D 0.5 I, alpha 100, w_gen 0.4
    p.apply_preset("appendix_b")                      # the plasticity of the thesis's Appendix B
    p.range_io = [-1.0, 1.0]                          # error range of every microcircuit
    p.output_gain = 1.0
    p.lwpr.w_gen = 0.4                                # mcc.lwpr.w_gen = ... → p.lwpr.w_gen = ...
    mcc = mcnn.cerebellum.Circuit(p)

    # A toy forward model to learn: the velocity a joint reaches, from the commanded velocity and torque.
    dt, t = 0.02, 0.0
    err_window = []
    for k in range(args.ticks):
        t = k * dt
        qdot_r = 0.5 * np.sin(2 * np.pi * 0.25 * t + np.arange(N))
        tau = 0.3 * np.cos(2 * np.pi * 0.25 * t + np.arange(N))
        qdot = 0.8 * qdot_r + 0.2 * tau  # what the plant does
        mossy = np.concatenate([qdot_r, tau])
        prediction = mcc.x_dcn.copy()     # the circuit's output of the last tick
        e = qdot - (qdot_r + prediction)  # what the forward model should still add
        errors = np.stack([e * dt, e], axis=1)  # channels: a position-like and a velocity error
        mcc.tick(mossy, qdot, errors)     # mcc.step(...) → Circuit.tick(...)
        err_window.append(np.abs(e).mean())
        if (k + 1) % (args.ticks // 4) == 0:
            print(f"tick {k + 1:6d}: mean |e| over the last quarter {np.mean(err_window):.4f}; "
                  f"granular x_pf = {np.round(mcc.x_pf, 3)}, "
                  f"w_iodcn[0] = {mcc.w_iodcn[0]}, receptive fields {list(mcc.units)}")
            err_window.clear()


if __name__ == "__main__":
    main()
