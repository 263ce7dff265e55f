"""Run orchestration above the compiled core (:mod:`auvpf.core`): pack a validated
:class:`auvpf.config.Mission` into records and arrays (:func:`build_problem`), choose
the start by section 13.5 (:func:`auvpf.run.feasibility.prepare`), drive the compiled
integrators in chunks (a progress bar and Ctrl-C between chunks), and turn the result
into a :class:`SimResult` (:func:`run`).

This module is the one boundary between the two worlds: validated pydantic models
outside, named records inside. The kernels and records are re-exported from
:mod:`auvpf.core` under their names (``core.closed_loop.closed_loop_rhs``, ``integrators.tableaus.RK4``, ...)."""

from __future__ import annotations

import math
import signal
import time
from collections.abc import Callable, Iterator
from contextlib import contextmanager
from dataclasses import dataclass, field
from typing import NamedTuple

import numpy as np

from auvpf import layout
from auvpf.actuators import ACT_IDEAL
from auvpf.config import Mission
from auvpf.core.closed_loop import closed_loop_rhs
from auvpf.core.guards import (
    ARRIVED,
    INTERRUPTED,
    Guard,
    start_ok,
)
from auvpf.core.output import (
    NEF,
    NPK,
    NWPK,
    P_DE_INT,
    P_EF_INT,
    P_EF_T,
    P_EF_WIN,
    P_FROM,
    P_SAT,
    P_SAT_FLAG,
    P_SAT_LONG,
    P_SAT_RUN,
    P_SAT_T,
    P_STEADY,
    P_STEADY_T,
    P_TAU,
    P_TAU_T,
    P_TAU_U,
    P_TAUC,
    P_WIN_DE,
    P_WIN_N,
    P_WIN_T0,
    P_WIN_T1,
    W_D,
    W_T,
)
from auvpf.core.records import (
    F_ERROLD,
    F_H,
    F_HMAX,
    F_HMIN,
    F_NACC,
    F_NREJ,
    F_SWITCH,
    F_T,
    F_T0,
    F_TPREV,
    NFS,
    Grid,
    Output,
    Problem,
    Stepper,
    Steps,
    Work,
    new_work,
)
from auvpf.integrators import INTEGRATORS
from auvpf.integrators.adaptive import integrate_adaptive
from auvpf.integrators.fixed import integrate
from auvpf.integrators.segments import segments_for
from auvpf.integrators.tableaus import Tableau
from auvpf.layout import MEASURED_COLUMNS, TRAJECTORY_COLUMNS
from auvpf.paths.geometry import path_errors
from auvpf.run.problem import build_problem
from auvpf.sensing import SENSOR_GROUPS
from auvpf.sensing.driver import SampledRun, run_ticks
from auvpf.sensing.model import G_LOST, G_UPDATES, S_RATE, SenseWork, new_sense_work

__all__ = [
    "NCOL",
    "PATH_ERROR_COLUMNS",
    "SimResult",
    "COLD_COMPILE_S",
    "compiled",
    "Integration",
    "simulate_problem",
    "peak_figures",
    "run",
]

NCOL = len(TRAJECTORY_COLUMNS)


_PSI, _S, _DIST = (TRAJECTORY_COLUMNS.index(n) for n in ("psi", "s", "dist_path"))


PATH_ERROR_COLUMNS = ("depth_error", "heading_error", "s_nearest")
"""The columns of :attr:`SimResult.path_errors`, per saved sample, against the nearest
point p_c = p_d(s_c) of the path (the point of ``dist_path``; :func:`auvpf.paths.geometry.path_errors`):
the depth error z - z_c (m, positive below the path), the heading error psi - chi_c
(rad, wrapped to [-pi, pi); chi_c the azimuth of the path's tangent at p_c) and s_c
(the path's unit: rad on a helix, m otherwise)."""


# --------------------------------------------------------------------------- Python side
@dataclass
class SimResult:
    """The outcome of one run; ``trajectory`` rows follow :data:`TRAJECTORY_COLUMNS`,
    ``estimates`` has t first, then the controller's states, ``estimate_names``
    (do_pan: :data:`auvpf.layout.THETA_NAMES`).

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
    path_errors: np.ndarray | None = None  # (rows, 3): PATH_ERROR_COLUMNS of each saved sample
    arrived: bool = False  # the run ended by waypoints.end_within (core.ARRIVED) at t_end
    derived: dict = field(default_factory=dict)  # what run.currents.derive derived, and from what
    sensing: dict | None = None  # a sampled run: rate, delay, seed, each group's updates (sensing_figures)


COLD_COMPILE_S = 25
"""How long compiling the core takes on a cold cache, s (rounded): 23.1 s on 2 cores,
measured as the wall time of ``NUMBA_CACHE_DIR=$(mktemp -d) auvpf run missions/helix.yaml
--no-plots -q`` (25.7 s) minus that of the same run on the then warm cache (2.6 s), after
the core's per-evaluation functions were inlined (docs/architecture.md); it was 10.5 s
before."""


def compiled(method: str | None) -> bool:
    """Whether numba's cache holds, fresh for the current sources, the compiled code that
    a run with integration ``method`` ('rk4', 'bs3', 'dopri5') calls from Python, or
    (``method`` None) what evaluating the start conditions calls (auvpf check). Read
    from each entry point's cache index, the file numba itself consults (an index
    written for other sources or another numba version counts as absent). If the cache
    cannot be inspected, True: nothing is announced that may not happen."""
    entries = [closed_loop_rhs, start_ok]
    if method is not None:
        entries.append(integrate_adaptive if INTEGRATORS[method].adaptive else integrate)
    try:
        return all(bool(d._cache._cache_file._load_index()) for d in entries)
    except Exception:  # noqa: BLE001 - numba internals: a cache we cannot read
        return True


class Integration(NamedTuple):
    traj: np.ndarray
    est: np.ndarray
    code: int  # 0 ok, > 0 guard code, INTERRUPTED, ARRIVED (waypoints.end_within: ok)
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
    sensing: SenseWork | None = None  # a sampled run: its counters at the end (auvpf.sensing.model.SenseWork)


def simulate_problem(prob: Problem, tableau: Tableau | None = None,
                     progress: Callable[[int, int], None] | None = None, chunk: int = 2000) -> Integration:  # fmt: skip
    """Integrate a packed problem: fixed steps of ``tableau`` (default RK4), or, when
    ``prob.adaptive``, adaptive steps of the embedded pair of INTEGRATORS[prob.method]. Runs in chunks of
    at most ``chunk`` steps (rk4) or ``chunk // 20`` output intervals (bs3, dopri5), each of about
    :data:`CHUNK_WALL_S` of wall time; progress(done, total) is called between chunks, in those units;
    Ctrl-C is honoured between chunks (:func:`_in_chunks`)."""
    if prob.sampled:  # the controller at its ticks, on measured states (auvpf.sensing)
        return _simulate_sampled(prob, progress, max(1, chunk // 10))
    if prob.adaptive:
        return _simulate_adaptive(prob, progress, max(1, chunk // 20))
    tableau = INTEGRATORS[prob.method].tableau if tableau is None else tableau
    st, out, work = _buffers(prob, prob.n_steps // prob.every + 2, tableau.b.shape[0])
    steps = Steps(prob.t0, prob.dt, prob.n_steps, prob.every)
    model = prob.model

    def call(n_begin, n_end, row):
        return integrate(st, n_begin, n_end, row, steps, model, prob.guards, tableau, out, work)

    code, n, row, wall, compile_time = _in_chunks(call, prob.n_steps, chunk, progress)
    traj = out.traj
    t_end = float(traj[row - 1, 0]) if row else prob.t0
    return Integration(traj[:row], out.est[:row], code, n, wall, float(st.fs[F_SWITCH]), compile_time, t_end,
                       0, prob.dt, prob.dt, out.pk, out.wpk)  # fmt: skip


CHUNK_WALL_S = 0.2
"""s: the wall time a chunk of output intervals of adaptive steps aims at. A signal
(Ctrl-C, SIGTERM) is honoured when a chunk returns, so within about this time (the
chunk sizes adapt to the measured rate, from one interval up) or one output interval,
whichever is longer. A chunk of RK4 steps is ``chunk`` steps, some 10 ms."""


def _in_chunks(call: Callable[[int, int, int], tuple], total: int, chunk: int,
               progress: Callable[[int, int], None] | None,
               sized: bool = False) -> tuple[int, int, int, float, float]:  # fmt: skip
    """Drive a compiled loop ``call(begin, end, row) -> (code, reached, row)`` over 0 ..
    ``total`` units (steps or output intervals) in chunks of ``chunk`` units, or with
    ``sized`` (output intervals of adaptive steps, whose length in steps is not known)
    of at most ``chunk``, each sized for about :data:`CHUNK_WALL_S` of wall time from
    the rate measured so far (the adaptive loop carries its whole state across a chunk's
    end, so the results do not depend on the sizes), reporting
    progress and honouring Ctrl-C and SIGTERM between chunks: the signal only sets a
    flag while a chunk runs, so the rows of the chunk it came in are kept, and the run
    ends INTERRUPTED at the last of them. The first call, (0, 0, 0), compiles or loads
    the cache and steps nothing. Returns (code, reached, row, wall s, compile s)."""
    start = time.perf_counter()
    if total > 0:
        call(0, 0, 0)
    compile_time = time.perf_counter() - start
    row, done, code = 0, 0, 0
    size = 1 if sized else chunk  # units of the next chunk
    start = time.perf_counter()
    with _signals_as_flag() as signalled:
        try:
            while True:
                began = time.perf_counter()
                code, reached, row = call(done, min(done + size, total), row)
                took, units, done = time.perf_counter() - began, reached - done, reached
                if progress is not None:
                    progress(done, total)
                if code != 0 or done >= total:
                    break
                if signalled:
                    code = INTERRUPTED
                    break
                if sized:
                    rate = units / took if took > 0.0 else math.inf
                    size = int(max(1, min(chunk, 2 * size, rate * CHUNK_WALL_S)))
        except KeyboardInterrupt:  # where the flag could not be installed (not the main thread)
            code = INTERRUPTED
    return code, done, row, time.perf_counter() - start, compile_time


@contextmanager
def _signals_as_flag() -> Iterator[list[int]]:
    """While the block runs, SIGINT and SIGTERM, where a Python handler of them would
    interrupt (raise), only append to the list yielded; the handlers are restored after.
    A signal that is ignored stays ignored. Outside the main thread nothing changes."""
    caught: list[int] = []
    previous = {}
    try:
        for sig in (signal.SIGINT, signal.SIGTERM):
            handler = signal.getsignal(sig)
            if callable(handler):
                previous[sig] = signal.signal(sig, lambda signum, frame: caught.append(signum))
    except ValueError:  # not the main thread: KeyboardInterrupt as before
        pass
    try:
        yield caught
    finally:
        for sig, handler in previous.items():
            signal.signal(sig, handler)


def _buffers(prob: Problem, n_rows: int, stages: int, n_cols: int = NCOL) -> tuple[Stepper, Output, Work]:
    """Everything a compiled loop writes into: the stepper state (with a copy of x0),
    the output rows and running extremes, the per-evaluation arrays."""
    pk = np.full(NPK, -1.0)
    pk[P_TAU_T : P_TAU_T + 4] = pk[P_STEADY_T : P_STEADY_T + 4] = math.nan
    pk[P_TAU_U] = math.nan
    pk[P_DE_INT] = pk[P_WIN_N] = 0.0
    pk[P_SAT : P_SAT + 4] = pk[P_SAT_LONG : P_SAT_LONG + 4] = pk[P_SAT_FLAG : P_SAT_FLAG + 4] = 0.0
    pk[P_SAT_RUN : P_SAT_RUN + 4] = math.nan
    pk[P_SAT_T] = math.nan
    pk[P_EF_T] = math.nan  # no state folded into the effort integrals yet
    pk[P_EF_INT : P_EF_INT + NEF] = pk[P_EF_WIN : P_EF_WIN + NEF] = 0.0
    pk[P_FROM] = prob.steady_from - 1e-9 * max(1.0, abs(prob.steady_from))  # the sample at from_t counts
    wpk = prob.wpk.copy()
    wpk[:, W_D], wpk[:, W_T] = math.inf, math.nan
    fs = np.zeros(NFS)
    fs[F_SWITCH] = -1.0
    fs[F_T] = fs[F_TPREV] = prob.t0
    fs[F_H] = prob.dt
    fs[F_ERROLD] = 1e-4
    fs[F_HMIN], fs[F_HMAX] = math.inf, 0.0
    fs[F_T0] = prob.t0  # path following starts with the run unless a section 13.5 turn comes first
    x = prob.x0.copy()
    nx = x.shape[0]
    st = Stepper(x, np.zeros(nx), np.array([prob.phase0, 0], dtype=np.int64), fs, np.zeros((stages, nx)),
                 np.zeros(nx), np.zeros(nx))  # fmt: skip
    n_c = len(prob.state_names)  # the controller's states in x
    out = Output(np.zeros((n_rows, n_cols)), np.zeros((n_rows, 1 + n_c)), pk, wpk)
    return st, out, new_work()


def _simulate_adaptive(prob: Problem, progress: Callable[[int, int], None] | None, chunk: int) -> Integration:
    pair = INTEGRATORS[prob.method].tableau
    st, out, work = _buffers(prob, prob.n_steps + 1, pair.c.shape[0])
    grid = Grid(prob.t0, prob.out_dt, prob.t0 + prob.t_end, prob.n_steps, prob.rtol, prob.atol, prob.min_step,
                prob.max_steps)  # fmt: skip
    model = prob.model

    def call(j_begin, j_end, row):
        return integrate_adaptive(st, j_begin, j_end, row, grid, model, prob.guards, pair, out, work)

    code, _, row, wall, compile_time = _in_chunks(call, prob.n_steps, chunk, progress, sized=True)
    fs = st.fs
    n = int(fs[F_NACC])
    return Integration(
        out.traj[:row], out.est[:row], code, n, wall, float(fs[F_SWITCH]), compile_time, float(fs[F_T]),
        int(fs[F_NREJ]), float(fs[F_HMIN]) if n else 0.0, float(fs[F_HMAX]), out.pk, out.wpk,
    )  # fmt: skip


def _simulate_sampled(prob: Problem, progress: Callable[[int, int], None] | None, chunk: int) -> Integration:
    """The sampled-data loop (:func:`auvpf.sensing.driver.run_ticks`) in chunks of ``chunk``
    ticks; progress in ticks. The integrator serves it through its segment record
    (:func:`auvpf.integrators.segments.segments_for`)."""
    seg = segments_for(prob)
    stages = (seg.pair.c if prob.adaptive else seg.tab.b).shape[0]
    sm = prob.sensor
    t_end = prob.t0 + prob.t_end
    n_out = max(1, math.ceil(prob.t_end / prob.out_dt - 1e-9))
    n_ticks = max(1, math.ceil(prob.t_end * sm.rate - 1e-9))
    st, out, work = _buffers(prob, n_out + 1, stages, NCOL + len(MEASURED_COLUMNS))
    run = SampledRun(prob.t0, t_end, prob.out_dt, n_out, n_ticks, len(prob.state_names), sm)
    model = prob.model
    models = (model, model._replace(kinds=model.kinds._replace(sampled=1)))
    sw = new_sense_work(sm, prob.x0.shape[0])

    def call(k_begin, k_end, row):
        return run_ticks(st, k_begin, k_end, row, models, prob.guards, seg, run, sw, out, work)

    code, _, row, wall, compile_time = _in_chunks(call, n_ticks, chunk, progress)
    fs = st.fs
    n = int(fs[F_NACC])
    steps = dict(rejected=int(fs[F_NREJ]), step_min=float(fs[F_HMIN]) if n else 0.0, step_max=float(fs[F_HMAX]))
    return Integration(out.traj[:row], out.est[:row], code, n, wall, float(fs[F_SWITCH]), compile_time,
                       float(fs[F_T]), wpk=out.wpk, pk=out.pk, sensing=sw, **steps)  # fmt: skip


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
    * ``effort``: the control effort, integrals by the trapezoidal rule over every
      accepted state (:func:`auvpf.core.output._peaks`) of the inputs the plant receives:
      ``energy_J`` = int |tau_u u| dt (J; u the surge speed), and ``tau_sq_int`` = int
      tau_i^2 dt per input (``tau_u``: N^2 s; ``tau_p``, ``tau_q``, ``tau_r``: N^2 m^2 s),
      over the run; ``steady``: the same over the steady window (t >= ``from_t``), with
      ``power_mean_W`` = its energy over the window's span (W); null where no state
      counted;
    * ``waypoints``: per waypoint its closest approach (m) and its time (s), sought
      while s_{i-1} <= s <= s_{i+1} (:func:`auvpf.run.missions.waypoint_metrics`)."""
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
    counted = math.isfinite(pk[P_EF_T])
    in_window = pk[P_WIN_N] > 0.0
    span = pk[P_WIN_T1] - pk[P_WIN_T0] if in_window else 0.0

    def integrals(at: int, ok: bool) -> dict:
        return {"energy_J": float(pk[at]) if ok else None,
                "tau_sq_int": {n: float(pk[at + 1 + i]) if ok else None for i, n in enumerate(taus)}}  # fmt: skip

    effort = integrals(P_EF_INT, counted)
    effort["steady"] = integrals(P_EF_WIN, in_window)
    effort["steady"]["power_mean_W"] = float(pk[P_EF_WIN] / span) if span > 0.0 else None
    out = {
        "effort": effort,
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
            {
                "index": j,
                "closest_approach": float(w[W_D]) if math.isfinite(w[W_D]) else None,
                "t": float(w[W_T]) if math.isfinite(w[W_T]) else None,
            }
            for j, w in enumerate(res.wpk)
        ],  # fmt: skip
    }
    if prob.kinds.actuators != ACT_IDEAL:
        run_span = res.t_end - prob.t0
        out["max_abs_tau_cmd"] = {n: peak(P_TAUC + i) for i, n in enumerate(taus)}
        out["saturation"] = {
            n: {"fraction": float(pk[P_SAT + i] / run_span) if run_span > 0.0 else 0.0,
                "longest_s": float(pk[P_SAT_LONG + i]),
                "at_end": bool(pk[P_SAT_FLAG + i] != 0.0)}
            for i, n in enumerate(taus)
        }  # fmt: skip
    return out


def sensing_figures(prob: Problem, sw: SenseWork) -> dict:
    """What summary.json says of a sampled run's sensing: the control rate (Hz), the delay
    (s), the seed, and per group its rate (Hz; None: exact), its updates received and
    lost, and the fraction lost."""
    sm = prob.sensor
    groups = {}
    for g, name in enumerate(SENSOR_GROUPS):
        rate = float(sm.spec[g, S_RATE])
        got, lost = int(sw.grp[g, G_UPDATES]), int(sw.grp[g, G_LOST])
        groups[name] = {"rate": rate if rate > 0 else None, "updates": got, "lost": lost,
                        "lost_fraction": lost / (got + lost) if got + lost else 0.0}  # fmt: skip
    return {"control_rate": sm.rate, "delay": sm.delay, "seed": sm.seed, "groups": groups}


def run(mission: Mission, progress: Callable[[int, int], None] | None = None) -> SimResult:
    """Simulate a mission end to end: derive what it leaves to derive
    (:func:`auvpf.run.currents.derive`), pack it, choose the start (section 13.5), integrate."""
    from auvpf.run.currents import derive
    from auvpf.run.feasibility import prepare

    mission, derived = derive(mission)
    prob, conditions = prepare(build_problem(mission), mission)
    res = simulate_problem(prob, progress=progress)
    traj = res.traj
    errors = np.zeros((len(traj), 4))  # distance, depth and heading error, s of the nearest path point
    path_errors(prob.pkind, prob.pprm, traj[:, 1:4], traj[:, _PSI], traj[:, _S], errors)
    traj[:, _DIST] = errors[:, 0]
    columns = TRAJECTORY_COLUMNS
    if prob.sampled:  # the measured state beside the true one, and the distance the vehicle believes
        columns = TRAJECTORY_COLUMNS + MEASURED_COLUMNS
        believed = np.zeros((len(traj), 4))
        path_errors(prob.pkind, prob.pprm, np.ascontiguousarray(traj[:, NCOL : NCOL + 3]),
                    np.ascontiguousarray(traj[:, NCOL + 5]), np.ascontiguousarray(traj[:, _S]), believed)  # fmt: skip
        traj[:, columns.index("dist_path_m")] = believed[:, 0]
    t_end = float(traj[-1, 0]) if len(traj) else prob.t0
    guard: dict = {}
    if res.code in (0, ARRIVED):
        status, reason = "ok", ""
    elif res.code == INTERRUPTED:
        status, reason = "interrupted", f"interrupted by the user at t = {t_end:.6g} s"
    else:
        status = "failed"
        gd = prob.guards
        what = Guard(res.code).message.format(
            de_star=gd.de_star, ae_star=gd.ae_star, margin=gd.margin, min_step=prob.min_step,
            max_steps=int(prob.max_steps), speed_limit=gd.speed, rate_limit=gd.rate, turn_speed=gd.turn_speed,
        )  # fmt: skip
        if res.code == Guard.NOT_FINITE:
            reason = f"{what} in the step after t = {t_end:.6g} s"
        else:
            reason = f"{what} at t = {t_end:.6g} s"
        guard = {"code": int(res.code), "what": what, "t": t_end}
        if len(traj):
            last = traj[-1]
            for name in ("d_e", "gamma1", "gamma2", "theta", "phi", "u", "tau_u"):  # tau_u: applied
                guard[name] = float(last[TRAJECTORY_COLUMNS.index(name)])
            if prob.kinds.actuators != ACT_IDEAL:  # with actuators: the command too
                guard["tau_u_cmd"] = float(last[TRAJECTORY_COLUMNS.index("tau_u_cmd")])
            if res.code in (Guard.SPEED, Guard.RATE):  # m/s and rad/s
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
        columns=columns,
        trajectory=traj,
        estimate_names=prob.state_names,
        estimate_nominal=prob.nominal,
        estimate_bound=prob.state_bound,
        estimates=res.est,
        status=status,
        reason=reason,
        t_end=t_end,
        steps=int(res.n),
        wall_time_s=res.wall,
        guard=guard,
        switch_time=switch,
        feasibility=conditions,
        initial_s=float(prob.x0[layout.X_S]),
        compile_time_s=res.compile_time,
        integration=integration,
        peaks=peak_figures(prob, res),
        path_errors=errors[:, 1:],
        arrived=res.code == ARRIVED,
        derived=derived,
        sensing=None if not prob.sampled else {"preset": mission.sensing.preset, **sensing_figures(prob, res.sensing)},
    )
