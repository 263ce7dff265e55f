"""Sampled-data control on measured states (issue 22, docs/controller.md section 11): the
figures of the docs, measured on the shipped code.

    python benchmarks/bench_sensing.py speed MISSION [--rate 20] [--repeat 3]
    python benchmarks/bench_sensing.py minrate MISSION [--controller C] [--rates 50,20,10,5,2,1]
    python benchmarks/bench_sensing.py grid MISSION [--controllers do_pan,alos_pid] [--rates 10,20,50]
                                       [--presets survey_grade,low_cost] [--seeds 1,2,3] [--delay 0.05]
    python benchmarks/bench_sensing.py drift MISSION [--controller C] [--preset P] [--seed S]
                                       [--duration 3600] [--rate 20] [--delay 0.05] [--no-projection]
                                       [--set gain=value ...]

``speed``: wall time of the compiled loop (best of ``--repeat``, after a first call that
compiles or loads the cache) of the continuous run and of the sampled one without noise
at ``--rate``. ``minrate``: the steady distance to the path at each rate, no noise, delay
0. ``grid``: each controller at each rate under each preset and seed (common random
numbers: the same seed gives every controller the same noise). ``drift``: a long run and
the estimates over it: how many end on the edge of the projection set or beyond it,
their largest value over the set's half-width omega_M + mu, and the largest trend
(slope of a least-squares line over t >= 600 s, in half-widths per hour); with
``--no-projection`` the bounds are made so wide that neither (13.52) nor the clip acts.

Each run prints one JSON line: status, the end time, the steady (last 40 %) maxima of the
true and the believed distance to the path, of d_e and |phi|, and the wall time.
"""

from __future__ import annotations

import argparse
import json
import sys
from pathlib import Path

import numpy as np

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT))

from auvpf.config import Sensing, load_mission, with_controller  # noqa: E402
from auvpf.report.summary import summarise  # noqa: E402
from auvpf.run import simulate  # noqa: E402
from auvpf.run.feasibility import prepare  # noqa: E402
from auvpf.run.problem import build_problem  # noqa: E402


def mission(path, controller=None, duration=None, sensing=None, sets=()):
    m = load_mission(path)
    if controller:
        m = with_controller(m, controller)[0]
    if duration:
        m = m.model_copy(update={"simulation": m.simulation.model_copy(update={"duration": float(duration)})})
    upd = {}
    for kv in sets:  # --set key=value, a list as v1/v2/v3
        key, val = kv.split("=")
        upd[key] = [float(v) for v in val.split("/")] if "/" in val else float(val)
    if upd:
        m = m.model_copy(update={"gains": m.gains.model_copy(update=upd)})
    return m.model_copy(update={"sensing": None if sensing is None else Sensing(**sensing)})


def line(r, extra):
    s = summarise(r)
    st = s["steady"]
    out = {"status": s["status"], "reason": s["reason"][:80], "t_end": s["t_end"],
           "dist_max": st["dist_path_max"], "dist_mean": st["dist_path_mean"],
           "believed_max": st.get("dist_path_believed_max"), "de_max": st["d_e_max"], "phi_max": st["phi_abs_max"],
           "converged": s["converged"], "wall_s": round(r.wall_time_s, 3), **extra}  # fmt: skip
    print(json.dumps(out), flush=True)
    return out


def cmd_speed(a):
    m = mission(a.mission, a.controller)
    sampled = m.model_copy(update={"sensing": Sensing(control_rate=a.rate)})
    for label, mm in (("continuous", m), (f"{a.rate:g} Hz", sampled)):
        simulate.run(mm)  # compile or load the cache
        walls = [simulate.run(mm).wall_time_s for _ in range(a.repeat)]
        print(json.dumps({"run": label, "wall_best_s": round(min(walls), 4), "walls": [round(w, 4) for w in walls]}))


def cmd_minrate(a):
    m = mission(a.mission, a.controller, a.duration)
    for rate in a.rates:
        line(simulate.run(m.model_copy(update={"sensing": Sensing(control_rate=rate)})), {"rate": rate})


def cmd_grid(a):
    for preset in a.presets:
        for rate in a.rates:
            for c in a.controllers:
                for seed in a.seeds:
                    sens = {"preset": preset, "control_rate": rate, "delay": a.delay, "seed": seed}
                    r = simulate.run(mission(a.mission, c, a.duration, sens, a.set))
                    line(r, {"controller": c, "preset": preset, "rate": rate, "seed": seed, "delay": a.delay})


def cmd_drift(a):
    sens = {"control_rate": a.rate, "delay": a.delay, "seed": a.seed}
    if a.preset:
        sens["preset"] = a.preset
    m = mission(a.mission, a.controller, a.duration, sens, a.set)
    prob, _ = prepare(build_problem(m), m)
    half = prob.bound + prob.mu
    if a.no_projection:  # so wide that neither 13.52 nor the clip ever acts
        prob = prob._replace(bound=np.full_like(prob.bound, 1e150), mu=np.full_like(prob.mu, 1.0))
    res = simulate.simulate_problem(prob)
    est, t = res.est[:, 1:], res.est[:, 0]
    n = len(half)
    rel = np.abs(est[:, :n]) / half
    late = t >= 600.0
    trend = 0.0
    if late.sum() > 10:
        tt = t[late] - t[late].mean()
        slopes = (tt @ (est[late, :n] - est[late, :n].mean(axis=0))) / (tt @ tt) / half * 3600.0
        trend = float(np.abs(slopes).max())
    out = {"code": int(res.code), "t_end": float(t[-1]), "n_est": n, "max_rel_end": float(rel[-1].max()),
           "max_rel": float(rel.max()), "on_edge_end": int((rel[-1] >= 0.999).sum()),
           "outside_end": int((rel[-1] > 1.0 + 1e-9).sum()), "trend_per_h": trend, "wall_s": round(res.wall, 2),
           "controller": m.controller, "preset": a.preset, "seed": a.seed,
           "projection": not a.no_projection}  # fmt: skip
    if res.code == 0:  # the distances, as summary.json has them
        r = simulate.run(m) if not a.no_projection else None
        if r is not None:
            s = summarise(r)["steady"]
            out.update(dist_max=s["dist_path_max"], believed_max=s.get("dist_path_believed_max"))
    print(json.dumps(out), flush=True)


def main(argv=None):
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    sub = p.add_subparsers(dest="cmd", required=True)

    def floats(s):
        return [float(v) for v in s.split(",")]

    for name in ("speed", "minrate", "grid", "drift"):
        q = sub.add_parser(name)
        q.add_argument("mission")
        q.add_argument("--controller", default=None)
        q.add_argument("--duration", type=float, default=None)
        q.add_argument("--rate", type=float, default=20.0)
        q.add_argument("--repeat", type=int, default=3)
        q.add_argument("--rates", type=floats, default=[50.0, 20.0, 10.0, 5.0, 2.0, 1.0])
        q.add_argument("--controllers", type=lambda s: s.split(","), default=["do_pan", "alos_pid"])
        q.add_argument("--presets", type=lambda s: s.split(","), default=["survey_grade", "low_cost"])
        q.add_argument("--preset", default=None)
        q.add_argument("--seeds", type=lambda s: [int(v) for v in s.split(",")], default=[1, 2, 3])
        q.add_argument("--seed", type=int, default=1)
        q.add_argument("--delay", type=float, default=0.05 if name in ("grid", "drift") else 0.0)
        q.add_argument("--no-projection", action="store_true")
        q.add_argument("--set", action="append", default=[])
    a = p.parse_args(argv)
    if a.cmd == "drift" and a.duration is None:
        a.duration = 3600.0
    {"speed": cmd_speed, "minrate": cmd_minrate, "grid": cmd_grid, "drift": cmd_drift}[a.cmd](a)


if __name__ == "__main__":
    main()
