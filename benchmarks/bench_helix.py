"""Speed of the section 13.7 case: compile (or cache-load) time, microseconds per RK4
step and the real-time factor.

    python benchmarks/bench_helix.py [--repeat N] [--mission missions/helix.yaml]

The first call in a fresh process includes numba's compile, or loading its on-disk
cache (cache=True); later calls are pure simulation. Timing is of the compiled loop
only (auvpf.simulate.simulate_problem), not of file output or plots.
"""

from __future__ import annotations

import argparse
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--mission", default=str(ROOT / "missions" / "helix.yaml"))
    ap.add_argument("--repeat", type=int, default=3)
    args = ap.parse_args()

    t0 = time.perf_counter()
    from auvpf import simulate as S
    from auvpf.config import load_mission

    t_import = time.perf_counter() - t0
    from auvpf.feasibility import prepare

    mission = load_mission(args.mission)
    prob, _ = prepare(S.build_problem(mission), mission)

    t_first = S.simulate_problem(prob._replace(n_steps=10, every=10)).compile_time

    walls = []
    for _ in range(args.repeat):
        res = S.simulate_problem(prob)
        walls.append(res.wall)
        code, n = res.code, res.n
    best = min(walls)
    sim_time = n * prob.dt
    print(f"mission            {mission.name} ({args.mission})")
    print(f"status             {'ok' if code == 0 else f'guard code {code}'} after {n} steps")
    print(f"import             {t_import:.3f} s")
    print(f"first call         {t_first:.3f} s (compile or cache load)")
    print(f"simulated          {sim_time:g} s in {n} RK4 steps of {prob.dt:g} s")
    print(f"wall (best of {args.repeat})  {best:.3f} s")
    print(f"per step           {best / n * 1e6:.2f} us")
    print(f"real-time factor   {sim_time / best:.0f}x")


if __name__ == "__main__":
    main()
