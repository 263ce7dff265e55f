"""Cost of one evaluation of the full torpedo plant against the diagonal plant (issue 21).

Each right-hand side is called N times (default 1e6) inside a compiled loop, at states
that change a little on every call (so that nothing is hoisted), and the loop's CPU time
(time.process_time) divided by N is reported, best of --repeat runs, the kinds
interleaved. The diagonal plant is `plants.diagonal.plant_rhs_current` (in a current; its
caller computes the trigonometric functions and J1 first, which this loop does too) and
`plants.diagonal.plant_rhs_trig` (still water) with configs/vehicles/remus100.yaml; the full plant
`plants.torpedo.torpedo_rhs` with configs/vehicles/remus100-fossen.yaml, in a current.

    PYTHONPATH=<tree> nice -n 10 python <tree>/benchmarks/bench_torpedo_rhs.py [--n 1000000] [--repeat 5]
"""

from __future__ import annotations

import argparse
import math
import time
from pathlib import Path

import numpy as np
from numba import njit

from auvpf.config import load_vehicle
from auvpf.plants import diagonal as V, torpedo as T
from auvpf.plants.kinematics import j1_trig

ROOT = Path(__file__).resolve().parents[1]


@njit(cache=True)
def loop_torpedo(tp, n, x, applied, tau_e, cur, dx, tau):
    acc = 0.0
    for k in range(n):
        x[6] = 1.5 + 1e-9 * k
        T.torpedo_rhs(tp, x, applied, tau_e, cur, dx, tau)
        acc += dx[6] + dx[11]
    return acc


@njit(cache=True)
def loop_diagonal_current(vp, n, x, tau_e, cur, dx):
    acc = 0.0
    for k in range(n):
        x[6] = 1.5 + 1e-9 * k
        cf, sf = math.cos(x[3]), math.sin(x[3])
        ct, st = math.cos(x[4]), math.sin(x[4])
        R = j1_trig(cf, sf, ct, st, math.cos(x[5]), math.sin(x[5]))
        V.plant_rhs_current(vp, x, (cf, sf, ct, st), R, (20.0, 0.1, 0.5, -0.3), tau_e, cur, dx)
        acc += dx[6] + dx[11]
    return acc


@njit(cache=True)
def loop_diagonal(vp, n, x, tau_e, dx):
    acc = 0.0
    for k in range(n):
        x[6] = 1.5 + 1e-9 * k
        cf, sf = math.cos(x[3]), math.sin(x[3])
        ct, st = math.cos(x[4]), math.sin(x[4])
        R = j1_trig(cf, sf, ct, st, math.cos(x[5]), math.sin(x[5]))
        V.plant_rhs_trig(vp, x, cf, sf, ct, st, R, (20.0, 0.1, 0.5, -0.3), tau_e, dx)
        acc += dx[6] + dx[11]
    return acc


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--n", type=int, default=1_000_000)
    ap.add_argument("--repeat", type=int, default=5)
    args = ap.parse_args()
    tp = T.build_torpedo(load_vehicle(ROOT / "configs" / "vehicles" / "remus100-fossen.yaml"))
    vp = V.pack_vehicle(load_vehicle(ROOT / "configs" / "vehicles" / "remus100.yaml"))
    x = np.array([1.0, 2.0, 3.0, 0.05, 0.1, 0.7, 1.5, 0.05, 0.02, 0.01, 0.02, 0.05, 0.05, -0.03, 1200.0])
    applied = (0.05, -0.03, 1200.0)
    tau_e, dx, tau = np.zeros(6), np.zeros(15), np.zeros(7)
    cur = np.zeros(9)
    cur[0], cur[1] = 0.2, -0.1
    kinds = {
        "torpedo_rhs (full, current)": lambda n: loop_torpedo(tp, n, x.copy(), applied, tau_e, cur, dx, tau),
        "plant_rhs_current (diagonal)": lambda n: loop_diagonal_current(vp, n, x.copy(), tau_e, cur, dx),
        "plant_rhs_trig (diagonal, still)": lambda n: loop_diagonal(vp, n, x.copy(), tau_e, dx),
    }
    for f in kinds.values():
        f(10)  # compile
    best = {k: math.inf for k in kinds}
    for _ in range(args.repeat):
        for k, f in kinds.items():
            t0 = time.process_time()
            f(args.n)
            best[k] = min(best[k], (time.process_time() - t0) / args.n)
    for k, v in best.items():
        print(f"{k:34s} {v * 1e9:8.1f} ns/evaluation (CPU, best of {args.repeat})")
    full, diag = best["torpedo_rhs (full, current)"], best["plant_rhs_current (diagonal)"]
    print(f"ratio full / diagonal (current): {full / diag:.2f}")


if __name__ == "__main__":
    main()
