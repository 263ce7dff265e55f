"""Throughput of ``auvpf batch``: runs per second of a Monte Carlo of the helix mission,
in local worker processes and on a Dask LocalCluster (127.0.0.1), with the same suite and
seed, and whether the two give the same results.csv byte for byte.

    python benchmarks/bench_batch.py [--runs 100] [--duration S] [--workers 2] [--no-dask]
                                     [--no-plots] [--mission missions/helix.yaml]

The default is the issue's case: 100 runs of the mission at its own duration (400 s for the
helix, with its adaptive bs3 steps), with the chapter's dispersion (plant parameters within
+-15 %, disturbance amplitudes within +-15 % and random phases, initial pose sigma 5 m and
0.05 rad; as suites/robustness.yaml). Runs that fail stop early and are faster, so the
number of runs that finished ok is printed too. Wall times are of the whole batch as
``auvpf batch`` runs it: suite validation (one short probe run), worker start-up (each
worker imports auvpf and loads numba's cache once), the runs, results.csv, the JUnit file
and, unless --no-plots, the figures; the Dask cluster is started before the clock, as an
existing cluster would be. "run wall" is the sum of the runs' own times.

Needs dask.distributed for the Dask part (pip install '.[distributed]').
"""

from __future__ import annotations

import argparse
import csv
import json
import tempfile
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]

SUITE = """\
name: bench
scenarios:
  - name: mc
    mission: {mission}
    overrides: {overrides}
    runs: {runs}
    seed: 2024
    dispersion:
      parameter_spread: 0.15
      disturbance_amplitude_spread: 0.15
      disturbance_phase: true
      position_sigma: 5.0
      attitude_sigma: 0.05
"""


def report(label: str, wall: float, out: Path) -> None:
    from auvpf import batch

    runs = [json.loads(line) for line in (out / batch.SERIES_FILE).read_text().splitlines()]
    with open(out / batch.RESULTS_FILE, encoding="utf-8") as fh:
        rows = list(csv.DictReader(fh))
    ok = sum(r["status"] == "ok" for r in rows)
    simulated = sum(float(r["t_end"] or 0.0) for r in rows)
    run_wall = sum(float(r["wall_time_s"]) for r in runs)
    print(f"{label:<22} {len(rows)} runs in {wall:7.2f} s = {len(rows) / wall:6.3f} runs/s "
          f"({ok} ok; {simulated:.0f} s simulated, {simulated / wall:.0f} x real time; "
          f"run wall {run_wall:.1f} s)")  # fmt: skip


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--mission", default=str(ROOT / "missions" / "helix.yaml"))
    ap.add_argument("--runs", type=int, default=100)
    ap.add_argument("--duration", type=float, default=None, help="s; default: the mission's")
    ap.add_argument("--workers", type=int, default=2)
    ap.add_argument("--no-dask", action="store_true")
    ap.add_argument("--no-plots", action="store_true")
    args = ap.parse_args()

    from auvpf import batch
    from auvpf.config import load_mission

    mission = Path(args.mission).resolve()
    duration = args.duration or load_mission(mission).simulation.duration
    overrides = f"{{simulation: {{duration: {duration!r}}}}}"
    with tempfile.TemporaryDirectory(prefix="bench_batch.") as tmp:
        tmp = Path(tmp)
        suite = tmp / "suite.yaml"
        suite.write_text(SUITE.format(mission=mission.as_posix(), overrides=overrides, runs=args.runs))
        print(f"mission                {mission} for {duration:g} s, {args.runs} runs, {args.workers} workers, "
              f"plots {'off' if args.no_plots else 'on'}")  # fmt: skip

        t0 = time.perf_counter()
        batch.run_suite(suite, tmp / "local", workers=args.workers, plots=not args.no_plots)
        report("local processes", time.perf_counter() - t0, tmp / "local")

        if args.no_dask:
            return
        try:
            import distributed
        except ImportError:
            print("dask                   skipped: dask.distributed is not installed")
            return
        with distributed.LocalCluster(n_workers=args.workers, threads_per_worker=1, processes=True,
                                      host="127.0.0.1", dashboard_address=None) as cluster:  # fmt: skip
            t0 = time.perf_counter()
            batch.run_suite(suite, tmp / "dask", scheduler=cluster.scheduler_address, plots=not args.no_plots)
            wall = time.perf_counter() - t0
        report("dask LocalCluster", wall, tmp / "dask")
        same = (tmp / "local" / batch.RESULTS_FILE).read_bytes() == (tmp / "dask" / batch.RESULTS_FILE).read_bytes()
        print(f"results.csv            {'identical' if same else 'DIFFERENT'} (local vs Dask)")


if __name__ == "__main__":
    main()
