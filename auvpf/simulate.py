"""Closed-loop integration: plant (13.1) + path parameter (13.43) + every estimate
(13.49), (13.60), by fixed-step explicit Runge-Kutta, compiled with numba.

This module is the one boundary between the two worlds: :func:`build_problem` turns a
validated :class:`auvpf.config.Mission` into packed arrays, and :func:`run` turns the
packed result back into a :class:`SimResult`. Inside, :func:`integrate` loops over
steps writing into preallocated arrays; it never allocates, logs or calls Python per
step. :func:`run` calls it in chunks so that a progress bar can be updated between
chunks.

The Runge-Kutta method is data (a Butcher tableau, :data:`RK4`).

Run-time guards (checked at every step on the accepted state, before stepping on):
the run stops with status "failed" when the state or an input is not finite, when
d_e < d_e* or a_e < a_e* (13.40), when |gamma1| or |gamma2| (13.40) or |gamma| (13.45)
comes within ``GUARD_MARGIN`` of pi/2, or when |theta| does (J2 singular, 13.2).
"""

from __future__ import annotations

import math
import time
from dataclasses import dataclass, field
from typing import Callable, NamedTuple

import numpy as np
from numba import njit

from . import controller as C
from .config import AXES, Mission
from .controller import NAUX, NCP, NTH, NX, THETA_NAMES, control, theta_nominal
from .errors import NE, NED_
from .errors import CF as E_CF
from .errors import CT as E_CT
from .errors import PD as E_PD
from .errors import RJ as E_RJ
from .errors import SF as E_SF
from .errors import ST as E_ST
from .paths import pack_path
from .vehicle import disturbance, pack_vehicle, plant_rhs_trig

__all__ = [
    "RK4",
    "Tableau",
    "Problem",
    "SimResult",
    "TRAJECTORY_COLUMNS",
    "build_problem",
    "closed_loop_rhs",
    "integrate",
    "run",
    "GUARD_MARGIN",
    "DE_STAR",
    "AE_STAR",
]


class Tableau(NamedTuple):
    """Explicit Runge-Kutta method: x_{n+1} = x_n + h sum_i b_i k_i,
    k_i = f(t_n + c_i h, x_n + h sum_{j<i} a_ij k_j)."""

    a: np.ndarray
    b: np.ndarray
    c: np.ndarray
    order: int


RK4 = Tableau(
    a=np.array([[0.0, 0.0, 0.0, 0.0], [0.5, 0.0, 0.0, 0.0], [0.0, 0.5, 0.0, 0.0], [0.0, 0.0, 1.0, 0.0]]),
    b=np.array([1.0 / 6.0, 1.0 / 3.0, 1.0 / 3.0, 1.0 / 6.0]),
    c=np.array([0.0, 0.5, 0.5, 1.0]),
    order=4,
)
"""The classical fourth-order Runge-Kutta method."""

DE_STAR = 1e-3
"""d_e* of (13.40), m: the run stops if d_e falls below it."""
AE_STAR = 1e-3
"""a_e* of (13.40), m: the run stops if a_e falls below it."""
GUARD_MARGIN = 0.01
"""rad: the run stops when |gamma|, |gamma1|, |gamma2| or |theta| comes this close to pi/2."""

TRAJECTORY_COLUMNS = (
    "t", "x", "y", "z", "phi", "theta", "psi", "u", "v", "w", "p", "q", "r", "s",
    "x_d", "y_d", "z_d", "d_e", "gamma1", "gamma2", "u_d", "p_d", "q_d", "r_d",
    "tau_u", "tau_p", "tau_q", "tau_r",
    "tau_Eu", "tau_Ev", "tau_Ew", "tau_Ep", "tau_Eq", "tau_Er",
)  # fmt: skip
"""Columns of trajectory.csv: SI units and rad; u_d, p_d, q_d, r_d are the virtual
controls (13.42), (13.55); tau_E* are the disturbances actually applied (13.8)."""
NCOL = len(TRAJECTORY_COLUMNS)

GUARD_REASONS = {
    1: "a state or input stopped being finite",
    2: "d_e fell below d_e* = {de_star:g} m (13.40)",
    3: "a_e fell below a_e* = {ae_star:g} m (13.40)",
    4: "|gamma1| came within {margin:g} rad of pi/2 (13.40)",
    5: "|gamma2| came within {margin:g} rad of pi/2 (13.40)",
    6: "|gamma| came within {margin:g} rad of pi/2 (13.45): a1/d_e too small",
    7: "|theta| came within {margin:g} rad of pi/2 (J2 singular, 13.2)",
}


class Problem(NamedTuple):
    """Packed arrays of one run (see the module docstring of each numeric module)."""

    x0: np.ndarray  # (NX,) closed-loop initial state
    vp: np.ndarray  # true plant parameters, vehicle.VEHICLE_KEYS order
    cp: np.ndarray  # controller constants, controller.C* indices
    pkind: int
    pprm: np.ndarray
    bound: np.ndarray  # omega_M of each estimate (13.52)
    mu: np.ndarray  # projection width of each estimate (13.52)
    db: np.ndarray  # (6,) disturbance biases
    da: np.ndarray  # (6, K) amplitudes
    dw: np.ndarray  # (6, K) angular frequencies, rad/s
    dph: np.ndarray  # (6, K) phases, rad
    gp: np.ndarray  # guards: d_e*, a_e*, margin
    t0: float
    dt: float
    n_steps: int
    every: int
    nominal: np.ndarray  # (NTH,) nominal value of each estimated quantity


def build_problem(mission: Mission) -> Problem:
    """The one conversion from validated models to packed arrays."""
    g = mission.gains
    nominal = theta_nominal(mission.nominal, mission.disturbance_bound())
    bound = (1.0 + g.bound_spread) * np.abs(nominal)
    mu = np.where(bound > 0.0, g.mu * bound, g.mu)
    theta0 = g.initial_fraction * nominal
    cp = np.zeros(NCP)
    cp[C.CK1], cp[C.CDELTA], cp[C.CC1] = g.k1, g.delta_e, g.c1
    cp[C.CK2 : C.CK2 + 3] = g.K2
    cp[C.CK3 : C.CK3 + 3] = g.K3
    cp[C.CE2 : C.CE2 + 3] = g.epsilon_2
    cp[C.CE4 : C.CE4 + 3] = g.epsilon_4
    cp[C.CG1], cp[C.CG2], cp[C.CG3], cp[C.CG4] = g.gamma_theta1, g.gamma_theta2, g.gamma_theta3, g.gamma_theta4
    sp = mission.speed
    cp[C.CU0], cp[C.CCHI1], cp[C.CCHI2], cp[C.CCHI3] = sp.u0_star, sp.chi1, sp.chi2, sp.chi3
    cp[C.CT0] = 0.0
    cp[C.CROB] = 1.0
    pkind, pprm = pack_path(mission.path)
    axes = mission.disturbance_axes()
    k = max(1, max(len(axes[a].sinusoids) for a in AXES))
    db = np.zeros(6)
    da, dw, dph = np.zeros((6, k)), np.zeros((6, k)), np.zeros((6, k))
    for i, a in enumerate(AXES):
        db[i] = axes[a].bias
        for j, sn in enumerate(axes[a].sinusoids):
            da[i, j], dw[i, j], dph[i, j] = sn.amplitude, sn.frequency, sn.phase
    ini = mission.initial
    x0 = np.concatenate([ini.position, ini.attitude, ini.velocity, [ini.s], theta0]).astype(np.float64)
    sim = mission.simulation
    return Problem(
        x0=x0, vp=pack_vehicle(mission.vehicle), cp=cp, pkind=pkind, pprm=pprm, bound=bound, mu=mu,
        db=db, da=da, dw=dw, dph=dph, gp=np.array([DE_STAR, AE_STAR, GUARD_MARGIN]),
        t0=0.0, dt=sim.step, n_steps=sim.n_steps, every=sim.every, nominal=nominal,
    )  # fmt: skip


# --------------------------------------------------------------------------- compiled core
@njit(cache=True)
def closed_loop_rhs(t, x, vp, cp, pkind, pprm, bound, mu, db, da, dw, dph, e, ed, F, G, aux, tau_e, dx):
    """dx = f(t, x) of the whole closed loop; fills e, ed, F, G, aux, tau_e on the way."""
    disturbance(t, db, da, dw, dph, tau_e)  # (13.8)
    sd = control(t, x, cp, pkind, pprm, bound, mu, e, ed, F, G, aux, dx[C.X_TH :])
    plant_rhs_trig(vp, x, e[E_CF], e[E_SF], e[E_CT], e[E_ST], e[E_RJ : E_RJ + 9],
                   aux[C.ATU], aux[C.ATP], aux[C.ATQ], aux[C.ATR], tau_e, dx)  # (13.1)
    dx[C.X_S] = sd  # (13.43)


@njit(cache=True)
def _guard(x, dx, e, aux, gp):
    """0 if the state is inside the region where the controller is defined, else a code
    of GUARD_REASONS."""
    acc = 0.0  # a NaN or an infinity anywhere makes the sum non-finite
    for i in range(x.shape[0]):
        acc += x[i] + dx[i]
    for i in range(C.ATU, C.ATR + 1):
        acc += aux[i]
    if not math.isfinite(acc):
        return 1
    lim = 0.5 * math.pi - gp[2]
    if aux[C.ADE] < gp[0]:
        return 2
    if aux[C.AAE] < gp[1]:
        return 3
    if abs(aux[C.AG1]) >= lim:
        return 4
    if abs(aux[C.AG2]) >= lim:
        return 5
    if aux[C.ACG] <= math.cos(lim):
        return 6
    if abs(x[4]) >= lim:
        return 7
    return 0


@njit(cache=True)
def _record(row, t, x, e, aux, tau_e, traj, est):
    traj[row, 0] = t
    for i in range(13):
        traj[row, 1 + i] = x[i]
    traj[row, 14], traj[row, 15], traj[row, 16] = e[E_PD], e[E_PD + 1], e[E_PD + 2]
    traj[row, 17], traj[row, 18], traj[row, 19] = aux[C.ADE], aux[C.AG1], aux[C.AG2]
    traj[row, 20], traj[row, 21], traj[row, 22], traj[row, 23] = aux[C.AUD], aux[C.APD], aux[C.AQD], aux[C.ARD]
    traj[row, 24], traj[row, 25], traj[row, 26], traj[row, 27] = aux[C.ATU], aux[C.ATP], aux[C.ATQ], aux[C.ATR]
    for i in range(6):
        traj[row, 28 + i] = tau_e[i]
    est[row, 0] = t
    for i in range(NTH):
        est[row, 1 + i] = x[C.X_TH + i]


@njit(cache=True)
def _clip_estimates(x, bound, mu):
    """Keep every estimate inside the set |est| <= omega_M + mu that the exact flow of
    the projection (13.52) never leaves (property 1 after 13.52)."""
    for i in range(bound.shape[0]):
        lim = bound[i] + mu[i]
        v = x[C.X_TH + i]
        if v > lim:
            x[C.X_TH + i] = lim
        elif v < -lim:
            x[C.X_TH + i] = -lim


@njit(cache=True)
def _stop(code, row, t, x, e, aux, tau_e, traj, est):
    """Record the last accepted state (if it can be written) and return the row count."""
    if code != 1 or _all_finite(x, aux, e):
        _record(row, t, x, e, aux, tau_e, traj, est)
        row += 1
    return row


@njit(cache=True)
def integrate(x, t0, dt, n_begin, n_end, n_total, every, row, vp, cp, pkind, pprm, bound, mu,
              db, da, dw, dph, gp, A, b, c, traj, est, k, xs, e, ed, F, G, aux, tau_e):  # fmt: skip
    """Advance x in place by the steps n_begin .. n_end - 1 (t = t0 + n dt), recording a
    row at every step start n with n % every == 0, and the final state when
    n_end == n_total. All arrays are preallocated by the caller.

    Returns (status, n, row): status 0, or a guard code of GUARD_REASONS with n the step
    whose (last accepted) state tripped it; that state is recorded as the final row."""
    ns = b.shape[0]
    nx = x.shape[0]
    for n in range(n_begin, n_end):
        t = t0 + n * dt
        closed_loop_rhs(t, x, vp, cp, pkind, pprm, bound, mu, db, da, dw, dph, e, ed, F, G, aux, tau_e, k[0])
        code = _guard(x, k[0], e, aux, gp)
        if code != 0:
            return code, n, _stop(code, row, t, x, e, aux, tau_e, traj, est)
        if n % every == 0:
            _record(row, t, x, e, aux, tau_e, traj, est)
            row += 1
        for i in range(1, ns):
            for m in range(nx):
                xs[m] = x[m]
            for j in range(i):
                a = dt * A[i, j]
                if a != 0.0:
                    for m in range(nx):
                        xs[m] += a * k[j, m]
            closed_loop_rhs(t + c[i] * dt, xs, vp, cp, pkind, pprm, bound, mu, db, da, dw, dph,
                            e, ed, F, G, aux, tau_e, k[i])  # fmt: skip
        for i in range(ns):
            bi = dt * b[i]
            for m in range(nx):
                x[m] += bi * k[i, m]
        _clip_estimates(x, bound, mu)
    if n_end == n_total:
        t = t0 + n_total * dt
        closed_loop_rhs(t, x, vp, cp, pkind, pprm, bound, mu, db, da, dw, dph, e, ed, F, G, aux, tau_e, k[0])
        code = _guard(x, k[0], e, aux, gp)
        if code != 0:
            return code, n_total, _stop(code, row, t, x, e, aux, tau_e, traj, est)
        _record(row, t, x, e, aux, tau_e, traj, est)
        row += 1
    return 0, n_end, row


@njit(cache=True)
def _all_finite(x, aux, e):
    for i in range(x.shape[0]):
        if not math.isfinite(x[i]):
            return False
    for i in range(C.AUD, C.ATR + 1):
        if not math.isfinite(aux[i]):
            return False
    return math.isfinite(e[E_PD]) and math.isfinite(e[E_PD + 1]) and math.isfinite(e[E_PD + 2])


# --------------------------------------------------------------------------- Python side
@dataclass
class SimResult:
    """The outcome of one run; ``trajectory`` rows follow :data:`TRAJECTORY_COLUMNS`,
    ``estimates`` has t first, then :data:`auvpf.controller.THETA_NAMES`."""

    mission: Mission
    columns: tuple[str, ...]
    trajectory: np.ndarray
    estimate_names: tuple[str, ...]
    estimate_nominal: np.ndarray
    estimates: np.ndarray
    status: str
    reason: str
    t_end: float
    steps: int
    wall_time_s: float
    guard: dict = field(default_factory=dict)


def new_work(nx: int = NX, stages: int = 4):
    """Scratch arrays for :func:`integrate` and :func:`closed_loop_rhs`."""
    return (
        np.zeros((stages, nx)), np.zeros(nx), np.zeros(NE), np.zeros(NED_),
        np.zeros((3, C.N3)), np.zeros((3, C.N4)), np.zeros(NAUX), np.zeros(6),
    )  # fmt: skip


def simulate_problem(prob: Problem, tableau: Tableau = RK4, progress: Callable[[int, int], None] | None = None,
                     chunk: int = 2000):  # fmt: skip
    """Integrate a packed problem. Returns (traj, est, status_code, n_done, wall_s)."""
    n_rows = prob.n_steps // prob.every + 2
    traj = np.zeros((n_rows, NCOL))
    est = np.zeros((n_rows, 1 + NTH))
    x = prob.x0.copy()
    work = new_work(x.shape[0], tableau.b.shape[0])
    row = 0
    n = 0
    code = 0
    start = time.perf_counter()
    while True:
        n_end = min(n + chunk, prob.n_steps)
        code, n, row = integrate(
            x, prob.t0, prob.dt, n, n_end, prob.n_steps, prob.every, row, prob.vp, prob.cp, prob.pkind,
            prob.pprm, prob.bound, prob.mu, prob.db, prob.da, prob.dw, prob.dph, prob.gp,
            tableau.a, tableau.b, tableau.c, traj, est, *work,
        )  # fmt: skip
        if progress is not None:
            progress(n, prob.n_steps)
        if code != 0 or n >= prob.n_steps:
            break
    wall = time.perf_counter() - start
    return traj[:row], est[:row], code, n, wall


def run(mission: Mission, progress: Callable[[int, int], None] | None = None) -> SimResult:
    """Simulate a mission end to end."""
    prob = build_problem(mission)
    traj, est, code, n, wall = simulate_problem(prob, progress=progress)
    guard = {}
    if code == 0:
        status, reason = "ok", ""
    else:
        status = "failed"
        t = prob.t0 + n * prob.dt
        reason = GUARD_REASONS[code].format(de_star=DE_STAR, ae_star=AE_STAR, margin=GUARD_MARGIN)
        reason = f"{reason} at t = {t:.6g} s"
        if len(traj):
            last = traj[-1]
            guard = {name: float(last[TRAJECTORY_COLUMNS.index(name)])
                     for name in ("t", "d_e", "gamma1", "gamma2", "theta")}  # fmt: skip
    return SimResult(
        mission=mission,
        columns=TRAJECTORY_COLUMNS,
        trajectory=traj,
        estimate_names=THETA_NAMES,
        estimate_nominal=prob.nominal,
        estimates=est,
        status=status,
        reason=reason,
        t_end=float(traj[-1, 0]) if len(traj) else prob.t0,
        steps=int(n),
        wall_time_s=wall,
        guard=guard,
    )
