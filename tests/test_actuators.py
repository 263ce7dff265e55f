"""The actuators (issue 13 item 3): limits, rate limits, lags, speed-scaled fin moments,
the saturation figures of summary.json, the anti-windup and the mission key's messages."""

from __future__ import annotations

import json
import math
import subprocess
import sys

import numpy as np
import pytest

from auvpf.actuators.limited import A_EX, A_UF, A_W, AW_BAND, AW_FREE, SIGMA_TINY, flush_filters
from auvpf.config import Actuators, ConfigError, load_mission
from auvpf.config.actuators import AW_TIME, RATE_ONLY_LAG
from auvpf.config.current import ConstantCurrent
from auvpf.controllers.do_pan.parameters import N1, N2, N3, NTH
from auvpf.controllers.errors import RJ
from auvpf.controllers.interface import AVT1, AVT3, TURN
from auvpf.controllers.projection import proj
from auvpf.core.closed_loop import evaluate
from auvpf.core.output import NPK, P_SAT, P_SAT_FLAG, P_SAT_LONG, P_SAT_RUN, P_SAT_T, saturation_account
from auvpf.core.records import Steps
from auvpf.integrators.fixed import integrate
from auvpf.integrators.tableaus import RK4
from auvpf.layout import N_G_ROW, N_ROW, N_SHARED, NX, TRAJECTORY_COLUMNS, X_TH
from auvpf.plants.kinematics import body_current
from auvpf.run import simulate
from auvpf.run.feasibility import prepare
from auvpf.run.problem import build_problem
from auvpf.run.simulate import _buffers, simulate_problem
from helpers import ROOT, helix_mission
from mission_files import helix_text, write_mission

COL = {c: i for i, c in enumerate(TRAJECTORY_COLUMNS)}
TAUS = ("tau_u", "tau_p", "tau_q", "tau_r")


def with_actuators(mission, **spec):
    return mission.model_copy(update={"actuators": Actuators(**spec)})


def run(mission):
    return simulate.run(mission)


# ------------------------------------------------------------------ the layout and the key
def test_command_columns_follow_dist_path():
    i = TRAJECTORY_COLUMNS.index("dist_path")
    assert TRAJECTORY_COLUMNS[i + 1 : i + 8] == (
        "current_x",
        "current_y",
        "current_z",
        "tau_u_cmd",
        "tau_p_cmd",
        "tau_q_cmd",
        "tau_r_cmd",
    )


def test_no_key_no_states_and_empty_key_bit_identical():
    """Without the key x is as before (NX) and the kinds ideal; an actuators section with
    no limits gives the same trajectory and estimates bit for bit (and no states)."""
    m = helix_mission(duration=3.0)
    p = build_problem(m)
    assert p.x0.shape == (NX,) and p.act.offset == -1 and p.kinds.actuators == 0
    a, b = run(m), run(with_actuators(m))
    assert build_problem(with_actuators(m)).x0.shape == (NX,)
    assert np.array_equal(a.trajectory, b.trajectory) and np.array_equal(a.estimates, b.estimates)
    cmd = [COL[f"{n}_cmd"] for n in TAUS]
    assert np.array_equal(a.trajectory[:, cmd], a.trajectory[:, [COL[n] for n in TAUS]])
    assert "saturation" not in a.peaks and b.peaks["saturation"]["tau_u"]["fraction"] == 0.0


# ------------------------------------------------------------------ limits
LIMITS = {"tau_u": {"max": 2000.0}, "tau_p": {"max": 20.0, "min": -10.0}, "tau_q": {"max": 100.0},
          "tau_r": {"max": 100.0}}  # fmt: skip


def test_magnitude_limits_hold_at_every_sample_and_step():
    res = run(with_actuators(helix_mission(duration=20.0), **LIMITS))
    assert res.status == "ok", res.reason
    tr, pk = res.trajectory, res.peaks
    for n, lim in LIMITS.items():
        hi, lo = lim["max"], lim.get("min", -lim["max"])
        applied, cmd = tr[:, COL[n]], tr[:, COL[f"{n}_cmd"]]
        assert applied.max() <= hi and applied.min() >= lo, n
        assert np.array_equal(applied, np.clip(cmd, lo, hi)), f"{n}: algebraic, clip(command)"
        assert pk["max_abs_tau"][n] <= max(hi, -lo), f"{n}: over every accepted step"
        assert pk["max_abs_tau_cmd"][n] > max(hi, -lo), f"{n}: the commands go beyond (the test bites)"
        assert 0.0 < pk["saturation"][n]["fraction"] < 1.0


def test_rate_limit_holds_on_the_applied_input():
    rates = {"tau_u": 3000.0, "tau_q": 80.0, "tau_r": 80.0}
    spec = {n: {"rate": r} for n, r in rates.items()}
    spec["tau_u"]["max"] = 4000.0
    res = run(with_actuators(helix_mission(duration=2.0, output_step=0.01), **spec))
    assert res.status == "ok", res.reason
    tr = res.trajectory
    dt = np.diff(tr[:, 0])
    for n, r in rates.items():
        slope = np.abs(np.diff(tr[:, COL[n]])) / dt
        assert slope.max() <= r * (1.0 + 1e-9), n
        assert slope.max() > 0.99 * r, f"{n}: the rate limit is reached (the test bites)"
        assert res.peaks["saturation"][n]["fraction"] > 0.0
    assert build_problem(with_actuators(helix_mission(), **spec)).act.inv_tc[0] == 1.0 / RATE_ONLY_LAG


def test_lag_step_response_is_first_order():
    """In the section 13.5 turn the surge command is 0: an applied tau_u started at
    1000 N decays as 1000 exp(-t/T), the analytic first-order step response."""
    T = 0.5
    m = with_actuators(load_mission(ROOT / "missions" / "helix-turn-first.yaml"), tau_u={"time_constant": T})
    m = m.model_copy(update={"simulation": m.simulation.model_copy(update={"duration": 2.0, "output_step": 0.05})})
    prob, _ = prepare(build_problem(m), m)
    assert prob.phase0 == TURN
    off = prob.act.offset
    assert off == NX and prob.x0[off] == 0.0, "starts at the first command: 0 in the turn"
    assert prob.act.aw_offset == -1, "no limit: no anti-windup states"
    x0 = prob.x0.copy()
    x0[off] = 1000.0
    res = simulate_problem(prob._replace(x0=x0))
    tr = res.traj
    turn = tr[:, COL["phase"]] == TURN
    assert turn.sum() > 20
    assert np.all(tr[turn, COL["tau_u_cmd"]] == 0.0)
    t = tr[turn, 0]
    assert np.allclose(tr[turn, COL["tau_u"]], 1000.0 * np.exp(-t / T), rtol=1e-4, atol=1e-3)


def test_lag_and_rate_follow_their_law_along_a_run():
    """tau' = clip((sat(cmd) - tau)/T, -R, R) by central differences of the saved samples."""
    T, R = 0.3, 5000.0
    res = run(with_actuators(helix_mission(duration=6.0, output_step=0.002),
                             tau_u={"max": 3000.0, "time_constant": T, "rate": R}))  # fmt: skip
    tr = res.trajectory
    t, a, c = tr[:, 0], tr[:, COL["tau_u"]], np.clip(tr[:, COL["tau_u_cmd"]], -3000.0, 3000.0)
    deriv = (a[2:] - a[:-2]) / (t[2:] - t[:-2])
    law = np.clip((c[1:-1] - a[1:-1]) / T, -R, R)
    smooth = np.abs(np.diff(np.diff(c))) < 1.0  # away from the kinks of the clip and of the command
    assert smooth.sum() > 1000
    assert np.max(np.abs(deriv - law)[smooth]) < 0.02 * R


@pytest.mark.parametrize("current", [None, [0.0, 0.8, 0.0]])
def test_speed_scaled_moment_limits(current):
    """The moment limits scale with the square of the surge speed through the water."""
    u_ref = 3.0
    spec = {"tau_p": {"max": 200.0}, "tau_q": {"max": 200.0}, "tau_r": {"max": 200.0}, "scale_with_speed": u_ref}
    m = helix_mission(duration=20.0)
    if current is not None:  # the chapter's law of s' (13.43), whose run drives the commands beyond the limit
        m = m.model_copy(update={"current": ConstantCurrent(model="constant", velocity=current),
                                 "speed": m.speed.model_copy(update={"s_law": "13.43"})})  # fmt: skip
    res = run(with_actuators(m, **spec))
    tr = res.trajectory
    c = dict(zip(TRAJECTORY_COLUMNS, tr.T, strict=True))
    u_c = (np.cos(c["theta"]) * np.cos(c["psi"]) * c["current_x"] + np.cos(c["theta"]) * np.sin(c["psi"])
           * c["current_y"] - np.sin(c["theta"]) * c["current_z"])  # fmt: skip
    if current is not None:
        assert np.max(np.abs(u_c)) > 0.5, "the current changes the flow over the fins"
    k = ((c["u"] - u_c) / u_ref) ** 2
    for n in ("tau_p", "tau_q", "tau_r"):
        lim = 200.0 * k
        assert np.all(np.abs(tr[:, COL[n]]) <= lim * (1 + 1e-12)), n
        assert np.any(np.abs(tr[:, COL[f"{n}_cmd"]]) > lim), f"{n}: commands beyond the scaled limit"
    assert np.any(k > 1.5) and np.any(k < 0.5), "the limit scales both ways on this run"
    assert res.peaks["saturation"]["tau_u"]["fraction"] == 0.0, "tau_u is not scaled (and has no limit)"


def test_the_fins_flow_is_the_plants_relative_surge_speed():
    """The flow speed over the fins (work.act[A_UF], which scales their limits) is u - u_c
    with u_c the surge entry of the body-frame current the plant meets
    (vehicle.body_current, docs/controller.md section 8): exactly, at a state where the
    vehicle is rolled, pitched and yawed in a current with a vertical part."""
    m = with_actuators(helix_mission(duration=1.0), tau_r={"max": 5.0}, scale_with_speed=2.0)
    m = m.model_copy(update={"current": ConstantCurrent(model="constant", velocity=[0.3, -0.6, 0.2])})
    prob = build_problem(m)
    x = prob.x0.copy()
    x[3:12] = (0.2, -0.3, 0.9, 1.7, 0.1, -0.1, 0.05, -0.05, 0.05)
    ev = evaluate(prob, 0.5, x)
    nuc, _ = body_current(ev.current, ev.e[RJ : RJ + 9], x[9], x[10], x[11], ev.dx[2])
    assert abs(nuc[0]) > 0.2, "the current has a surge part at this attitude"
    assert ev.act[A_UF] == x[6] - nuc[0]
    # independently: u_c is V_c along the body x axis, the first column of J1 (13.2),
    # (c_theta c_psi, c_theta s_psi, -s_theta) in NED, whatever the roll
    theta, psi, (vx, vy, vz) = x[4], x[5], (0.3, -0.6, 0.2)
    u_c = math.cos(theta) * math.cos(psi) * vx + math.cos(theta) * math.sin(psi) * vy - math.sin(theta) * vz
    assert ev.act[A_UF] == pytest.approx(x[6] - u_c, abs=1e-14)
    limit = 5.0 * (ev.act[A_UF] / 2.0) ** 2
    assert abs(ev.tau[3]) > limit and ev.tau_applied[3] == math.copysign(limit, ev.tau[3])


def test_turn_first_with_speed_scaled_fins_stops_with_its_reason():
    m = with_actuators(load_mission(ROOT / "missions" / "helix-turn-first.yaml"),
                       tau_r={"max": 500.0}, scale_with_speed=2.0)  # fmt: skip
    res = run(m)
    assert res.status == "failed" and res.guard["code"] == 12
    assert res.reason.startswith("the turn of section 13.5 stalled: the surge is off and at |u| below 0.2 m/s")
    assert res.t_end == 0.0, "it starts at rest: no moment at all"


# ------------------------------------------------------------------ saturation figures
def test_saturation_accounting_on_a_known_sequence():
    """Flags at 1 over [1, 3) and [5, 6) of a run to t = 10 with uneven steps: 3 s at a
    limit (0.3 of the run), the longest stretch 2 s; a second input at a limit to the end."""
    t = np.array([0.0, 0.5, 1.0, 1.7, 2.2, 3.0, 4.0, 5.0, 5.5, 6.0, 8.0, 10.0])
    f = np.zeros((t.size, 4))
    f[(t >= 1.0) & (t < 3.0), 0] = 1.0
    f[(t >= 5.0) & (t < 6.0), 0] = 1.0
    f[t >= 4.0, 1] = 1.0
    pk = np.full(NPK, -1.0)
    pk[P_SAT : P_SAT + 4] = pk[P_SAT_LONG : P_SAT_LONG + 4] = pk[P_SAT_FLAG : P_SAT_FLAG + 4] = 0.0
    pk[P_SAT_RUN : P_SAT_RUN + 4] = pk[P_SAT_T] = math.nan
    saturation_account(t, f, pk)
    saturation_account(t[-1:], f[-1:], pk)  # a state counted twice changes nothing
    assert pk[P_SAT] == pytest.approx(3.0) and pk[P_SAT_LONG] == pytest.approx(2.0)
    assert pk[P_SAT + 1] == pytest.approx(6.0) and pk[P_SAT_LONG + 1] == pytest.approx(6.0)
    assert pk[P_SAT + 2] == 0.0 and pk[P_SAT_LONG + 2] == 0.0


def test_an_actuator_that_is_off_is_always_at_its_limit():
    res = run(with_actuators(helix_mission(duration=5.0), tau_p={"max": 0.0}))
    sat = res.peaks["saturation"]
    assert np.all(res.trajectory[:, COL["tau_p"]] == 0.0)
    assert sat["tau_p"]["fraction"] == pytest.approx(1.0) and sat["tau_p"]["longest_s"] == pytest.approx(5.0)
    assert sat["tau_u"] == {"fraction": 0.0, "longest_s": 0.0, "at_end": False}


# ------------------------------------------------------------------ anti-windup
def test_anti_windup_freezes_exactly_the_saturated_loops_estimates():
    """tau_q far beyond its limit, the others free: the estimates of row 1 (pitch) of F and
    G are frozen, the shared theta3 entries learn from rows 0 and 2 only (13.60 without
    row 1), and nothing else changes; with tau_u also at its limit theta1, theta2 stop."""
    m = helix_mission()
    base = build_problem(with_actuators(m, anti_windup="none", tau_q={"max": 1e-3}))
    frozen = build_problem(with_actuators(m, tau_q={"max": 1e-3}))
    t, x = 0.5, frozen.x0.copy()
    x[6:12] = (1.0, 0.1, -0.1, 0.05, -0.05, 0.05)
    aw = frozen.act.aw_offset
    assert base.act.aw_offset == -1 and aw == NX and x.shape == (NX + 4,), "no lags: 4 filter states"
    assert np.all(x[aw:] == 0.0)
    ev1 = evaluate(frozen, t, x)
    assert abs(ev1.tau[2]) > 1e-3 + AW_BAND, "tau_q beyond its band"
    assert list(ev1.act[A_EX : A_EX + 4]) == [0.0, 0.0, 1.0, 0.0], "saturation measure s"
    assert np.array_equal(ev1.dx[aw:], ev1.act[A_EX : A_EX + 4] / AW_TIME), "sigma' = (s - sigma) / AW_TIME"
    assert list(ev1.act[A_W : A_W + 4]) == [1.0] * 4, "sigma = 0: nothing frozen yet"
    ev0 = evaluate(base, t, x[:NX])
    assert np.array_equal(ev0.dx[:NX], ev1.dx[:NX])
    x[aw + 2] = 0.5 * AW_FREE  # below the threshold: free
    assert list(evaluate(frozen, t, x).act[A_W : A_W + 4]) == [1.0] * 4
    x[aw + 2] = 0.25
    assert list(evaluate(frozen, t, x).act[A_W : A_W + 4]) == [1.0, 1.0, 0.75, 1.0]
    x[aw + 2] = 1.0  # sigma_q = 1: the pitch loop frozen
    ev1 = evaluate(frozen, t, x)
    assert list(ev1.act[A_W : A_W + 4]) == [1.0, 1.0, 0.0, 1.0]
    d0, d1 = ev0.dx[X_TH:NX], ev1.dx[X_TH:NX]
    n12 = N1 + N2
    own = [n12 + N_SHARED + N_ROW + i for i in range(N_ROW)] + [n12 + N3 + N_G_ROW + i for i in range(N_G_ROW)]
    shared = list(range(n12, n12 + N_SHARED))
    assert np.all(d1[own] == 0.0) and np.count_nonzero(d0[own]) > len(own) // 2
    rest = np.setdiff1d(np.arange(NTH), own + shared)
    assert np.array_equal(d0[rest], d1[rest]), "other rows and the surge loop unchanged"
    vt, F, g = ev1.aux[AVT1 : AVT3 + 1], ev1.F, frozen.gains.gamma_theta3
    for i in shared:
        varpi = F[0, i - n12] * vt[0] + F[2, i - n12] * vt[2]
        est = x[X_TH + i]
        want = g * proj(varpi, est, frozen.bound[i], frozen.mu[i])
        assert d1[i] == pytest.approx(want, rel=1e-12, abs=1e-300)
    assert not np.allclose(d0[shared], d1[shared])
    x[aw] = 1.0  # and sigma_u = 1
    d2 = evaluate(frozen, t, x).dx[X_TH:NX]
    assert np.all(d2[:n12] == 0.0) and np.count_nonzero(d0[:n12]) > n12 // 2


def test_a_subnormal_filter_state_counts_as_zero_and_is_flushed():
    """A sigma below the smallest normal float (actuators.SIGMA_TINY) counts as 0 in the
    right-hand side and is set to 0 after every step: left to decay, sigma would reach the
    subnormal floats, where the roundings of the stages hold it and every operation on it
    is slow (docs/controller.md 9.4). Above it nothing changes."""
    prob = build_problem(with_actuators(helix_mission(step=0.0005, duration=1.0), tau_q={"max": 1e6}))
    aw = prob.act.aw_offset
    t, x = 0.5, prob.x0.copy()
    ev0 = evaluate(prob, t, x)
    assert np.all(ev0.act[A_EX : A_EX + 4] == 0.0), "free: sigma' = -sigma / AW_TIME"
    for tiny in (5e-324, 7.4e-322, -1e-310):
        x[aw + 1] = tiny
        assert np.array_equal(evaluate(prob, t, x).dx, ev0.dx), tiny
    x[aw + 1] = 4 * SIGMA_TINY
    assert evaluate(prob, t, x).dx[aw + 1] == -4 * SIGMA_TINY / AW_TIME
    v = np.array([5e-324, -1e-310, 1e-300, 0.5])
    x[aw : aw + 4] = v
    flush_filters(x, prob.act)
    assert list(x[aw : aw + 4]) == [0.0, 0.0, 1e-300, 0.5]
    # one second of steps from sigma = 1e-306, free: exp(-20 t) takes it below 2.2e-308 at
    # t = 0.3 s, and it ends at exactly 0 (the stages alone would hold it subnormal)
    st, out, work = _buffers(prob, prob.n_steps // prob.every + 2, 4)
    st.x[aw : aw + 4] = 1e-306
    code, n, _ = integrate(st, 0, prob.n_steps, 0, Steps(prob.t0, prob.dt, prob.n_steps, prob.every), prob.model,
                           prob.guards, RK4, out, work)  # fmt: skip
    assert (code, n) == (0, prob.n_steps)
    assert list(st.x[aw : aw + 4]) == [0.0] * 4


# ------------------------------------------------------------------ bad input
BAD = [
    ("  tau_u: {time_constant: -0.5}\n", "actuators.tau_u.time_constant: must be > 0 (got -0.5)"),
    ("  tau_q: {max: 100, min: 200}\n", "actuators.tau_q: min 200 is above max 100 (expected min <= max)"),
    ("  tau_r: {max: -5}\n", "actuators.tau_r: min (default -max) 5 is above max -5 (expected min <= max)"),
    ("  tau_p: {rate: 0}\n", "actuators.tau_p.rate: must be > 0 (got 0)"),
    ("  tau_u: {maxx: 3}\n", "actuators.tau_u.maxx: unknown key (did you mean 'max'?)"),
    ("  scale_with_speed: -1\n", "actuators.scale_with_speed: must be > 0 (got -1)"),
    ("  anti_windup: stop\n", "actuators.anti_windup: must be one of 'freeze', 'none' (got 'stop')"),
]


@pytest.mark.parametrize("body, message", BAD)
def test_bad_actuators_are_one_line_messages(tmp_path, body, message):
    text = helix_text(duration=1.0) + "actuators:\n" + body
    path = write_mission(tmp_path, text)
    with pytest.raises(ConfigError) as exc:
        load_mission(path)
    assert len(exc.value.messages) == 1
    assert exc.value.messages[0].startswith(f"{path}: {message}"), exc.value.messages[0]


def test_cli_bad_actuators_exit_2_without_traceback(tmp_path):
    text = helix_text(duration=1.0, step=0.01) + "actuators:\n  tau_u: {time_constant: 0.001}\n"
    path = write_mission(tmp_path, text)
    p = subprocess.run([sys.executable, "-m", "auvpf", "run", str(path), "-q"], cwd=tmp_path, capture_output=True,
                       text=True)  # fmt: skip
    assert p.returncode == 2 and p.stdout == ""
    assert p.stderr == (f"{path}: actuators.tau_u.time_constant: a lag of 0.001 s is shorter than the RK4 step of "
                        "0.01 s, which would make the integration unstable (expected a time_constant of at least "
                        "the step, a smaller simulation.step, or method: bs3) (line 40)\n")  # fmt: skip
    assert list(tmp_path.iterdir()) == [path]


def test_cli_outputs_with_actuators(tmp_path):
    text = helix_text(duration=2.0) + "actuators:\n  tau_u: {max: 2000, time_constant: 0.2}\n"
    path = write_mission(tmp_path, text)
    p = subprocess.run([sys.executable, "-m", "auvpf", "run", str(path), "-o", "out", "--no-plots"], cwd=tmp_path,
                       capture_output=True, text=True)  # fmt: skip
    assert p.returncode == 0, p.stderr
    summary = json.loads((tmp_path / "out" / "summary.json").read_text())
    assert summary["max_abs_tau"]["tau_u"] <= 2000.0 < summary["max_abs_tau_cmd"]["tau_u"]
    assert set(summary["saturation"]) == set(TAUS)
    assert "max |tau_u| 2000 N applied (commanded" in p.stdout and "at a limit: tau_u" in p.stdout
    header = (tmp_path / "out" / "trajectory.csv").read_text().splitlines()[0].split(",")
    assert header == list(TRAJECTORY_COLUMNS)
    resolved = (tmp_path / "out" / "resolved.yaml").read_text()
    assert "min: -2000" in resolved
