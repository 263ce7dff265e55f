"""Integration: RK4 order, agreement with a scipy reference solution, the plant (13.1)
on simulated trajectories, and convergence onto the helix (section 13.7)."""

import math

import numpy as np
import pytest
from helpers import ce_problem, helix_mission
from scipy.integrate import solve_ivp

from auvpf import controller as C
from auvpf import simulate as S
from auvpf.vehicle import plant_rhs

COL = {name: i for i, name in enumerate(S.TRAJECTORY_COLUMNS)}


def _final_state(p, dt, duration):
    p = p._replace(dt=dt, n_steps=int(round(duration / dt)), every=int(round(duration / dt)))
    res = S.simulate_problem(p)
    assert res.code == 0
    return np.concatenate([res.traj[-1, 1:14], res.est[-1, 1:]])


def test_rk4_order_on_the_closed_loop():
    """Halving the step divides the change of the final state by ~2^4 (RK4 order)."""
    p = ce_problem()
    x1, x2, x3 = (_final_state(p, h, 4.0) for h in (0.02, 0.01, 0.005))
    e1 = np.linalg.norm(x1[:13] - x2[:13])
    e2 = np.linalg.norm(x2[:13] - x3[:13])
    ratio = e1 / e2
    assert 2 ** 3.5 < ratio < 2 ** 4.5, f"observed order {math.log2(ratio):.2f}"


def test_agrees_with_scipy_reference_integration():
    """Our RK4 at 0.01 s against scipy's DOP853 at rtol 1e-11 on the same vector field."""
    p = ce_problem()
    k, xs, xprev, e, ed, F, G, aux, tau_e = S.new_work()

    def f(t, x):
        dx = np.zeros_like(x)
        S.closed_loop_rhs(t, x, C.FOLLOW, p.vp, p.cp, p.pkind, p.pprm, p.bound, p.mu, p.db, p.da, p.dw, p.dph,
                          p.calm, e, ed, F, G, aux, tau_e, dx)  # fmt: skip
        return dx

    ref = solve_ivp(f, (0.0, 6.0), p.x0, method="DOP853", rtol=1e-11, atol=1e-11).y[:, -1]
    ours = _final_state(p, 0.01, 6.0)
    np.testing.assert_allclose(ours[:13], ref[:13], rtol=1e-6, atol=1e-6, err_msg="state at t = 6 s")


def test_trajectory_satisfies_the_plant():
    """Differentiate the simulated eta1, eta2, v1, v2 numerically and compare with (13.1)
    evaluated on the recorded inputs and disturbances (adaptive loop, chapter disturbance).

    From t = 1 s on: in the first ~0.5 s the estimates run into their projection bounds
    and tau_u changes within a single step (docs/controller.md, "Step size"), which a
    central difference of the samples cannot follow."""
    m = helix_mission(duration=6.0, step=0.0005, output_step=0.0005)
    r = S.run(m)
    assert r.status == "ok"
    tr = r.trajectory
    h = 0.0005
    fd = (tr[2:, 1:13] - tr[:-2, 1:13]) / (2 * h)
    vp = S.build_problem(m).vp
    dx = np.zeros(13)
    worst = 0.0
    for i in range(int(1.0 / h), len(tr) - 1, 7):
        row = tr[i]
        plant_rhs(vp, row[1:14], row[COL["tau_u"]], row[COL["tau_p"]], row[COL["tau_q"]], row[COL["tau_r"]],
                  row[COL["tau_Eu"] : COL["tau_Er"] + 1], dx)  # fmt: skip
        scale = 1.0 + np.abs(dx[:12])
        worst = max(worst, float(np.max(np.abs(fd[i - 1] - dx[:12]) / scale)))
    assert worst < 1e-3, f"largest relative mismatch with (13.1): {worst:.2e}"


def test_certainty_equivalent_loop_reproduces_the_reference_figures():
    """With true parameters, no disturbance, no robust terms: d_e = 0.200 m by t = 25 s and
    the tau_u peak of about 2.7e5 N near t = 0.3 s (the issue's reference point)."""
    p = ce_problem()
    p = p._replace(dt=0.01, n_steps=3000, every=10)
    res = S.simulate_problem(p)
    assert res.code == 0
    traj = res.traj
    t = traj[:, 0]
    assert abs(traj[t >= 25.0, COL["d_e"]][0] - 0.2) < 2e-3
    i = np.argmax(np.abs(traj[:, COL["tau_u"]]))
    assert 2.5e5 < traj[i, COL["tau_u"]] < 2.9e5 and 0.2 <= t[i] <= 0.4


@pytest.fixture(scope="module")
def helix_run():
    return S.run(helix_mission())


def test_helix_mission_converges(helix_run):
    """Section 13.7 targets over the last 40 % of the 400 s run."""
    r = helix_run
    assert r.status == "ok", r.reason
    tr = r.trajectory
    steady = tr[tr[:, 0] >= 240.0]
    assert steady[:, COL["d_e"]].max() < 1.0
    for name in ("gamma1", "gamma2", "phi"):
        assert np.abs(steady[:, COL[name]]).max() < 0.1, name
    assert np.all(np.isfinite(tr))


def test_helix_estimates_stay_within_projection_bounds(helix_run):
    p = S.build_problem(helix_run.mission)
    est = helix_run.estimates[:, 1:]
    assert np.all(np.abs(est) <= p.bound + p.mu + 1e-9)


def test_line_path_converges():
    m = helix_mission(duration=120.0)
    from auvpf.config import Line

    m = m.model_copy(update={"path": Line(type="line", start=[-90.0, 0.0, 0.0], end=[0.0, 90.0, 20.0])})
    r = S.run(m)
    assert r.status == "ok", r.reason
    tr = r.trajectory
    assert tr[-1, COL["d_e"]] < 0.5


def test_guard_stops_run_and_keeps_finite_rows():
    """A step far too large for the stiff adaptive loop: the run stops, rows stay finite."""
    m = helix_mission(duration=10.0, step=0.01, output_step=0.01)
    r = S.run(m)
    assert r.status == "failed" and "t = " in r.reason and r.guard["code"] == 1
    assert np.all(np.isfinite(r.trajectory)) and len(r.trajectory) >= 2
    assert r.t_end < 10.0
