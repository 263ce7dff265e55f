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
comes within ``GUARD_MARGIN`` of pi/2, or when |theta| does (J2 singular, 13.2), or
when the body speed exceeds ``SPEED_LIMIT`` or the body rate ``RATE_LIMIT`` (a diverging
closed loop, stopped before its numbers overflow).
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
from .controller import NAUX, NCP, NTH, NX, THETA_NAMES, control, theta_bounds, theta_nominal
from .errors import NE, NED_
from .errors import CF as E_CF
from .errors import CT as E_CT
from .errors import PD as E_PD
from .errors import RJ as E_RJ
from .errors import SF as E_SF
from .errors import ST as E_ST
from .layout import TRAJECTORY_COLUMNS
from .paths import path_distance, path_segment
from .vehicle import disturbance, pack_vehicle, plant_rhs_trig

__all__ = [
    "RK4",
    "DOPRI5",
    "BS3",
    "ADAPTIVE",
    "Tableau",
    "EmbeddedTableau",
    "Problem",
    "SimResult",
    "TRAJECTORY_COLUMNS",
    "build_problem",
    "closed_loop_rhs",
    "compiled",
    "COLD_COMPILE_S",
    "integrate",
    "integrate_adaptive",
    "run",
    "GUARD_MARGIN",
    "SPEED_LIMIT",
    "RATE_LIMIT",
    "STEADY_FRACTION",
    "peak_figures",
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


class EmbeddedTableau(NamedTuple):
    """Explicit embedded Runge-Kutta pair with the first-same-as-last property: the last
    stage is evaluated at the new solution (a[-1] = b, c[-1] = 1), so it is the next
    step's first. ``e`` = b - b^ gives the local error estimate h sum_i e_i k_i."""

    a: np.ndarray
    b: np.ndarray
    c: np.ndarray
    e: np.ndarray
    order: int  # of the solution that is kept (b); the error estimate is of order - 1
    control: np.ndarray  # (expo, beta) of the PI step-size controller

    @classmethod
    def make(cls, a, b_hat, c, order: int, beta: float) -> "EmbeddedTableau":
        """The pair with a[-1] = b (first same as last) and the embedded weights b_hat;
        the controller exponent is 1/order - 0.75 beta (Hairer et al., II.4)."""
        a, b_hat = np.asarray(a, dtype=np.float64), np.asarray(b_hat, dtype=np.float64)
        b = a[-1].copy()
        return cls(a=a, b=b, c=np.asarray(c, dtype=np.float64), e=b - b_hat, order=order,
                   control=np.array([1.0 / order - 0.75 * beta, beta]))  # fmt: skip


def _dopri5() -> EmbeddedTableau:
    a = np.zeros((7, 7))
    a[1, :1] = [1 / 5]
    a[2, :2] = [3 / 40, 9 / 40]
    a[3, :3] = [44 / 45, -56 / 15, 32 / 9]
    a[4, :4] = [19372 / 6561, -25360 / 2187, 64448 / 6561, -212 / 729]
    a[5, :5] = [9017 / 3168, -355 / 33, 46732 / 5247, 49 / 176, -5103 / 18656]
    a[6, :6] = [35 / 384, 0.0, 500 / 1113, 125 / 192, -2187 / 6784, 11 / 84]
    b_hat = [5179 / 57600, 0.0, 7571 / 16695, 393 / 640, -92097 / 339200, 187 / 2100, 1 / 40]
    c = [0.0, 1 / 5, 3 / 10, 4 / 5, 8 / 9, 1.0, 1.0]
    return EmbeddedTableau.make(a, b_hat, c, order=5, beta=0.04)


def _bs3() -> EmbeddedTableau:
    a = np.zeros((4, 4))
    a[1, :1] = [1 / 2]
    a[2, :2] = [0.0, 3 / 4]
    a[3, :3] = [2 / 9, 1 / 3, 4 / 9]
    return EmbeddedTableau.make(a, [7 / 24, 1 / 4, 1 / 3, 1 / 8], [0.0, 1 / 2, 3 / 4, 1.0], order=3, beta=0.08)


DOPRI5 = _dopri5()
"""Dormand and Prince's 5(4) pair (J. Comput. Appl. Math. 6, 1980), as in Hairer,
Norsett and Wanner, Solving ODEs I, section II.5: fifth-order solution, fourth-order
error estimate, 6 evaluations per step."""

BS3 = _bs3()
"""Bogacki and Shampine's 3(2) pair (Appl. Math. Lett. 2, 1989; MATLAB's ode23): third-
order solution, second-order error estimate, 3 evaluations per step."""

ADAPTIVE = {"dopri5": DOPRI5, "bs3": BS3}
"""The embedded pairs of the adaptive integration, by ``simulation.method``."""

DE_STAR = 1e-3
"""d_e* of (13.40), m: the run stops if d_e falls below it."""
AE_STAR = 1e-3
"""a_e* of (13.40), m: the run stops if a_e falls below it."""
GUARD_MARGIN = 0.01
"""rad: the run stops when |gamma|, |gamma1|, |gamma2| or |theta| comes this close to pi/2."""
SPEED_LIMIT = 200.0
"""m/s: the run stops when the body speed |v1| = |(u, v, w)| exceeds it. No underwater
vehicle comes near it (the section 13.7 cruise speed is 5 m/s, the fastest torpedoes
about 100 knots = 51 m/s): a state beyond it is a diverging closed loop, stopped before
its numbers overflow. Set well above the start-up transients of the chapter's gains
(u_d = k1 (d_e - delta_e), 13.42, reaches 28.5 m/s on the helix; 28 m/s is the largest
speed over every step of suites/ci.yaml's helix Monte Carlo)."""
RATE_LIMIT = 200.0
"""rad/s: the run stops when the body rate |v2| = |(p, q, r)| exceeds it (about 32 turns
a second; AUV rates are well under 1 rad/s). Set well above the transients of the
chapter's gains: a dispersed helix run of suites/ci.yaml that converges reaches a roll
rate of 58 rad/s between two saved samples; a diverging one passes 490 rad/s in one
saved sample before its numbers overflow."""

NCOL = len(TRAJECTORY_COLUMNS)

GUARD_REASONS = {
    1: "a state or input stopped being finite",
    2: "d_e fell below d_e* = {de_star:g} m (13.40)",
    3: "a_e fell below a_e* = {ae_star:g} m (13.40)",
    4: "|gamma1| came within {margin:g} rad of pi/2 (13.40)",
    5: "|gamma2| came within {margin:g} rad of pi/2 (13.40)",
    6: "|gamma| came within {margin:g} rad of pi/2 (13.45): a1/d_e too small",
    7: "|theta| came within {margin:g} rad of pi/2 (J2 singular, 13.2)",
    8: "the adaptive step fell below min_step = {min_step:g} s (the closed loop is too stiff or diverging)",
    9: "the adaptive integration needed more than max_steps = {max_steps:d} steps",
    10: "the speed |(u, v, w)| exceeded {speed_limit:g} m/s (no vehicle reaches it: the closed loop diverges)",
    11: "the rate |(p, q, r)| exceeded {rate_limit:g} rad/s (no vehicle reaches it: the closed loop diverges)",
}
INTERRUPTED = -1

# indices of the guard/start array gp
G_DE, G_AE, G_MARGIN, G_CONE, G_AE0, G_RETURN, G_SPEED, G_RATE = range(8)
# indices of the integer state istate: phase, whether xprev holds the previous state
I_PHASE, I_PREV = range(2)
# indices of the float state fs: time of the TURN -> FOLLOW switch (-1: none), time of the
# state and of xprev; adaptive steps only: next trial step, previous error norm, accepted
# and rejected steps, smallest and largest accepted step
F_SWITCH, F_T, F_TPREV, F_H, F_ERROLD, F_NACC, F_NREJ, F_HMIN, F_HMAX = range(9)
NFS = 9
# indices of the adaptive-step settings tol
T_RTOL, T_ATOL, T_HMIN, T_MAXSTEPS = range(4)

STEADY_FRACTION = 0.4
"""The steady-state window is the last 40 % of the requested duration."""

# Running extremes pk over every accepted state (every step start, and the last state
# recorded), kept by _peaks inside the compiled loops. P_FROM is an input: the start of
# the steady window less a round-off of 1e-9 relative. The maxima start at -1 (below any
# magnitude) and their times at NaN (no state yet).
P_FROM = 0
P_TAU = 1  # 4 entries: max |tau_u| (N), |tau_p|, |tau_q|, |tau_r| (N m)
P_TAU_T = 5  # 4 entries: their times, s
P_TAU_U = 9  # the signed tau_u at max |tau_u| (the first such state), N
P_STEADY = 10  # 4 entries, t >= from_t: max d_e (m), |gamma1|, |gamma2|, |phi| (rad)
P_STEADY_T = 14  # 4 entries: their times, s
P_DE_INT = 18  # integral of d_e dt over the window by the trapezoidal rule, m s
P_WIN_T0, P_WIN_T1, P_WIN_DE, P_WIN_N = 19, 20, 21, 22  # first and last time in the window, last d_e, states
NPK = 23
# columns of the waypoint array wpk (one row per waypoint): position (m), s of the
# waypoint, then the closest approach (m) and its time (s), kept by _peaks
W_X, W_Y, W_Z, W_S, W_D, W_T = range(6)
NWPK = 6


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
    calm: np.ndarray  # (4,) disturbance fades near (x, y, z) within radius calm[3] (0: never)
    gp: np.ndarray  # guards and start rule: d_e*, a_e*, margin, delta_0, a_e^0, turn-again angle
    t0: float
    dt: float  # rk4: the step; dopri5: the first trial step, s
    n_steps: int  # rk4: steps; dopri5: output intervals
    every: int  # rk4: steps per output sample; dopri5: 1
    nominal: np.ndarray  # (NTH,) nominal value of each estimated quantity
    phase0: int  # controller.FOLLOW or controller.TURN
    method: str = "rk4"  # "rk4" (fixed steps) or an adaptive pair of ADAPTIVE ("dopri5", "bs3")
    out_dt: float = 0.0  # s, output step
    t_end: float = 0.0  # s, duration
    tol: np.ndarray = np.zeros(4)  # adaptive: rtol, atol, min_step (s), max_steps (T_* indices)
    steady_from: float = 0.0  # s, start of the steady window, t0 + (1 - STEADY_FRACTION) duration
    wpk: np.ndarray = np.zeros((0, NWPK))  # waypoints: x, y, z (m), s (W_* columns); the rest is output

    @property
    def adaptive(self) -> bool:
        return self.method != "rk4"


def build_problem(mission: Mission) -> Problem:
    """The one conversion from validated models to packed arrays.

    The path and speed law come from :func:`auvpf.missions.mission_path`. With
    ``initial.s: auto`` the returned x0 holds s = 0 and phase0 = FOLLOW; call
    :func:`auvpf.feasibility.prepare` (as :func:`run` does) to choose s(t0) and the phase."""
    from .missions import mission_path

    g = mission.gains
    tau_max = mission.disturbance_bound()
    nominal = theta_nominal(mission.nominal, tau_max)
    # omega_M (13.52): the largest |theta_i| over the box nominal x [1 - spread, 1 + spread]
    bound = theta_bounds(mission.nominal, tau_max, g.bound_spread)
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
    mp = mission_path(mission)
    cp[C.CU0] = sp.u0_star
    if sp.law == "13.44":
        cp[C.CCHI1], cp[C.CCHI2], cp[C.CCHI3] = sp.chi1, sp.chi2, sp.chi3
    else:
        cp[C.CCHI1], cp[C.CCHI2] = sp.chi1, sp.chi2
    cp[C.CU0KIND] = mp.u0_kind
    cp[C.CPP : C.CPP + 3] = mp.end_point
    cp[C.CSEND] = mp.s_end
    cp[C.CT0] = 0.0
    cp[C.CROB] = 1.0
    axes = mission.disturbance_axes()
    k = max(1, max(len(axes[a].sinusoids) for a in AXES))
    db = np.zeros(6)
    da, dw, dph = np.zeros((6, k)), np.zeros((6, k)), np.zeros((6, k))
    for i, a in enumerate(AXES):
        db[i] = axes[a].bias
        for j, sn in enumerate(axes[a].sinusoids):
            da[i, j], dw[i, j], dph[i, j] = sn.amplitude, sn.frequency, sn.phase
    ini = mission.initial
    s0 = mp.s0 if mp.s0 is not None else (0.0 if ini.s == "auto" else float(ini.s))
    x0 = np.concatenate([ini.position, ini.attitude, ini.velocity, [s0], theta0]).astype(np.float64)
    sim = mission.simulation
    back = mission.waypoints.turn_angle if mission.kind == "waypoints" else 0.0
    gp = np.array([DE_STAR, AE_STAR, GUARD_MARGIN, ini.cone_half_angle, ini.a_e_min, back, SPEED_LIMIT, RATE_LIMIT])
    wpk = np.zeros((0, NWPK))
    if mission.kind == "waypoints":
        pts = np.asarray(mission.waypoints.points, dtype=np.float64)
        wpk = np.zeros((pts.shape[0], NWPK))
        wpk[:, W_X : W_Z + 1] = pts
        wpk[:, W_S] = mp.s_waypoints
    if sim.method != "rk4":
        timing = dict(
            dt=sim.first_step, n_steps=sim.n_outputs, every=1, method=sim.method, out_dt=sim.output_step,
            t_end=sim.duration, tol=np.array([sim.rtol, sim.atol, sim.min_step, float(sim.max_steps)]),
        )  # fmt: skip
    else:
        timing = dict(dt=sim.step, n_steps=sim.n_steps, every=sim.every, out_dt=sim.output_step,
                      t_end=sim.n_steps * sim.step)  # fmt: skip
    return Problem(
        x0=x0, vp=pack_vehicle(mission.vehicle), cp=cp, pkind=mp.kind, pprm=mp.prm, bound=bound, mu=mu,
        db=db, da=da, dw=dw, dph=dph, calm=np.asarray(mp.calm, dtype=np.float64), gp=gp,
        t0=0.0, nominal=nominal, phase0=C.FOLLOW, steady_from=(1.0 - STEADY_FRACTION) * sim.duration,
        wpk=wpk, **timing,
    )  # fmt: skip


# --------------------------------------------------------------------------- compiled core
@njit(cache=True, error_model="numpy")
def closed_loop_rhs(t, x, phase, vp, cp, pkind, pprm, bound, mu, db, da, dw, dph, calm,
                    e, ed, F, G, aux, tau_e, dx):  # fmt: skip
    """dx = f(t, x) of the whole closed loop in ``phase``; fills e, ed, F, G, aux, tau_e."""
    disturbance(t, db, da, dw, dph, tau_e)  # (13.8)
    if calm[3] > 0.0:  # negligible disturbance near the parking point (section 13.6.1)
        rx, ry, rz = x[0] - calm[0], x[1] - calm[1], x[2] - calm[2]
        r2 = (rx * rx + ry * ry + rz * rz) / (calm[3] * calm[3])
        fade = 1.0 - math.exp(-r2 * r2)  # 1 - exp(-(r/R)^4): ~(r/R)^4 near the point
        for i in range(6):
            tau_e[i] *= fade
    sd = control(t, x, cp, pkind, pprm, bound, mu, e, ed, F, G, aux, dx[C.X_TH :], phase)
    plant_rhs_trig(vp, x, e[E_CF], e[E_SF], e[E_CT], e[E_ST], e[E_RJ : E_RJ + 9],
                   aux[C.ATU], aux[C.ATP], aux[C.ATQ], aux[C.ATR], tau_e, dx)  # (13.1)
    dx[C.X_S] = sd  # (13.43)


@njit(cache=True, error_model="numpy")
def _guard(x, dx, aux, gp, phase):
    """0 if the state is inside the region where the controller is defined, else a code
    of GUARD_REASONS. In the TURN phase the gamma conditions do not apply."""
    acc = 0.0  # a NaN or an infinity anywhere makes the sum non-finite
    for i in range(x.shape[0]):
        acc += x[i] + dx[i]
    for i in range(C.ATU, C.ATR + 1):
        acc += aux[i]
    if not math.isfinite(acc):
        return 1
    # a diverging loop first: its state then breaks the conditions below too
    if x[6] * x[6] + x[7] * x[7] + x[8] * x[8] > gp[G_SPEED] * gp[G_SPEED]:
        return 10
    if x[9] * x[9] + x[10] * x[10] + x[11] * x[11] > gp[G_RATE] * gp[G_RATE]:
        return 11
    lim = 0.5 * math.pi - gp[G_MARGIN]
    if aux[C.ADE] < gp[G_DE]:
        return 2
    if aux[C.AAE] < gp[G_AE]:
        return 3
    if phase == C.FOLLOW:
        if abs(aux[C.AG1]) >= lim:
            return 4
        if abs(aux[C.AG2]) >= lim:
            return 5
        if aux[C.ACG] <= math.cos(lim):
            return 6
    if abs(x[4]) >= lim:
        return 7
    return 0


@njit(cache=True, error_model="numpy")
def start_ok(x, aux, gp):
    """The start rule of section 13.5 (docs/controller.md): |(phi, gamma1, gamma2)| <=
    delta_0 (the orientation part of 13.93), a1 > 0 (13.45), a_e >= a_e^0 (13.95),
    d_e >= d_e* (13.40) and |theta| within the margin of pi/2."""
    n2 = x[3] * x[3] + aux[C.AG1] * aux[C.AG1] + aux[C.AG2] * aux[C.AG2]
    return (
        n2 <= gp[G_CONE] * gp[G_CONE]
        and aux[C.ACG] > 0.0
        and aux[C.AAE] >= gp[G_AE0]
        and aux[C.ADE] >= gp[G_DE]
        and abs(x[4]) < 0.5 * math.pi - gp[G_MARGIN]
    )


@njit(cache=True, error_model="numpy")
def turn_again(x, aux, gp):
    """Waypoints (section 13.6.2): after a sharp corner the new segment may lie outside
    the feasible cone; path following hands back to the section 13.5 turn when
    |(phi, gamma1, gamma2)| > gp[G_RETURN] or a1 <= 0 (|gamma| >= pi/2, 13.45)."""
    n2 = x[3] * x[3] + aux[C.AG1] * aux[C.AG1] + aux[C.AG2] * aux[C.AG2]
    return n2 > gp[G_RETURN] * gp[G_RETURN] or aux[C.ACG] <= 0.0


@njit(cache=True, error_model="numpy")
def _record(row, t, x, phase, pkind, pprm, e, aux, tau_e, traj, est):
    traj[row, 0] = t
    for i in range(13):
        traj[row, 1 + i] = x[i]
    traj[row, 14], traj[row, 15], traj[row, 16] = e[E_PD], e[E_PD + 1], e[E_PD + 2]
    traj[row, 17], traj[row, 18], traj[row, 19] = aux[C.ADE], aux[C.AG1], aux[C.AG2]
    traj[row, 20], traj[row, 21], traj[row, 22], traj[row, 23] = aux[C.AUD], aux[C.APD], aux[C.AQD], aux[C.ARD]
    traj[row, 24], traj[row, 25], traj[row, 26], traj[row, 27] = aux[C.ATU], aux[C.ATP], aux[C.ATQ], aux[C.ATR]
    for i in range(6):
        traj[row, 28 + i] = tau_e[i]
    traj[row, 34] = phase
    traj[row, 35] = path_segment(pkind, pprm, x[C.X_S])
    est[row, 0] = t
    for i in range(NTH):
        est[row, 1 + i] = x[C.X_TH + i]


@njit(cache=True, error_model="numpy")
def _peaks(t, x, aux, pk, wpk):
    """Fold the accepted state (t, x) with its inputs and errors aux into the running
    extremes pk (P_* indices) and the waypoints' closest approaches wpk (W_* columns).
    Allocation-free; a state counted twice (a chunk boundary) changes nothing."""
    for i in range(4):
        v = aux[C.ATU + i]
        if abs(v) > pk[P_TAU + i]:
            pk[P_TAU + i] = abs(v)
            pk[P_TAU_T + i] = t
            if i == 0:
                pk[P_TAU_U] = v
    if t >= pk[P_FROM]:
        de = aux[C.ADE]
        vals = (de, abs(aux[C.AG1]), abs(aux[C.AG2]), abs(x[3]))
        for i in range(4):
            if vals[i] > pk[P_STEADY + i]:
                pk[P_STEADY + i] = vals[i]
                pk[P_STEADY_T + i] = t
        if pk[P_WIN_N] > 0.0:
            pk[P_DE_INT] += 0.5 * (pk[P_WIN_DE] + de) * (t - pk[P_WIN_T1])  # trapezoidal rule
        else:
            pk[P_WIN_T0] = t
        pk[P_WIN_T1] = t
        pk[P_WIN_DE] = de
        pk[P_WIN_N] += 1.0
    nwp = wpk.shape[0]
    if nwp == 0:
        return
    # waypoint j is sought while s_{j-1} <= s <= s_{j+1} (missions.waypoint_metrics): with
    # i the last waypoint at or behind s, only j = i-1 .. i+2 can qualify
    s = x[C.X_S]
    lo, hi = 0, nwp  # bisection for the number of waypoints with s_j <= s
    while lo < hi:
        mid = (lo + hi) // 2
        if wpk[mid, W_S] <= s:
            lo = mid + 1
        else:
            hi = mid
    for j in range(max(0, lo - 2), min(nwp, lo + 2)):
        if (j > 0 and s < wpk[j - 1, W_S]) or (j + 1 < nwp and s > wpk[j + 1, W_S]):
            continue
        dx, dy, dz = x[0] - wpk[j, W_X], x[1] - wpk[j, W_Y], x[2] - wpk[j, W_Z]
        d = math.sqrt(dx * dx + dy * dy + dz * dz)
        if d < wpk[j, W_D]:
            wpk[j, W_D] = d
            wpk[j, W_T] = t


@njit(cache=True, error_model="numpy")
def _clip_estimates(x, bound, mu):
    """Keep every estimate inside the set |est| <= omega_M + mu that the exact flow of
    the projection (13.52) never leaves (property 1 after 13.52). Returns whether any
    estimate was moved."""
    moved = False
    for i in range(bound.shape[0]):
        lim = bound[i] + mu[i]
        v = x[C.X_TH + i]
        if v > lim:
            x[C.X_TH + i] = lim
            moved = True
        elif v < -lim:
            x[C.X_TH + i] = -lim
            moved = True
    return moved


@njit(cache=True, error_model="numpy")
def _all_finite(x, aux, e):
    acc = e[E_PD] + e[E_PD + 1] + e[E_PD + 2]
    for i in range(x.shape[0]):
        acc += x[i]
    for i in range(C.AUD, C.ATR + 1):
        acc += aux[i]
    return math.isfinite(acc)


@njit(cache=True, error_model="numpy")
def _begin_step(t, x, istate, fs, vp, cp, pkind, pprm, bound, mu, db, da, dw, dph, calm, gp,
                e, ed, F, G, aux, tau_e, k0):  # fmt: skip
    """At a step start (t, x) with k0 = f(t, x) (and e, ed, F, G, aux, tau_e) evaluated in
    the current phase: change phase where section 13.5 says so, re-evaluating k0, then
    check the guards. Returns (phase, guard code)."""
    phase = istate[I_PHASE]
    if phase == C.TURN and start_ok(x, aux, gp):
        # section 13.5: the turn is over; path following starts here, t0 := t (13.44)
        phase = C.FOLLOW
        istate[I_PHASE] = phase
        if fs[F_SWITCH] < 0.0:
            fs[F_SWITCH] = t
        cp[C.CT0] = t
        closed_loop_rhs(t, x, phase, vp, cp, pkind, pprm, bound, mu, db, da, dw, dph, calm,
                        e, ed, F, G, aux, tau_e, k0)  # fmt: skip
    elif phase == C.FOLLOW and gp[G_RETURN] > 0.0 and turn_again(x, aux, gp):
        # waypoints: a corner has put the virtual vessel outside the cone; turn again
        phase = C.TURN
        istate[I_PHASE] = phase
        closed_loop_rhs(t, x, phase, vp, cp, pkind, pprm, bound, mu, db, da, dw, dph, calm,
                        e, ed, F, G, aux, tau_e, k0)  # fmt: skip
    return phase, _guard(x, k0, aux, gp, phase)


@njit(cache=True, error_model="numpy")
def _stop(t, x, xprev, istate, fs, phase, vp, cp, pkind, pprm, bound, mu, db, da, dw, dph, calm,
          e, ed, F, G, aux, tau_e, k0, traj, est, row, pk, wpk):  # fmt: skip
    """A guard tripped at (t, x): record the last state that can be recorded, x itself
    or, when it is not finite, the previous state xprev (at fs[F_TPREV]). Sets fs[F_T]
    to the time recorded; returns the next free row (row itself if nothing could be)."""
    fs[F_T] = t
    if not _all_finite(x, aux, e):
        if istate[I_PREV] == 0:
            return row
        for m in range(x.shape[0]):
            x[m] = xprev[m]
        t = fs[F_TPREV]
        fs[F_T] = t
        closed_loop_rhs(t, x, phase, vp, cp, pkind, pprm, bound, mu, db, da, dw, dph, calm,
                        e, ed, F, G, aux, tau_e, k0)  # fmt: skip
        if not _all_finite(x, aux, e):
            return row
    _peaks(t, x, aux, pk, wpk)
    _record(row, t, x, phase, pkind, pprm, e, aux, tau_e, traj, est)
    return row + 1


@njit(cache=True, error_model="numpy", nogil=True)
def integrate(x, t0, dt, n_begin, n_end, n_total, every, row, istate, fs, vp, cp, pkind, pprm, bound, mu,
              db, da, dw, dph, calm, gp, A, b, c, traj, est, pk, wpk, k, xs, xprev, e, ed, F, G, aux,
              tau_e):  # fmt: skip
    """Fixed steps: advance x in place by the steps n_begin .. n_end - 1 (t = t0 + n dt),
    recording a row at every step start n with n % every == 0, and the final state when
    n_end == n_total. ``istate`` and ``fs`` carry the phase, the switch time and xprev
    between calls. All arrays are preallocated.

    Returns (status, n, row): status 0, or a guard code of GUARD_REASONS with n the step
    of the last state that could be recorded (recorded as the final row)."""
    ns = b.shape[0]
    nx = x.shape[0]
    for n in range(n_begin, n_end + 1):
        t = t0 + n * dt
        closed_loop_rhs(t, x, istate[I_PHASE], vp, cp, pkind, pprm, bound, mu, db, da, dw, dph, calm,
                        e, ed, F, G, aux, tau_e, k[0])  # fmt: skip
        phase, code = _begin_step(t, x, istate, fs, vp, cp, pkind, pprm, bound, mu, db, da, dw, dph, calm, gp,
                                  e, ed, F, G, aux, tau_e, k[0])  # fmt: skip
        if code != 0:
            row = _stop(t, x, xprev, istate, fs, phase, vp, cp, pkind, pprm, bound, mu, db, da, dw, dph, calm,
                        e, ed, F, G, aux, tau_e, k[0], traj, est, row, pk, wpk)  # fmt: skip
            return code, int(round((fs[F_T] - t0) / dt)), row
        fs[F_T] = t
        _peaks(t, x, aux, pk, wpk)
        if n == n_end:
            if n_end == n_total:
                _record(row, t, x, phase, pkind, pprm, e, aux, tau_e, traj, est)
                row += 1
            break
        if n % every == 0:
            _record(row, t, x, phase, pkind, pprm, e, aux, tau_e, traj, est)
            row += 1
        for m in range(nx):
            xprev[m] = x[m]
        fs[F_TPREV] = t
        istate[I_PREV] = 1
        for i in range(1, ns):
            for m in range(nx):
                xs[m] = x[m]
            for j in range(i):
                a = dt * A[i, j]
                if a != 0.0:
                    for m in range(nx):
                        xs[m] += a * k[j, m]
            closed_loop_rhs(t + c[i] * dt, xs, phase, vp, cp, pkind, pprm, bound, mu, db, da, dw, dph, calm,
                            e, ed, F, G, aux, tau_e, k[i])  # fmt: skip
        for i in range(ns):
            bi = dt * b[i]
            for m in range(nx):
                x[m] += bi * k[i, m]
        _clip_estimates(x, bound, mu)
    return 0, n_end, row


# Step-size control of the adaptive integrators (Hairer, Norsett and Wanner, Solving
# ODEs I, section II.4, and their DOPRI5): safety factor and step ratio limits. The PI
# controller h_new = h SAFE err^-expo err_old^beta takes expo and beta from the pair
# (EmbeddedTableau.control).
SAFE, FAC_MIN, FAC_MAX = 0.9, 0.2, 10.0


@njit(cache=True, error_model="numpy", nogil=True)
def integrate_adaptive(x, t0, out_dt, t_end, j_begin, j_end, n_out, row, istate, fs, tol, vp, cp, pkind, pprm,
                       bound, mu, db, da, dw, dph, calm, gp, A, c, eb, ctl, traj, est, pk, wpk, er, k, xs,
                       xprev, e, ed, F, G, aux, tau_e):  # fmt: skip
    """Adaptive steps of an embedded first-same-as-last pair (A, c, eb = b - b^, and ctl =
    (expo, beta) of its step-size controller): advance x in place from output time j_begin
    to j_end, t_j = t0 + j out_dt (t_n_out = t_end),
    landing a step on each and recording a row there (and at t0 when j_begin == 0).
    The state and the step controller carry over between calls in fs; k[0] holds
    f(t, x) between calls. A step is accepted when the RMS over the states of
    er / (atol + rtol max(|x|, |x_new|)) is at most 1, er = h sum_i eb_i k_i (scratch).

    Returns (status, j, row): status 0 or a guard code of GUARD_REASONS (8: the step
    fell below tol[T_HMIN], 9: more than tol[T_MAXSTEPS] steps); the time of the last
    recorded row is then fs[F_T]."""
    ns = c.shape[0]
    nx = x.shape[0]
    rtol, atol, hmin = tol[T_RTOL], tol[T_ATOL], tol[T_HMIN]
    expo, beta = ctl[0], ctl[1]
    if j_begin == j_end:
        return 0, j_end, row
    t = fs[F_T]
    if j_begin == 0:
        t = t0
        fs[F_T] = t
        closed_loop_rhs(t, x, istate[I_PHASE], vp, cp, pkind, pprm, bound, mu, db, da, dw, dph, calm,
                        e, ed, F, G, aux, tau_e, k[0])  # fmt: skip
        phase, code = _begin_step(t, x, istate, fs, vp, cp, pkind, pprm, bound, mu, db, da, dw, dph, calm, gp,
                                  e, ed, F, G, aux, tau_e, k[0])  # fmt: skip
        if code != 0:
            return code, 0, _stop(t, x, xprev, istate, fs, phase, vp, cp, pkind, pprm, bound, mu, db, da, dw,
                                  dph, calm, e, ed, F, G, aux, tau_e, k[0], traj, est, row, pk, wpk)  # fmt: skip
        _peaks(t, x, aux, pk, wpk)
        _record(row, t, x, phase, pkind, pprm, e, aux, tau_e, traj, est)
        row += 1
    phase = istate[I_PHASE]
    rejected = False
    for j in range(j_begin, j_end):
        target = t0 + (j + 1) * out_dt if j + 1 < n_out else t_end
        while True:
            # here k[0] = f(t, x) in this phase, and the guards hold at (t, x)
            h = fs[F_H]
            land = t + 1.01 * h >= target  # no sliver of a step before an output time
            hh = target - t if land else h
            for i in range(1, ns):
                for m in range(nx):
                    xs[m] = x[m]
                for jj in range(i):
                    a = hh * A[i, jj]
                    if a != 0.0:
                        for m in range(nx):
                            xs[m] += a * k[jj, m]
                closed_loop_rhs(t + c[i] * hh, xs, phase, vp, cp, pkind, pprm, bound, mu, db, da, dw, dph,
                                calm, e, ed, F, G, aux, tau_e, k[i])  # fmt: skip
            # xs is now the new solution x + hh sum b_i k_i (first same as last)
            for m in range(nx):
                er[m] = 0.0
            for i in range(ns):
                a = hh * eb[i]
                if a != 0.0:
                    for m in range(nx):
                        er[m] += a * k[i, m]
            err = 0.0
            for m in range(nx):
                q = er[m] / (atol + rtol * max(abs(x[m]), abs(xs[m])))
                err += q * q
            err = math.sqrt(err / nx)
            if err <= 1.0:  # accept (a NaN fails the test)
                fac11 = err**expo
                fac = fac11 / fs[F_ERROLD] ** beta
                fac = max(1.0 / FAC_MAX, min(1.0 / FAC_MIN, fac / SAFE))
                hnew = hh / fac
                if rejected:
                    hnew = min(hnew, hh)
                fs[F_ERROLD] = max(err, 1e-4)
                fs[F_H] = max(hnew, h) if land and hh < h else hnew
                rejected = False
                for m in range(nx):
                    xprev[m] = x[m]
                    x[m] = xs[m]
                    k[0, m] = k[ns - 1, m]
                fs[F_TPREV] = t
                istate[I_PREV] = 1
                t = target if land else t + hh
                fs[F_T] = t
                fs[F_NACC] += 1.0
                fs[F_HMIN] = min(fs[F_HMIN], hh)
                fs[F_HMAX] = max(fs[F_HMAX], hh)
                if _clip_estimates(x, bound, mu):
                    closed_loop_rhs(t, x, phase, vp, cp, pkind, pprm, bound, mu, db, da, dw, dph, calm,
                                    e, ed, F, G, aux, tau_e, k[0])  # fmt: skip
                phase, code = _begin_step(t, x, istate, fs, vp, cp, pkind, pprm, bound, mu, db, da, dw, dph,
                                          calm, gp, e, ed, F, G, aux, tau_e, k[0])  # fmt: skip
                if code == 0 and fs[F_NACC] >= tol[T_MAXSTEPS] and t < t_end:
                    code = 9
                if code != 0:
                    return code, j, _stop(t, x, xprev, istate, fs, phase, vp, cp, pkind, pprm, bound, mu, db,
                                          da, dw, dph, calm, e, ed, F, G, aux, tau_e, k[0], traj, est, row, pk, wpk)  # fmt: skip
                _peaks(t, x, aux, pk, wpk)
                if land:
                    break
            else:  # reject: shrink the step and try again from (t, x)
                fs[F_NREJ] += 1.0
                rejected = True
                if math.isfinite(err):
                    hnew = hh / min(1.0 / FAC_MIN, err**expo / SAFE)
                else:
                    hnew = FAC_MIN * hh
                fs[F_H] = hnew
                if hnew < hmin:
                    # aux, e and tau_e hold the rejected stages: evaluate (t, x) again
                    closed_loop_rhs(t, x, phase, vp, cp, pkind, pprm, bound, mu, db, da, dw, dph, calm,
                                    e, ed, F, G, aux, tau_e, k[0])  # fmt: skip
                    return 8, j, _stop(t, x, xprev, istate, fs, phase, vp, cp, pkind, pprm, bound, mu, db,
                                       da, dw, dph, calm, e, ed, F, G, aux, tau_e, k[0], traj, est, row, pk, wpk)  # fmt: skip
        _record(row, t, x, phase, pkind, pprm, e, aux, tau_e, traj, est)
        row += 1
    return 0, j_end, row


# --------------------------------------------------------------------------- Python side
@dataclass
class SimResult:
    """The outcome of one run; ``trajectory`` rows follow :data:`TRAJECTORY_COLUMNS`,
    ``estimates`` has t first, then :data:`auvpf.controller.THETA_NAMES`.

    status is "ok", "failed" (a run-time guard tripped: ``reason`` and ``guard`` say
    which and the values involved) or "interrupted" (Ctrl-C or SIGTERM); in every case
    the arrays hold everything computed up to the end, and nothing non-finite."""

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
    switch_time: float | None = None
    feasibility: list = field(default_factory=list)
    initial_s: float = 0.0
    compile_time_s: float = 0.0
    integration: dict = field(default_factory=dict)  # method, steps, rejected_steps, step_min_s, step_max_s
    peaks: dict = field(default_factory=dict)  # extremes over every accepted step (peak_figures)
    estimate_bound: np.ndarray | None = None  # omega_M of each estimate (13.52), as estimate_nominal


def new_work(nx: int = NX, stages: int = 4):
    """Scratch arrays for :func:`integrate` (k, xs, xprev, e, ed, F, G, aux, tau_e)."""
    return (
        np.zeros((stages, nx)), np.zeros(nx), np.zeros(nx), np.zeros(NE), np.zeros(NED_),
        np.zeros((3, C.N3)), np.zeros((3, C.N4)), np.zeros(NAUX), np.zeros(6),
    )  # fmt: skip


def evaluate(prob: Problem, t: float, x: np.ndarray, phase: int | None = None):
    """The closed loop at (t, x): returns (dx, aux, e) as new arrays (not for loops)."""
    k, xs, xprev, e, ed, F, G, aux, tau_e = new_work(x.shape[0])
    dx = np.zeros_like(x)
    closed_loop_rhs(t, x, prob.phase0 if phase is None else phase, prob.vp, prob.cp, prob.pkind, prob.pprm,
                    prob.bound, prob.mu, prob.db, prob.da, prob.dw, prob.dph, prob.calm,
                    e, ed, F, G, aux, tau_e, dx)  # fmt: skip
    return dx, aux, e


COLD_COMPILE_S = 10
"""How long compiling the core takes on a cold cache, s (rounded): 10.5 s on 2 shared
cores, measured as the wall time of ``NUMBA_CACHE_DIR=$(mktemp -d) auvpf run
missions/helix.yaml --no-plots -q`` (13.1 s) minus that of the same run on the then warm
cache (2.5 s)."""


def compiled(method: str | None) -> bool:
    """Whether numba's cache holds, fresh for the current sources, the compiled code that
    a run with integration ``method`` ('rk4', 'bs3', 'dopri5') calls from Python, or
    (``method`` None) what evaluating the start conditions calls (auvpf check). Read
    from each entry point's cache index, the file numba itself consults (an index
    written for other sources or another numba version counts as absent). If the cache
    cannot be inspected, True: nothing is announced that may not happen."""
    entries = [closed_loop_rhs, start_ok]
    if method is not None:
        entries.append(integrate if method == "rk4" else integrate_adaptive)
    try:
        return all(bool(d._cache._cache_file._load_index()) for d in entries)
    except Exception:  # noqa: BLE001 - numba internals: a cache we cannot read
        return True


class Integration(NamedTuple):
    traj: np.ndarray
    est: np.ndarray
    code: int  # 0 ok, > 0 guard code, INTERRUPTED
    n: int  # steps taken (dopri5: accepted steps)
    wall: float  # s, excluding compilation
    switch_time: float  # s; -1: no TURN -> FOLLOW switch
    compile_time: float  # s, first call (compile or cache load)
    t_end: float = 0.0  # s, time of the last state recorded
    rejected: int = 0  # dopri5: rejected steps
    step_min: float = 0.0  # s, smallest step taken (rk4: the step)
    step_max: float = 0.0  # s, largest step taken
    pk: np.ndarray = np.zeros(NPK)  # running extremes (P_* indices)
    wpk: np.ndarray = np.zeros((0, NWPK))  # waypoints and their closest approaches (W_* columns)


def simulate_problem(prob: Problem, tableau: Tableau | None = None,
                     progress: Callable[[int, int], None] | None = None, chunk: int = 2000) -> Integration:  # fmt: skip
    """Integrate a packed problem: fixed steps of ``tableau`` (default RK4), or, when
    ``prob.adaptive``, adaptive steps of the embedded pair ADAPTIVE[prob.method]. Runs in chunks of
    ``chunk`` steps (rk4) or of ``chunk // 20`` output intervals (bs3, dopri5); progress(done,
    total) is called between chunks, in those units; Ctrl-C is honoured between chunks."""
    if prob.adaptive:
        return _simulate_adaptive(prob, progress, max(1, chunk // 20))
    tableau = RK4 if tableau is None else tableau
    traj, est, x, cp, istate, fs, pk, wpk, work = _buffers(prob, prob.n_steps // prob.every + 2,
                                                           tableau.b.shape[0])  # fmt: skip

    def call(n_begin, n_end, row):
        return integrate(
            x, prob.t0, prob.dt, n_begin, n_end, prob.n_steps, prob.every, row, istate, fs, prob.vp, cp,
            prob.pkind, prob.pprm, prob.bound, prob.mu, prob.db, prob.da, prob.dw, prob.dph, prob.calm,
            prob.gp, tableau.a, tableau.b, tableau.c, traj, est, pk, wpk, *work,
        )  # fmt: skip

    code, n, row, wall, compile_time = _in_chunks(call, prob.n_steps, chunk, progress)
    t_end = float(traj[row - 1, 0]) if row else prob.t0
    return Integration(traj[:row], est[:row], code, n, wall, float(fs[F_SWITCH]), compile_time, t_end,
                       0, prob.dt, prob.dt, pk, wpk)  # fmt: skip


def _in_chunks(call: Callable[[int, int, int], tuple], total: int, chunk: int,
               progress: Callable[[int, int], None] | None) -> tuple[int, int, int, float, float]:  # fmt: skip
    """Drive a compiled loop ``call(begin, end, row) -> (code, reached, row)`` over 0 ..
    ``total`` units (steps or output intervals) in chunks, reporting progress and
    honouring Ctrl-C between chunks. The first call, (0, 0, 0), compiles or loads the
    cache and steps nothing. Returns (code, reached, row, wall s, compile s)."""
    start = time.perf_counter()
    if total > 0:
        call(0, 0, 0)
    compile_time = time.perf_counter() - start
    row, done, code = 0, 0, 0
    start = time.perf_counter()
    try:
        while True:
            code, done, row = call(done, min(done + chunk, total), row)
            if progress is not None:
                progress(done, total)
            if code != 0 or done >= total:
                break
    except KeyboardInterrupt:
        code = INTERRUPTED
    return code, done, row, time.perf_counter() - start, compile_time


def _buffers(prob: Problem, n_rows: int, stages: int):
    """Everything a compiled loop writes into: (traj, est, x, cp, istate, fs, pk, wpk, work).
    x and cp are copies (the loop sets t0 of (13.44) in cp at the switch)."""
    pk = np.full(NPK, -1.0)
    pk[P_TAU_T : P_TAU_T + 4] = pk[P_STEADY_T : P_STEADY_T + 4] = math.nan
    pk[P_TAU_U] = math.nan
    pk[P_DE_INT] = pk[P_WIN_N] = 0.0
    pk[P_FROM] = prob.steady_from - 1e-9 * max(1.0, abs(prob.steady_from))  # the sample at from_t counts
    wpk = prob.wpk.copy()
    wpk[:, W_D], wpk[:, W_T] = math.inf, math.nan
    fs = np.zeros(NFS)
    fs[F_SWITCH] = -1.0
    fs[F_T] = fs[F_TPREV] = prob.t0
    fs[F_H] = prob.dt
    fs[F_ERROLD] = 1e-4
    fs[F_HMIN], fs[F_HMAX] = math.inf, 0.0
    x = prob.x0.copy()
    return (
        np.zeros((n_rows, NCOL)), np.zeros((n_rows, 1 + NTH)), x, prob.cp.copy(),
        np.array([prob.phase0, 0], dtype=np.int64), fs, pk, wpk, new_work(x.shape[0], stages),
    )  # fmt: skip


def _simulate_adaptive(prob: Problem, progress: Callable[[int, int], None] | None, chunk: int) -> Integration:
    tab = ADAPTIVE[prob.method]
    traj, est, x, cp, istate, fs, pk, wpk, work = _buffers(prob, prob.n_steps + 1, tab.c.shape[0])
    er = np.zeros(x.shape[0])  # the local error estimate

    def call(j_begin, j_end, row):
        return integrate_adaptive(
            x, prob.t0, prob.out_dt, prob.t0 + prob.t_end, j_begin, j_end, prob.n_steps, row, istate, fs,
            prob.tol, prob.vp, cp, prob.pkind, prob.pprm, prob.bound, prob.mu, prob.db, prob.da, prob.dw,
            prob.dph, prob.calm, prob.gp, tab.a, tab.c, tab.e, tab.control, traj, est, pk, wpk, er, *work,
        )  # fmt: skip

    code, _, row, wall, compile_time = _in_chunks(call, prob.n_steps, chunk, progress)
    n = int(fs[F_NACC])
    return Integration(
        traj[:row], est[:row], code, n, wall, float(fs[F_SWITCH]), compile_time, float(fs[F_T]),
        int(fs[F_NREJ]), float(fs[F_HMIN]) if n else 0.0, float(fs[F_HMAX]), pk, wpk,
    )  # fmt: skip


def peak_figures(prob: Problem, res: Integration) -> dict:
    """The running extremes of a run, over every accepted integration step (not only the
    saved samples), as plain floats (None where no state counted):

    * ``max_abs_tau``: max |tau_u| (N), |tau_p|, |tau_q|, |tau_r| (N m) over the run;
      ``tau_u_peak``: the signed tau_u at max |tau_u| (the first such state) and its time;
    * ``steady``: over the states with t >= ``from_t`` = t0 + (1 - STEADY_FRACTION)
      duration (s): max d_e (13.11), max |gamma1|, |gamma2| (13.32) and |phi|, and
      ``d_e_mean``, the time average of d_e over the window by the trapezoidal rule on
      every step (m);
    * ``peak_times_s``: the time of each maximum above (s);
    * ``waypoints``: per waypoint its closest approach (m) and its time (s), sought
      while s_{i-1} <= s <= s_{i+1} (:func:`auvpf.missions.waypoint_metrics`)."""
    pk = res.pk

    def peak(i):
        return float(pk[i]) if pk[i] >= 0.0 else None

    def when(i):
        return float(pk[i]) if math.isfinite(pk[i]) else None

    taus = ("tau_u", "tau_p", "tau_q", "tau_r")
    steady = ("d_e", "gamma1", "gamma2", "phi")
    mean = None
    if pk[P_WIN_N] > 0.0:
        span = pk[P_WIN_T1] - pk[P_WIN_T0]
        mean = float(pk[P_DE_INT] / span) if span > 0.0 else float(pk[P_WIN_DE])
    return {
        "max_abs_tau": {n: peak(P_TAU + i) for i, n in enumerate(taus)},
        "tau_u_peak": {"value": when(P_TAU_U), "t": when(P_TAU_T)},
        "steady": {
            "from_t": prob.t0 + prob.steady_from,
            "d_e_max": peak(P_STEADY),
            "d_e_mean": mean,
            "gamma1_abs_max": peak(P_STEADY + 1),
            "gamma2_abs_max": peak(P_STEADY + 2),
            "phi_abs_max": peak(P_STEADY + 3),
        },
        "peak_times_s": {
            **{n: when(P_TAU_T + i) for i, n in enumerate(taus)},
            **{n: when(P_STEADY_T + i) for i, n in enumerate(steady)},
        },
        "waypoints": [
            {"index": j, "closest_approach": float(w[W_D]) if math.isfinite(w[W_D]) else None,
             "t": float(w[W_T]) if math.isfinite(w[W_T]) else None}
            for j, w in enumerate(res.wpk)
        ],  # fmt: skip
    }


def run(mission: Mission, progress: Callable[[int, int], None] | None = None) -> SimResult:
    """Simulate a mission end to end: pack it, choose the start (section 13.5), integrate."""
    from .feasibility import prepare

    prob, conditions = prepare(build_problem(mission), mission)
    res = simulate_problem(prob, progress=progress)
    traj = res.traj
    path_distance(prob.pkind, prob.pprm, traj[:, 1:4], traj[:, 13], traj[:, NCOL - 1])  # in place
    t_end = float(traj[-1, 0]) if len(traj) else prob.t0
    guard: dict = {}
    if res.code == 0:
        status, reason = "ok", ""
    elif res.code == INTERRUPTED:
        status, reason = "interrupted", f"interrupted by the user at t = {t_end:.6g} s"
    else:
        status = "failed"
        gp = prob.gp
        what = GUARD_REASONS[res.code].format(
            de_star=gp[G_DE], ae_star=gp[G_AE], margin=gp[G_MARGIN],
            min_step=prob.tol[T_HMIN], max_steps=int(prob.tol[T_MAXSTEPS]),
            speed_limit=gp[G_SPEED], rate_limit=gp[G_RATE],
        )  # fmt: skip
        if res.code == 1:
            reason = f"{what} in the step after t = {t_end:.6g} s"
        else:
            reason = f"{what} at t = {t_end:.6g} s"
        guard = {"code": int(res.code), "what": what, "t": t_end}
        if len(traj):
            last = traj[-1]
            for name in ("d_e", "gamma1", "gamma2", "theta", "phi", "u", "tau_u"):
                guard[name] = float(last[TRAJECTORY_COLUMNS.index(name)])
            if res.code in (10, 11):  # m/s and rad/s
                guard["speed"] = float(np.linalg.norm(last[7:10]))
                guard["rate"] = float(np.linalg.norm(last[10:13]))
    switch = None if res.switch_time < 0 else res.switch_time
    integration = {
        "method": prob.method,
        "steps": int(res.n),
        "rejected_steps": int(res.rejected),
        "step_min_s": float(res.step_min),
        "step_max_s": float(res.step_max),
    }
    return SimResult(
        mission=mission,
        columns=TRAJECTORY_COLUMNS,
        trajectory=traj,
        estimate_names=THETA_NAMES,
        estimate_nominal=prob.nominal,
        estimate_bound=prob.bound,
        estimates=res.est,
        status=status,
        reason=reason,
        t_end=t_end,
        steps=int(res.n),
        wall_time_s=res.wall,
        guard=guard,
        switch_time=switch,
        feasibility=conditions,
        initial_s=float(prob.x0[C.X_S]),
        compile_time_s=res.compile_time,
        integration=integration,
        peaks=peak_figures(prob, res),
    )
