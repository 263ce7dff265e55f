"""Issue 11, the core's share: exact peak figures over every integration step, the guard
against a diverging closed loop, reporting memory, the batch scheduler and its workers,
corrupt resume files and over-long scenario names. Quick by design: every case takes at
most a few seconds; the slow measurements are in benchmarks/bench_memory.py."""

from __future__ import annotations

import math

import numpy as np
import pytest
import yaml

from auvpf import report
from auvpf import simulate as S
from auvpf.config import load_mission
from helpers import ROOT, helix_mission

COL = {c: i for i, c in enumerate(S.TRAJECTORY_COLUMNS)}


def _peaks_of(result) -> dict:
    s = report.summarise(result)
    return {k: s[k] for k in ("steady", "max_abs_tau", "tau_u_peak", "peak_times_s")}


# --------------------------------------------------------------------------- exact peaks
def test_peaks_are_the_same_at_any_output_step_rk4():
    """The issue's case: the helix, RK4 at 0.0005 s, 20 s. The saved samples at output_step
    5 s miss the tau_u peak (2756 N of 3.58e5 N) and d_e_max; the figures kept over every
    step do not: identical, bit for bit, to those at output_step = step."""
    dense = S.run(helix_mission(step=0.0005, duration=20.0, output_step=0.0005))
    sparse = S.run(helix_mission(step=0.0005, duration=20.0, output_step=5.0))
    assert dense.status == sparse.status == "ok"
    assert len(sparse.trajectory) == 5 and len(dense.trajectory) == 40001
    assert _peaks_of(dense) == _peaks_of(sparse)
    got = _peaks_of(dense)
    # with a sample at every step, the extremes are those of the samples
    tr, t = dense.trajectory, dense.trajectory[:, 0]
    k = int(np.argmax(np.abs(tr[:, COL["tau_u"]])))
    assert got["max_abs_tau"]["tau_u"] == abs(tr[k, COL["tau_u"]]) > 3.5e5
    assert got["tau_u_peak"] == {"value": tr[k, COL["tau_u"]], "t": t[k]}
    for name in ("tau_p", "tau_q", "tau_r"):
        j = int(np.argmax(np.abs(tr[:, COL[name]])))
        assert got["max_abs_tau"][name] == abs(tr[j, COL[name]]) and got["peak_times_s"][name] == t[j]
    win = t >= 12.0 - 1e-9 * 12.0
    assert got["steady"]["d_e_max"] == np.max(tr[win, COL["d_e"]]) == pytest.approx(0.5086, abs=1e-4)
    for name in ("gamma1", "gamma2", "phi"):
        assert got["steady"][f"{name}_abs_max"] == np.max(np.abs(tr[win, COL[name]]))
    # d_e_mean: the trapezoidal time average over every step of the window
    trap = np.trapezoid if hasattr(np, "trapezoid") else np.trapz
    mean = trap(tr[win, COL["d_e"]], t[win]) / (t[win][-1] - t[win][0])
    assert got["steady"]["d_e_mean"] == pytest.approx(mean, rel=1e-12)
    # the sparse samples alone would have said otherwise
    assert np.max(np.abs(sparse.trajectory[:, COL["tau_u"]])) < 0.01 * got["max_abs_tau"]["tau_u"]


def test_peaks_agree_across_output_steps_bs3():
    """Adaptive steps end on every sample time, so the step sequences differ with the
    output step: the extremes agree to the integrator's tolerance (rtol 1e-6)."""
    a = _peaks_of(S.run(helix_mission(duration=20.0, output_step=0.001)))
    b = _peaks_of(S.run(helix_mission(duration=20.0, output_step=5.0)))
    for group in ("max_abs_tau", "steady"):
        for key, va in a[group].items():
            assert b[group][key] == pytest.approx(va, rel=2e-3), (group, key)
    assert b["tau_u_peak"]["t"] == pytest.approx(a["tau_u_peak"]["t"], abs=2e-3)


def test_waypoint_closest_approach_is_over_every_step(tmp_path):
    """The closest approach to each waypoint is the minimum over every step: saved every
    0.002 s (every step) the samples give the same minimum; saved every 20 s they cannot."""
    base = load_mission(ROOT / "missions" / "waypoints.yaml")

    def run(out):
        sim = base.simulation.model_copy(update={"duration": 200.0, "output_step": out})
        return S.run(base.model_copy(update={"simulation": sim}))

    dense, sparse = run(0.002), run(20.0)
    from auvpf.missions import mission_path, waypoint_metrics

    wd, ws = waypoint_metrics(dense)["waypoints"], waypoint_metrics(sparse)["waypoints"]
    assert wd == ws
    # the same figure from the dense samples, as the window rule says
    tr = dense.trajectory
    s_wp = mission_path(base).s_waypoints
    pts = np.asarray(base.waypoints.points)
    for i, w in enumerate(wd):
        lo = s_wp[i - 1] if i > 0 else -np.inf
        hi = s_wp[i + 1] if i + 1 < len(pts) else np.inf
        sel = np.flatnonzero((tr[:, COL["s"]] >= lo) & (tr[:, COL["s"]] <= hi))
        if not len(sel):
            assert w["closest_approach"] is None
            continue
        d = np.linalg.norm(tr[sel][:, [COL["x"], COL["y"], COL["z"]]] - pts[i], axis=1)
        j = int(np.argmin(d))
        assert w == {"index": i, "closest_approach": d[j], "t": tr[sel[j], 0]}
    reached = [w for w in wd if w["closest_approach"] is not None]
    assert len(reached) >= 3 and reached[1]["closest_approach"] < 2.0


# --------------------------------------------------------------------------- divergence
def test_a_diverging_run_stops_while_the_state_is_still_near_the_vehicle(tmp_path):
    """Waypoints (0,0,0), (50,0,0), (0,0,0) at radius 0: the path reverses, the loop diverges
    at the reversal. The run stops on the rate limit (code 11) with the vehicle still near
    the waypoints, instead of running on to x = -6e6 m."""
    data = yaml.safe_load((ROOT / "missions" / "waypoints.yaml").read_text())
    data["vehicle"] = str(ROOT / "configs" / "vehicles" / "stand-in.yaml")
    data["gains"] = str(ROOT / "configs" / "gains" / "stand-in.yaml")
    data["waypoints"].update(points=[[0, 0, 0], [50, 0, 0], [0, 0, 0]], radius=0.0)
    data["initial"]["position"] = [-5.0, -1.0, -1.0]
    data["simulation"]["duration"] = 60.0
    path = tmp_path / "rev.yaml"
    path.write_text(yaml.safe_dump(data))
    r = S.run(load_mission(path))
    assert r.status == "failed" and r.guard["code"] in (10, 11), r.reason
    assert "exceeded" in r.reason and "the closed loop diverges" in r.reason
    assert r.guard["rate"] > S.RATE_LIMIT or r.guard["speed"] > S.SPEED_LIMIT
    assert np.all(np.isfinite(r.trajectory))
    assert np.max(np.abs(r.trajectory[:, COL["x"] : COL["z"] + 1])) < 100.0, "stopped near the waypoints"
    assert math.isfinite(r.t_end) and 30.0 < r.t_end < 60.0
